// The CPU evaluation of probe GI: the shared kernel the lighting shader runs
// (shaders/shared/probe_gi.h probeGiIrradiance) over the CPU copy of the atlas the GPU reads, so a
// test can compare the indirect layer the GPU wrote with what the formula says, pixel by pixel.
#pragma once

#include "render/probe_atlas.h"
#include "render/world_ao.h"
#include "shaders/shared/probe_gi.h"
#include "shaders/shared/probe_sky.h"

#include <array>

namespace meridian::render {

// Outgoing indirect radiance (linear RGB, de-normalized, times albedo) at world position p with
// unit normal n, exactly as the lighting pass computes it.
vec3 evaluateProbeGi(const ProbeAtlasImage& atlas, const shared::ProbeGiConstants& constants,
                     vec3 p, vec3 n, vec3 albedo);

// The normalized irradiance before de-normalization and albedo (for tests and `meridian probe`).
vec3 evaluateProbeIrradiance(const ProbeAtlasImage& atlas,
                             const shared::ProbeGiConstants& constants, vec3 p, vec3 n);

// The sky irradiance of the lighting pass's sky layer (before albedo / pi) at p with unit normal
// n: shaders/shared/probe_sky.h probeSkyIrradiance with the probes' sky sets of the atlas, the
// world AO and the ambient cube `sky` (+X, -X, +Y, -Y, +Z, -Z), in the mode constants.neutral.w.
vec3 evaluateSkyLight(const ProbeAtlasImage& atlas, const shared::ProbeGiConstants& constants,
                      const WorldAoTexture& ao, const WorldAoSettings& aoSettings,
                      const std::array<vec3, 6>& sky, vec3 p, vec3 n);
// Its step 1 alone: the probes' sky set for n, its confidence and the world AO at the probes.
shared::ProbeSkySample evaluateProbeSky(const ProbeAtlasImage& atlas,
                                        const shared::ProbeGiConstants& constants,
                                        const WorldAoTexture& ao, const WorldAoSettings& aoSettings,
                                        vec3 p, vec3 n);

} // namespace meridian::render
