// Probe GI: the indirect light of a pixel from the streamed probe sectors. C++ and GLSL both
// compile this file (shaders/shared/common.h); docs/renderer.md ("Probe GI") walks through it.
// probeGiIrradiance() below is the whole evaluation: shaders/lighting.frag.glsl calls it with its
// textures, src/render/probe_gi_reference.cpp calls it with the CPU copy of the same atlas.
//
// Per pixel (world position p, unit normal n, albedo a):
//  1. The 4 probe columns around p.xy (column centres at origin + (g + 0.5) * spacing) get bilinear
//     weights b_k. Each column's probe is looked up in its sector's slot (toroidal, as the streamer
//     places it); a probe counts only if its sector is resident and the probe is not empty (v_k).
//     A column may hold up to K probes on different walkable levels (height layers, ordered from
//     the highest down; docs/bake-format.md, "LAYR"): the pixel takes the highest layer whose
//     ground (probe z - probeHeight) lies at most kProbeLayerTolerance above it, or the lowest
//     layer when it is below all of them (probeLayerCovers) — the arcade floor under a gallery,
//     the gallery's own floor on it. One layer per column, so K = 1 is the 2.5D evaluation.
//  2. Height weight h_k: 1 while the pixel is within heightFadeStart of the ground the probe stands
//     on (probe z - probeHeight), falling linearly to 0 at heightFadeEnd (a roof pixel gets
//     nothing from a street probe 8 m below it).
//  3. Each probe's 4 basis irradiances (normalized, 8-bit decoded with the probe's own scale M,
//     shaders/shared/encoding.h decodeIrradianceScaledUnorm4) are
//     blended between the two baked times around the hour (encoding.h timeBlend), then the weighted
//     mean over the probes with weights w_k = b_k v_k h_k is taken per basis direction and
//     reconstructed for n with basis.h reconstructIrradianceFor and the bake's basis.
//  4. Confidence c = saturate(sum(w_k) * confidenceScale) (with the default 2, probes covering half
//     the bilinear footprint count fully) times the distance fade f = 1 - smoothstep(fadeStart,
//     fadeEnd, |p.xy - camera.xy|), which reaches 0 before the edge of the 5 x 5 window. The
//     normalized irradiance is mix(neutral, probe value, c * f).
//  5. De-normalization and albedo: outgoing radiance L = a / pi * E * (main-light colour *
//     intensity) — the probes hold irradiance for a main light of irradiance 1 (docs/design.md).
#ifndef MERIDIAN_SHARED_PROBE_GI_H
#define MERIDIAN_SHARED_PROBE_GI_H

#include "basis.h"
#include "common.h"
#include "encoding.h"
#include "render_math.h"

MERIDIAN_SHARED_BEGIN

SHARED_CONST int kProbeWindowSide = 5;
SHARED_CONST int kProbeWindowSlots = 25;

// Slot tag states (ProbeGiConstants slotTag[s].z); the same values as runtime::SlotState.
SHARED_CONST int kSlotUnassigned = 0;
SHARED_CONST int kSlotEmpty = 1;
SHARED_CONST int kSlotLoaded = 2;

// The GPU constant block of the probe GI (std140 and scalar layouts agree: vec4 / ivec4 only).
struct ProbeGiConstants {
    vec4 grid;    // x, y: grid origin (m); z: column spacing (m); w: sector size (m)
    ivec4 sizes;  // x: probes per sector side N; y: baked times T; z: time lo; w: time hi
    vec4 blend;   // x: weight of time hi; y: probe height above its ground (m);
                  // z, w: height fade start, end (m)
    vec4 fade;    // x, y: distance fade start, end (m, XY from the camera); z: confidence scale;
                  // w: 1 when probe GI is on, 0 when off (then the neutral colour alone)
    vec4 camera;  // xyz: camera position (m); w: the bake's basis (basis.h kBasisSeed, kBasisSh1)
    vec4 neutral; // rgb: the normalized irradiance used where no probe applies; w: the sky term
                  // (kProbeSky* in probe_sky.h: 0 world AO alone, 1 probe sky, 2 refined)
    vec4 light;   // rgb: main-light colour * intensity (de-normalization); w: height layers K in
                  // the atlas (1..kMaxProbeLayers)
    ivec4 slotTag[25]; // per slot: xy sector (i, j) it stands for, z state (kSlot*), w unused
};
SHARED_SIZE_CHECK(ProbeGiConstants, 7 * 16 + 25 * 16);

// Non-negative integer modulo (GLSL's % is undefined for negative operands).
SHARED_FN int probeModPositive(int a, int m) {
    int r = a - m * (a / m);
    return r < 0 ? r + m : r;
}

// Integer floor division for possibly negative a (m > 0).
SHARED_FN int probeFloorDiv(int a, int m) {
    int q = a / m;
    if (q * m > a) q -= 1;
    return q;
}

SHARED_FN int probeSlotOfSector(ivec2 sector) {
    return probeModPositive(sector.x, kProbeWindowSide) +
           kProbeWindowSide * probeModPositive(sector.y, kProbeWindowSide);
}

// The probe atlas: the 25 slots' sector textures side by side, slot (sx, sy) = (s mod 5, s / 5) at
// texel offset (sx * 3N, sy * (T + 1) N); each sector texture keeps its bake layout (x = u * 3 +
// channel, y = time * N + v), and its sky set (the file's SKYS) follows as one more "time", T.
// Beside it the info atlas, one texel per probe: slot offset (sx * N, sy * N), texel (u, v)
// holding (probe z, 1 if the probe is not empty else 0, the probe's encoding scale M, its sky
// scale or -1 when its sector has no sky set): the scales come with the texel the pass fetches
// anyway, so decoding stays one fetch per channel set.
SHARED_FN ivec2 probeAtlasTexel(int slot, int u, int v, int channel, int time, int n, int times) {
    int sx = slot % kProbeWindowSide;
    int sy = slot / kProbeWindowSide;
    return ivec2(sx * 3 * n + u * 3 + channel, sy * (times + 1) * n + time * n + v);
}
SHARED_FN ivec2 probeAtlasSkyTexel(int slot, int u, int v, int channel, int n, int times) {
    return probeAtlasTexel(slot, u, v, channel, times, n, times);
}

// Steps 1 and 2 for corner k of the 4 columns around p (g0 = floor of the column coordinate, f
// its fraction): the probe's slot, height layer, (u, v), info texel and weight (0 when it does not
// count). Probe GI and the probe sky (probe_sky.h) both take their corners from here, so both use
// the same layer of a column.
struct ProbeCorner {
    int slot;
    int layer; // the column's height layer this pixel takes (0 when K = 1)
    int u;
    int v;
    vec4 info;
    float weight;
};
SHARED_FN ivec2 probeInfoTexel(int slot, int u, int v, int n) {
    return ivec2((slot % kProbeWindowSide) * n + u, (slot / kProbeWindowSide) * n + v);
}

// Height layers: layer l of both atlases lies below layer l - 1, each 5 sector rows tall (the
// irradiance atlas 5 (T + 1) N texels per layer: the T times and the sky row; the info atlas 5 N),
// so layer 0 is the 2.5D atlas.
SHARED_CONST int kMaxProbeLayers = 8;
SHARED_FN ivec2 probeAtlasLayerTexel(int slot, int layer, int u, int v, int channel, int time,
                                     int n, int times) {
    return probeAtlasTexel(slot, u, v, channel, time, n, times) +
           ivec2(0, layer * kProbeWindowSide * (times + 1) * n);
}
SHARED_FN ivec2 probeAtlasLayerSkyTexel(int slot, int layer, int u, int v, int channel, int n,
                                        int times) {
    return probeAtlasLayerTexel(slot, layer, u, v, channel, times, n, times);
}
SHARED_FN ivec2 probeInfoLayerTexel(int slot, int layer, int u, int v, int n) {
    return probeInfoTexel(slot, u, v, n) + ivec2(0, layer * kProbeWindowSide * n);
}

// Step 1, layers: whether a pixel at pixelZ takes a column's layer whose probe stands at probeZ
// (its ground probeZ - probeHeight at most this far above the pixel). Layers are tried from the
// highest down; the first that covers the pixel is taken, else the lowest. The tolerance is below
// a floor slab's thickness (the gallery's underside belongs to the arcade below it) and above the
// 0.1 m of rounding between a ray's hit and a G-buffer position on the same floor.
SHARED_CONST float kProbeLayerTolerance = 0.15;
SHARED_FN bool probeLayerCovers(float pixelZ, float probeZ, float probeHeight) {
    return probeZ - probeHeight <= pixelZ + kProbeLayerTolerance;
}

// Continuous column coordinate of p.xy: column g has its centre at origin + (g + 0.5) * spacing.
SHARED_FN vec2 probeGridCoord(vec2 xy, vec2 origin, float spacing) {
    return (xy - origin) / spacing - vec2(0.5, 0.5);
}

// Bilinear weight of corner k (0: (0,0), 1: (1,0), 2: (0,1), 3: (1,1)) for fractional position f.
SHARED_FN float probeBilinearWeight(int k, vec2 f) {
    float wx = (k == 1 || k == 3) ? f.x : 1.0 - f.x;
    float wy = (k >= 2) ? f.y : 1.0 - f.y;
    return wx * wy;
}

// Step 2: weight by the height of the pixel above the probe's ground.
SHARED_FN float probeHeightWeight(float pixelZ, float probeZ, float probeHeight, float fadeStart,
                                  float fadeEnd) {
    float dz = abs(pixelZ - (probeZ - probeHeight));
    return 1.0 - linearStepF(fadeStart, fadeEnd, dz);
}

// Step 4: distance fade, 1 near the camera, 0 from fadeEnd on (smoothstep written out so that C++
// and GLSL round alike).
SHARED_FN float probeDistanceFade(vec2 pixelXY, vec2 cameraXY, float fadeStart, float fadeEnd) {
    float d = length(pixelXY - cameraXY);
    return 1.0 - smoothStepF(fadeStart, fadeEnd, d);
}

SHARED_FN ProbeCorner probeCorner(SharedTexture2D info, ProbeGiConstants c, vec3 p, ivec2 g0,
                                  vec2 f, int k) {
    ProbeCorner r;
    r.slot = 0;
    r.layer = 0;
    r.u = 0;
    r.v = 0;
    r.info = vec4(0.0);
    r.weight = 0.0;
    int nProbes = c.sizes.x;
    // Step 1: the column, its sector, the slot the streamer put that sector in.
    ivec2 col = g0 + ivec2(k & 1, k >> 1);
    ivec2 sector = ivec2(probeFloorDiv(col.x, nProbes), probeFloorDiv(col.y, nProbes));
    r.slot = probeSlotOfSector(sector);
    ivec4 tag = c.slotTag[r.slot];
    if (tag.z != kSlotLoaded || tag.x != sector.x || tag.y != sector.y) return r;
    r.u = col.x - sector.x * nProbes;
    r.v = col.y - sector.y * nProbes;
    // The column's layer for this pixel's height (layer 0 alone when K = 1).
    int layers = int(c.light.w + 0.5);
    layers = layers < 1 ? 1 : (layers > kMaxProbeLayers ? kMaxProbeLayers : layers);
    int layer = -1;
    for (int l = 0; l < layers; ++l) {
        vec4 il = sharedFetch(info, probeInfoLayerTexel(r.slot, l, r.u, r.v, nProbes));
        if (il.y < 0.5) continue;
        layer = l;
        r.info = il;
        if (probeLayerCovers(p.z, il.x, c.blend.y)) break;
    }
    if (layer < 0) return r;
    r.layer = layer;
    // Step 2.
    r.weight = probeBilinearWeight(k, f) *
               probeHeightWeight(p.z, r.info.x, c.blend.y, c.blend.z, c.blend.w);
    return r;
}

// Step 3 for one colour channel texel: 4 basis values at time lo and hi (UNORM fetches), decoded
// with the probe's scale M (docs/bake-format.md, "PSCL") and blended.
SHARED_FN vec4 probeBlendChannel(vec4 unormLo, vec4 unormHi, float t, float scale) {
    return mix(decodeIrradianceScaledUnorm4(unormLo, scale),
               decodeIrradianceScaledUnorm4(unormHi, scale), t);
}

// Step 3 end: reconstruct for normal n from the weighted sums of the red, green and blue texels
// (each holding basis directions 0..3 in x..w), divided by the total weight, with the bake's basis
// (basis.h reconstructIrradianceFor).
SHARED_FN vec3 probeReconstruct(int basis, vec3 n, vec4 sumR, vec4 sumG, vec4 sumB, float sumW) {
    float inv = sumW > 1e-6 ? 1.0 / sumW : 0.0;
    vec4 r = sumR * inv;
    vec4 g = sumG * inv;
    vec4 b = sumB * inv;
    return reconstructIrradianceFor(basis, n, vec3(r.x, g.x, b.x), vec3(r.y, g.y, b.y),
                                    vec3(r.z, g.z, b.z), vec3(r.w, g.w, b.w));
}

// Step 4: the normalized irradiance after the fades.
SHARED_FN vec3 probeFadeToNeutral(vec3 probeIrradiance, float sumW, float confidenceScale,
                                  float distanceFade, vec3 neutral) {
    float c = saturateF(sumW * confidenceScale) * distanceFade;
    return mix(neutral, probeIrradiance, c);
}

// Step 5: outgoing radiance of a Lambertian surface of albedo a lit by normalized irradiance e.
SHARED_FN vec3 probeIndirectRadiance(vec3 e, vec3 lightColorIntensity, vec3 albedo) {
    float invPi = 1.0 / kSharedPi;
    return albedo * invPi * e * lightColorIntensity;
}

// Steps 1 to 4 for a pixel at world position p with unit normal n: rgb the normalized irradiance
// after the fades, a the confidence times the distance fade (the indirect layer's alpha).
// atlas: the probe atlas (R8G8B8A8_UNORM); info: the info atlas (R32G32B32A32_SFLOAT: probe z,
// valid, scale, 0).
SHARED_FN vec4 probeGiIrradiance(SharedTexture2D atlas, SharedTexture2D info, ProbeGiConstants c,
                                 vec3 p, vec3 n) {
    vec3 neutral = vec3(c.neutral);
    if (c.fade.w < 0.5) return vec4(neutral, 0.0);
    int nProbes = c.sizes.x;
    int times = c.sizes.y;
    vec2 g = probeGridCoord(vec2(p), vec2(c.grid), c.grid.z);
    ivec2 g0 = ivec2(floor(g));
    vec2 f = g - vec2(g0);
    vec4 sumR = vec4(0.0);
    vec4 sumG = vec4(0.0);
    vec4 sumB = vec4(0.0);
    float sumW = 0.0;
    for (int k = 0; k < 4; ++k) {
        ProbeCorner pc = probeCorner(info, c, p, g0, f, k);
        float w = pc.weight;
        if (w <= 0.0) continue;
        int slot = pc.slot;
        int u = pc.u;
        int v = pc.v;
        int layer = pc.layer;
        vec4 inf = pc.info;
        // Step 3: per colour channel, the 4 basis values at the two times around the hour.
        vec4 r = probeBlendChannel(
            sharedFetch(atlas,
                        probeAtlasLayerTexel(slot, layer, u, v, 0, c.sizes.z, nProbes, times)),
            sharedFetch(atlas,
                        probeAtlasLayerTexel(slot, layer, u, v, 0, c.sizes.w, nProbes, times)),
            c.blend.x, inf.z);
        vec4 gch = probeBlendChannel(
            sharedFetch(atlas,
                        probeAtlasLayerTexel(slot, layer, u, v, 1, c.sizes.z, nProbes, times)),
            sharedFetch(atlas,
                        probeAtlasLayerTexel(slot, layer, u, v, 1, c.sizes.w, nProbes, times)),
            c.blend.x, inf.z);
        vec4 b = probeBlendChannel(
            sharedFetch(atlas,
                        probeAtlasLayerTexel(slot, layer, u, v, 2, c.sizes.z, nProbes, times)),
            sharedFetch(atlas,
                        probeAtlasLayerTexel(slot, layer, u, v, 2, c.sizes.w, nProbes, times)),
            c.blend.x, inf.z);
        sumR += w * r;
        sumG += w * gch;
        sumB += w * b;
        sumW += w;
    }
    vec3 e = probeReconstruct(int(c.camera.w + 0.5), n, sumR, sumG, sumB, sumW);
    // Step 4.
    float fade = probeDistanceFade(vec2(p), vec2(c.camera), c.fade.x, c.fade.y);
    float confidence = saturateF(sumW * c.fade.z) * fade;
    return vec4(probeFadeToNeutral(e, sumW, c.fade.z, fade, neutral), confidence);
}

MERIDIAN_SHARED_END

#endif
