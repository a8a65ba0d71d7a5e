// The full-screen lighting pass, as the shipped renderer did it: in one pass per pixel, the sun
// shadow mask (cascade selection + PCF), the probe GI, and the sky light with world AO.
// Outputs (src/render/lighting_pass.h), linear radiance:
//   0 direct   rgb: albedo / pi * E_light * max(n.l, 0) * shadow; a: the shadow mask
//   1 sky      rgb: albedo / pi * E_sky(n) * worldAO;              a: world AO
//   2 indirect rgb: probe GI (shaders/shared/probe_gi.h);          a: GI confidence * fade
#version 460
#include "shared/frame.h"
#include "shared/probe_gi.h"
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
layout(set = 0, binding = 5) uniform sampler2D probeInfo;     // RG32F: z, valid
layout(set = 0, binding = 6) uniform sampler2D worldAoHeight; // RG32F: r blurred height
layout(std140, set = 0, binding = 7) uniform LightingBlock {
    LightingConstants L;
};
layout(std140, set = 0, binding = 8) uniform ProbeBlock {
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

// ---- World AO: bilinear fetch of the blurred height (the same weights as HeightField::sample) --
float blurredHeight(vec2 xy) {
    ivec2 size = L.worldAoSize.xy;
    vec2 texel = L.worldAoField.zw / vec2(size);
    vec2 g = (xy - L.worldAoField.xy) / texel - 0.5;
    ivec2 g0 = ivec2(floor(g));
    vec2 f = g - vec2(g0);
    ivec2 hi = size - 1;
    float h00 = texelFetch(worldAoHeight, clamp(g0, ivec2(0), hi), 0).r;
    float h10 = texelFetch(worldAoHeight, clamp(g0 + ivec2(1, 0), ivec2(0), hi), 0).r;
    float h01 = texelFetch(worldAoHeight, clamp(g0 + ivec2(0, 1), ivec2(0), hi), 0).r;
    float h11 = texelFetch(worldAoHeight, clamp(g0 + ivec2(1, 1), ivec2(0), hi), 0).r;
    return mix(mix(h00, h10, f.x), mix(h01, h11, f.x), f.y);
}

float worldAo(vec3 p, vec3 n) {
    if (L.worldAoSize.z == 0) return 1.0;
    vec2 xy = worldAoLookup(p, n, L.worldAoParams.x);
    return worldAoFromHeight(blurredHeight(xy), p.z, L.worldAoParams);
}

// ---- Probe GI: mirrored line for line by evaluateProbeIrradiance (probe_gi_reference.cpp) ----
vec4 probeGi(vec3 p, vec3 n) {
    vec3 neutral = gi.neutral.rgb;
    if (gi.fade.w < 0.5) return vec4(neutral, 0.0);
    int nProbes = gi.sizes.x;
    int times = gi.sizes.y;
    vec2 g = probeGridCoord(p.xy, gi.grid.xy, gi.grid.z);
    ivec2 g0 = ivec2(floor(g));
    vec2 f = g - vec2(g0);
    vec4 sumR = vec4(0.0), sumG = vec4(0.0), sumB = vec4(0.0);
    float sumW = 0.0;
    for (int k = 0; k < 4; ++k) {
        ivec2 col = g0 + ivec2(k & 1, k >> 1);
        ivec2 sector = ivec2(probeFloorDiv(col.x, nProbes), probeFloorDiv(col.y, nProbes));
        int slot = probeSlotOfSector(sector);
        ivec4 tag = gi.slotTag[slot];
        if (tag.z != kSlotLoaded || tag.x != sector.x || tag.y != sector.y) continue;
        int u = col.x - sector.x * nProbes;
        int v = col.y - sector.y * nProbes;
        vec2 inf = texelFetch(probeInfo, probeInfoTexel(slot, u, v, nProbes), 0).rg;
        if (inf.y < 0.5) continue;
        float w = probeBilinearWeight(k, f) *
                  probeHeightWeight(p.z, inf.x, gi.blend.y, gi.blend.z, gi.blend.w);
        if (w <= 0.0) continue;
        vec4 r = probeBlendChannel(
            texelFetch(probeAtlas, probeAtlasTexel(slot, u, v, 0, gi.sizes.z, nProbes, times), 0),
            texelFetch(probeAtlas, probeAtlasTexel(slot, u, v, 0, gi.sizes.w, nProbes, times), 0),
            gi.blend.x);
        vec4 gch = probeBlendChannel(
            texelFetch(probeAtlas, probeAtlasTexel(slot, u, v, 1, gi.sizes.z, nProbes, times), 0),
            texelFetch(probeAtlas, probeAtlasTexel(slot, u, v, 1, gi.sizes.w, nProbes, times), 0),
            gi.blend.x);
        vec4 b = probeBlendChannel(
            texelFetch(probeAtlas, probeAtlasTexel(slot, u, v, 2, gi.sizes.z, nProbes, times), 0),
            texelFetch(probeAtlas, probeAtlasTexel(slot, u, v, 2, gi.sizes.w, nProbes, times), 0),
            gi.blend.x);
        sumR += w * r;
        sumG += w * gch;
        sumB += w * b;
        sumW += w;
    }
    vec3 e = probeReconstruct(n, sumR, sumG, sumB, sumW);
    float fade = probeDistanceFade(p.xy, gi.camera.xy, gi.fade.x, gi.fade.y);
    float confidence = saturateF(sumW * gi.fade.z) * fade;
    return vec4(probeFadeToNeutral(e, sumW, gi.fade.z, fade, neutral), confidence);
}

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

    float ao = worldAo(p, n);
    vec3 sky = albedo * invPi * ao *
               skyAmbientCube(n, L.sky[0].rgb, L.sky[1].rgb, L.sky[2].rgb, L.sky[3].rgb,
                              L.sky[4].rgb, L.sky[5].rgb);

    vec4 e = probeGi(p, n);
    vec3 indirect = probeIndirectRadiance(e.rgb, gi.light.rgb, albedo);

    outDirect = vec4(direct * L.terms.x, mask);
    outSky = vec4(sky * L.terms.y, ao);
    outIndirect = vec4(indirect * L.terms.z, e.a);
}
