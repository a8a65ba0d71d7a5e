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

} // namespace meridian::render
