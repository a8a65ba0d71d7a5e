// The CPU evaluation of probe GI: the shared kernel the lighting shader runs
// (shaders/shared/probe_gi.h probeGiIrradiance) over the CPU copy of the atlas the GPU reads, so a
// test can compare the indirect layer the GPU wrote with what the formula says, pixel by pixel.
#pragma once

#include "render/probe_atlas.h"
#include "shaders/shared/probe_gi.h"

namespace meridian::render {

// Outgoing indirect radiance (linear RGB, de-normalized, times albedo) at world position p with
// unit normal n, exactly as the lighting pass computes it.
vec3 evaluateProbeGi(const ProbeAtlasImage& atlas, const shared::ProbeGiConstants& constants,
                     vec3 p, vec3 n, vec3 albedo);

// The normalized irradiance before de-normalization and albedo (for tests and `meridian probe`).
vec3 evaluateProbeIrradiance(const ProbeAtlasImage& atlas,
                             const shared::ProbeGiConstants& constants, vec3 p, vec3 n);

} // namespace meridian::render
