#include "render/probe_gi_reference.h"

namespace meridian::render {

// The shader's own function (lighting.frag.glsl calls it with texelFetch on the same texels).
vec3 evaluateProbeIrradiance(const ProbeAtlasImage& atlas, const shared::ProbeGiConstants& c,
                             vec3 p, vec3 n) {
    return vec3(shared::probeGiIrradiance(atlas.irradianceTexture(), atlas.infoTexture(), c, p, n));
}

vec3 evaluateProbeGi(const ProbeAtlasImage& atlas, const shared::ProbeGiConstants& c, vec3 p,
                     vec3 n, vec3 albedo) {
    return shared::probeIndirectRadiance(evaluateProbeIrradiance(atlas, c, p, n), vec3(c.light),
                                         albedo);
}

shared::ProbeSkySample evaluateProbeSky(const ProbeAtlasImage& atlas,
                                        const shared::ProbeGiConstants& c, const WorldAoTexture& ao,
                                        const WorldAoSettings& s, vec3 p, vec3 n) {
    const shared::WorldAoConstants w = makeWorldAoConstants(ao, s);
    const glm::ivec4 size(int(ao.blurred.width), int(ao.blurred.height), s.enabled ? 1 : 0, 0);
    return shared::probeSkySample(atlas.irradianceTexture(), atlas.infoTexture(), c,
                                  worldAoTexels(ao), size, w.field, w.params, p, n);
}

vec3 evaluateSkyLight(const ProbeAtlasImage& atlas, const shared::ProbeGiConstants& c,
                      const WorldAoTexture& ao, const WorldAoSettings& s,
                      const std::array<vec3, 6>& sky, vec3 p, vec3 n) {
    const shared::ProbeSkySample ps = evaluateProbeSky(atlas, c, ao, s, p, n);
    const float aoPixel = evaluateWorldAo(ao, s, p, n);
    return shared::probeSkyIrradiance(ps, aoPixel, n, int(c.neutral.w + 0.5f), sky[0], sky[1],
                                      sky[2], sky[3], sky[4], sky[5]);
}

} // namespace meridian::render
