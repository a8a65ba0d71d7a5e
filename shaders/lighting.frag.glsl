// The full-screen lighting pass, as the shipped renderer did it: in one pass per pixel, the sun
// shadow mask (cascade selection + PCF), the probe GI, and the sky light with world AO.
// Outputs (src/render/lighting_pass.h), linear radiance:
//   0 direct   rgb: albedo / pi * E_light * max(n.l, 0) * shadow; a: the shadow mask
//   1 sky      rgb: albedo / pi * E_sky (shaders/shared/probe_sky.h: the probes' sky sets,
//              world AO x ambient cube beyond them);                 a: world AO
//   2 indirect rgb: probe GI (shaders/shared/probe_gi.h);          a: GI confidence * fade
#version 460
#include "shared/frame.h"
#include "shared/probe_gi.h"
#include "shared/probe_sky.h"
#include "shared/shadow.h"
#include "shared/sky.h"
#include "shared/worldao.h"

layout(location = 0) in vec2 inUv;
layout(location = 0) out vec4 outDirect;
layout(location = 1) out vec4 outSky;
layout(location = 2) out vec4 outIndirect;

layout(set = 0, binding = 0) uniform sampler2D gAlbedo;
layout(set = 0, binding = 1) uniform sampler2D gNormal;
layout(set = 0, binding = 2) uniform sampler2D gPosition;
layout(set = 0, binding = 3) uniform sampler2DArrayShadow shadowMaps;
layout(set = 0, binding = 4) uniform sampler2D probeAtlas;    // RGBA8 UNORM, texelFetch only
layout(set = 0, binding = 5) uniform sampler2D probeInfo;     // RGBA32F: z, valid, scale, sky scale
layout(set = 0, binding = 6) uniform sampler2D worldAoHeight; // RG32F: r blurred height
layout(std140, set = 0, binding = 7) readonly buffer LightingBlock {
    LightingConstants L;
};
layout(std140, set = 0, binding = 8) readonly buffer ProbeBlock {
    ProbeGiConstants gi;
};

// ---- Sun shadow mask ----
float shadowMask(vec3 p, vec3 n) {
    if (L.lightDirection.w < 0.5) return 1.0;
    vec3 l = L.lightDirection.xyz;
    float mapSize = L.shadow.x;
    for (int c = 0; c < kCascadeCount; ++c) {
        vec3 offset = shadowNormalOffset(n, l, L.cascadeTexel[c], L.shadow.y);
        vec4 s = L.cascade[c] * vec4(p + offset, 1.0);
        vec3 coord = s.xyz / s.w;
        if (!insideCascade(coord, kPcfBorderTexels, mapSize)) continue;
        float ref = coord.z - L.shadow.w;
        if (L.shadow.z < 0.5) return texture(shadowMaps, vec4(coord.xy, float(c), ref));
        float lit = 0.0;
        for (int i = 0; i < kPcfTapCount; ++i) {
            vec2 uv = coord.xy + pcfTapOffset(i) / mapSize;
            lit += kPcfTapWeight * texture(shadowMaps, vec4(uv, float(c), ref));
        }
        return lit;
    }
    return 1.0; // beyond the last cascade: unshadowed
}

// World AO and probe GI are whole kernels in the shared headers (shaders/shared/worldao.h
// worldAoEvaluate, shaders/shared/probe_gi.h probeGiIrradiance); the tests run the same functions
// on the CPU over the same texels.

void main() {
    ivec2 px = ivec2(gl_FragCoord.xy);
    vec4 position = texelFetch(gPosition, px, 0);
    if (position.w <= 0.0) {
        // No geometry: the compose pass draws the sky here.
        outDirect = vec4(0.0);
        outSky = vec4(0.0, 0.0, 0.0, 1.0);
        outIndirect = vec4(0.0);
        return;
    }
    vec3 p = position.xyz;
    vec3 n = normalize(texelFetch(gNormal, px, 0).xyz);
    vec3 albedo = texelFetch(gAlbedo, px, 0).rgb;
    float invPi = 1.0 / kSharedPi;

    float nl = max(dot(n, L.lightDirection.xyz), 0.0);
    float mask = nl > 0.0 ? shadowMask(p, n) : 0.0;
    vec3 direct = albedo * invPi * L.lightIrradiance.rgb * (nl * mask);

    float ao = worldAoEvaluate(worldAoHeight, L.worldAoSize, L.worldAoField, L.worldAoParams, p, n);
    ProbeSkySample ps = probeSkySample(probeAtlas, probeInfo, gi, worldAoHeight, L.worldAoSize,
                                       L.worldAoField, L.worldAoParams, p, n);
    vec3 sky = albedo * invPi *
               probeSkyIrradiance(ps, ao, n, int(gi.neutral.w + 0.5), L.sky[0].rgb, L.sky[1].rgb,
                                  L.sky[2].rgb, L.sky[3].rgb, L.sky[4].rgb, L.sky[5].rgb);

    vec4 e = probeGiIrradiance(probeAtlas, probeInfo, gi, p, n);
    vec3 indirect = probeIndirectRadiance(e.rgb, gi.light.rgb, albedo);

    outDirect = vec4(direct * L.terms.x, mask);
    outSky = vec4(sky * L.terms.y, ao);
    outIndirect = vec4(indirect * L.terms.z, e.a);
}
