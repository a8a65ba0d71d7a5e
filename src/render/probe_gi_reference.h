// The CPU evaluation of probe GI: the same shared header (shaders/shared/probe_gi.h), the same
// atlas layout and the same loop as shaders/lighting.frag.glsl, so a test can compare the indirect
// layer the GPU wrote with what the formula says, pixel by pixel.
#pragma once

#include "probes/bakefile.h"
#include "shaders/shared/probe_gi.h"

#include <cstdint>
#include <vector>

namespace meridian::render {

// A CPU copy of the probe atlas and the info atlas (layout: shaders/shared/probe_gi.h).
struct ProbeAtlasImage {
    uint32_t probesPerSide = 16;     // N
    uint32_t times = 8;              // T
    std::vector<uint8_t> irradiance; // (5 * 3N) x (5 * T N) RGBA8, row y at y * width * 4
    std::vector<float> info;         // (5N) x (5N) x 2 floats: probe z, valid

    ProbeAtlasImage() = default;
    ProbeAtlasImage(uint32_t n, uint32_t times);
    uint32_t irradianceWidth() const { return 5 * 3 * probesPerSide; }
    uint32_t irradianceHeight() const { return 5 * times * probesPerSide; }
    uint32_t infoSide() const { return 5 * probesPerSide; }

    // The same operations the GPU atlas performs (render/probe_atlas.h).
    void uploadSector(int slot, const probes::Sector& sector);
    void clearSlot(int slot);
};

// Outgoing indirect radiance (linear RGB, de-normalized, times albedo) at world position p with
// unit normal n, exactly as the lighting pass computes it.
vec3 evaluateProbeGi(const ProbeAtlasImage& atlas, const shared::ProbeGiConstants& constants,
                     vec3 p, vec3 n, vec3 albedo);

// The normalized irradiance before de-normalization and albedo (for tests and `meridian probe`).
vec3 evaluateProbeIrradiance(const ProbeAtlasImage& atlas,
                             const shared::ProbeGiConstants& constants, vec3 p, vec3 n);

} // namespace meridian::render
