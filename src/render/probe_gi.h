// Probe GI settings (user-facing, with defaults and ranges) and the one function that turns them,
// the bake's layout, the resident slots and the frame's time and light into the GPU constants of
// shaders/shared/probe_gi.h. Kept apart so that the runtime, the renderer and the CPU reference all
// build the constants the same way.
#pragma once

#include "probes/bakefile.h"
#include "shaders/shared/probe_gi.h"
#include "shaders/shared/probe_sky.h"

#include <array>

namespace meridian::render {

struct ProbeGiSettings {
    bool enabled = true;          // off: the neutral colour everywhere (the "GI off" image)
    float heightFadeStart = 3.0f; // m above/below the probe's ground with full weight
    float heightFadeEnd = 8.0f;   // m where a probe's weight reaches 0
    // XY distance from the camera where the probes fade to neutral; <= 0 picks the default from
    // the sector size (1.25 and 2 sectors: the fade ends before the 5 x 5 window's nearest edge,
    // which is at least 2 sectors away from a camera anywhere inside the centre sector).
    float distanceFadeStart = 0.0f;
    float distanceFadeEnd = 0.0f;
    float confidenceScale = 2.0f;      // probe weight sum that counts as full coverage is 1 / this
    vec3 neutral{0.06f, 0.06f, 0.06f}; // normalized irradiance where no probe applies
    // The sky term (shaders/shared/probe_sky.h; docs/renderer.md, "The sky in the probes"):
    // kProbeSkyOff (world AO x ambient cube everywhere), kProbeSkyAlone, kProbeSkyRefined.
    int sky = kDefaultProbeSky;
    static constexpr int kDefaultProbeSky = 1; // chosen by measurement (docs/renderer.md)
};

// Checks ranges; throws Error naming the field.
void validate(const ProbeGiSettings& settings);

// One slot of the 5 x 5 window as the streamer holds it.
struct SlotTag {
    ivec2 sector{0};
    int state = shared::kSlotUnassigned; // kSlotUnassigned / kSlotEmpty / kSlotLoaded
};
using SlotTags = std::array<SlotTag, 25>;

shared::ProbeGiConstants makeProbeGiConstants(const ProbeGiSettings& settings,
                                              const probes::BakeSettings& bakeSettings,
                                              const probes::SectorGrid& grid, const SlotTags& slots,
                                              const shared::TimeBlend& blend, vec3 camera,
                                              vec3 lightColorIntensity);

} // namespace meridian::render
