#include "render/probe_gi.h"

#include "core/error.h"

#include <cmath>

namespace meridian::render {

void validate(const ProbeGiSettings& s) {
    auto finite = [](float v) { return std::isfinite(v); };
    if (!finite(s.heightFadeStart) || s.heightFadeStart < 0.0f)
        fail("probe GI: height fade start {} m must be >= 0", s.heightFadeStart);
    if (!finite(s.heightFadeEnd) || s.heightFadeEnd <= s.heightFadeStart)
        fail("probe GI: height fade end {} m must be greater than its start {} m", s.heightFadeEnd,
             s.heightFadeStart);
    if (!finite(s.distanceFadeStart) || !finite(s.distanceFadeEnd))
        fail("probe GI: distance fade {}..{} m must be finite", s.distanceFadeStart,
             s.distanceFadeEnd);
    if (s.distanceFadeEnd > 0.0f && s.distanceFadeEnd <= s.distanceFadeStart)
        fail("probe GI: distance fade end {} m must be greater than its start {} m",
             s.distanceFadeEnd, s.distanceFadeStart);
    if (!finite(s.confidenceScale) || s.confidenceScale <= 0.0f)
        fail("probe GI: confidence scale {} must be > 0", s.confidenceScale);
    if (!(s.neutral.x >= 0.0f && s.neutral.y >= 0.0f && s.neutral.z >= 0.0f) ||
        !finite(s.neutral.x + s.neutral.y + s.neutral.z))
        fail("probe GI: neutral colour must be finite and non-negative");
    if (s.sky < shared::kProbeSkyOff || s.sky > shared::kProbeSkyRefined)
        fail("probe GI: sky term {} is not 0 (world AO), 1 (probe sky) or 2 (refined)", s.sky);
}

shared::ProbeGiConstants makeProbeGiConstants(const ProbeGiSettings& settings,
                                              const probes::BakeSettings& bakeSettings,
                                              const probes::SectorGrid& grid, const SlotTags& slots,
                                              const shared::TimeBlend& blend, vec3 camera,
                                              vec3 lightColorIntensity) {
    shared::ProbeGiConstants c{};
    const float sectorSize = bakeSettings.spacing * float(bakeSettings.sectorProbes);
    c.grid = vec4(grid.origin, bakeSettings.spacing, sectorSize);
    c.sizes = glm::ivec4(int(bakeSettings.sectorProbes), int(bakeSettings.times.size()), blend.lo,
                         blend.hi);
    c.blend =
        vec4(blend.t, bakeSettings.probeHeight, settings.heightFadeStart, settings.heightFadeEnd);
    float fadeStart = settings.distanceFadeStart;
    float fadeEnd = settings.distanceFadeEnd;
    if (fadeEnd <= 0.0f) {
        fadeStart = 1.25f * sectorSize;
        fadeEnd = 2.0f * sectorSize;
    }
    c.fade = vec4(fadeStart, fadeEnd, settings.confidenceScale, settings.enabled ? 1.0f : 0.0f);
    c.camera = vec4(camera, float(bakeSettings.basis));
    c.neutral = vec4(settings.neutral, float(settings.sky));
    c.light = vec4(lightColorIntensity, float(bakeSettings.layers)); // w: the atlas's height layers
    for (size_t i = 0; i < slots.size(); ++i)
        c.slotTag[i] = glm::ivec4(slots[i].sector, slots[i].state, 0);
    return c;
}

} // namespace meridian::render
