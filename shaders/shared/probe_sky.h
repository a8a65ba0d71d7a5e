// The sky in the probes: the sky term of a pixel from the probes' sky sets (the bake file's SKYS,
// docs/bake-format.md), with the top-down world AO as the fallback beyond the probes. C++ and GLSL
// both compile this file (shaders/shared/common.h); shaders/lighting.frag.glsl calls
// probeSkyIrradiance, src/render/probe_gi_reference.cpp evaluateSkyLight the same function on the
// CPU copy of the atlas. docs/renderer.md ("The sky in the probes") gives the measurements that
// chose the default.
//
// A probe's sky set S_i is the irradiance in basis direction i from a sky of unit radiance,
// divided by pi: directly (what the probe sees of the sky) and after the bounces (sky light the
// world reflects). Per pixel:
//  1. The 4 probes around p with the probe-GI weights and height layer (probe_gi.h probeCorner),
//     decoded with the probe's sky scale (info.w; -1: the sector has no sky set or the probe is a
//     height layer's, docs/bake-format.md "LAYR": the probe does not count), their
//     weighted mean reconstructed for n: S(n). Confidence c = saturate(sum w * confidenceScale)
//     times the camera-distance fade, as for probe GI.
//  2. De-normalization by the weather's sky: S is for a uniform sky of unit radiance, for which
//     the ambient cube would be U = (1/2, 1/2, 1/2, 1/2, 1, 0) (per pi). The weather's cube C
//     gives, per direction, the equivalent uniform radiance C/U; the down face, which the open
//     sky does not light (its light is all reflected), takes the up face's:
//        D(n) = cube(n; C with C[-Z] = C[+Z]) / cube(n; U with U[-Z] = 1).
//     For a uniform sky D = pi L exactly; a sky brighter towards the sun tilts D towards it.
//  3. E_sky = mix(AO(p, n) * cube(n; C), S(n) * D(n) * r, c): the world AO with the ambient cube
//     beyond the probes (the seed's sky term), the probes' sky where they exist. r = 1 (mode
//     kProbeSkyAlone) or, as the high-frequency refinement between the probes (kProbeSkyRefined),
//     r = AO(p, n) / AO_probes(n), AO_probes the world AO at the probes' own positions for the
//     same normal, weighted as the probes; r is at most 2.
// The sky is counted once: the ambient cube multiplies either the probes' visibility or the world
// AO, never both, and the probes' sun set (probe_gi.h) holds no sky light.
#ifndef MERIDIAN_SHARED_PROBE_SKY_H
#define MERIDIAN_SHARED_PROBE_SKY_H

#include "common.h"
#include "encoding.h"
#include "probe_gi.h"
#include "sky.h"
#include "worldao.h"

MERIDIAN_SHARED_BEGIN

SHARED_CONST int kProbeSkyOff = 0;     // world AO x ambient cube everywhere (the seed's sky term)
SHARED_CONST int kProbeSkyAlone = 1;   // the probes' sky set where probes exist
SHARED_CONST int kProbeSkyRefined = 2; // the probes' sky set x AO(p) / AO at the probes

struct ProbeSkySample {
    vec3 sky;         // S(n): unit-radiance sky irradiance / pi, weighted mean over the probes
    float confidence; // saturate(sum of weights x confidenceScale) x distance fade
    float aoProbes;   // world AO at the probes for n, weighted the same (1 when no probe counts)
};

// Step 1. heights / aoSize / aoField / aoParams: the world-AO texture and constants
// (worldao.h worldAoEvaluate).
SHARED_FN ProbeSkySample probeSkySample(SharedTexture2D atlas, SharedTexture2D info,
                                        ProbeGiConstants c, SharedTexture2D heights, ivec4 aoSize,
                                        vec4 aoField, vec4 aoParams, vec3 p, vec3 n) {
    int nProbes = c.sizes.x;
    int times = c.sizes.y;
    vec2 g = probeGridCoord(vec2(p), vec2(c.grid), c.grid.z);
    ivec2 g0 = ivec2(floor(g));
    vec2 f = g - vec2(g0);
    vec4 sumR = vec4(0.0);
    vec4 sumG = vec4(0.0);
    vec4 sumB = vec4(0.0);
    float sumW = 0.0;
    float sumAo = 0.0;
    for (int k = 0; k < 4; ++k) {
        ProbeCorner pc = probeCorner(info, c, p, g0, f, k);
        float w = pc.weight;
        if (w <= 0.0 || pc.info.w < 0.0) continue;
        float scale = pc.info.w;
        sumR += w * decodeIrradianceScaledUnorm4(
                        sharedFetch(atlas, probeAtlasLayerSkyTexel(pc.slot, pc.layer, pc.u, pc.v, 0,
                                                                   nProbes, times)),
                        scale);
        sumG += w * decodeIrradianceScaledUnorm4(
                        sharedFetch(atlas, probeAtlasLayerSkyTexel(pc.slot, pc.layer, pc.u, pc.v, 1,
                                                                   nProbes, times)),
                        scale);
        sumB += w * decodeIrradianceScaledUnorm4(
                        sharedFetch(atlas, probeAtlasLayerSkyTexel(pc.slot, pc.layer, pc.u, pc.v, 2,
                                                                   nProbes, times)),
                        scale);
        // The probe stands at its column's centre.
        ivec2 col = g0 + ivec2(k & 1, k >> 1);
        vec3 at = vec3(c.grid.x + (float(col.x) + 0.5) * c.grid.z,
                       c.grid.y + (float(col.y) + 0.5) * c.grid.z, pc.info.x);
        sumAo += w * worldAoEvaluate(heights, aoSize, aoField, aoParams, at, n);
        sumW += w;
    }
    ProbeSkySample s;
    s.sky = probeReconstruct(int(c.camera.w + 0.5), n, sumR, sumG, sumB, sumW);
    float fade = probeDistanceFade(vec2(p), vec2(c.camera), c.fade.x, c.fade.y);
    s.confidence = saturateF(sumW * c.fade.z) * fade;
    s.aoProbes = sumW > 1e-6 ? sumAo / sumW : 1.0;
    return s;
}

// Step 2: the weather's sky as the equivalent uniform radiance x pi seen by a surface facing n.
SHARED_FN vec3 probeSkyDenormalization(vec3 n, vec3 posX, vec3 negX, vec3 posY, vec3 negY,
                                       vec3 posZ) {
    vec3 weather = skyAmbientCube(n, posX, negX, posY, negY, posZ, posZ);
    vec3 half3 = vec3(0.5);
    vec3 uniformSky = skyAmbientCube(n, half3, half3, half3, half3, vec3(1.0), vec3(1.0));
    return weather / uniformSky;
}

// Step 3: the sky irradiance of a pixel (the ambient cube's six colours +X, -X, +Y, -Y, +Z, -Z;
// aoPixel the world AO at the pixel for n).
SHARED_FN vec3 probeSkyIrradiance(ProbeSkySample s, float aoPixel, vec3 n, int mode, vec3 posX,
                                  vec3 negX, vec3 posY, vec3 negY, vec3 posZ, vec3 negZ) {
    vec3 fallback = aoPixel * skyAmbientCube(n, posX, negX, posY, negY, posZ, negZ);
    if (mode == kProbeSkyOff) return fallback;
    float r = 1.0;
    if (mode == kProbeSkyRefined) r = minF(aoPixel / maxF(s.aoProbes, 0.05), 2.0);
    vec3 probe = s.sky * probeSkyDenormalization(n, posX, negX, posY, negY, posZ) * r;
    return mix(fallback, probe, s.confidence);
}

MERIDIAN_SHARED_END

#endif
