// Screen-space reflections: the constants and formulas the SSR shaders (shaders/ssr_*.comp.glsl)
// and the CPU side (src/render/ssr_pass.cpp, tests/render/ssr_test.cpp) share. C++ and GLSL both
// compile this file (shaders/shared/common.h); docs/ssr.md describes the technique.
#ifndef MERIDIAN_SHARED_SSR_H
#define MERIDIAN_SHARED_SSR_H

#include "common.h"
#include "render_math.h"

MERIDIAN_SHARED_BEGIN

// Uniform block of the SSR passes (std140; vec4 / mat4 members only, offsets in bytes).
struct SsrConstants {
    mat4 viewProj;  //   0: world -> clip
    vec4 camera;    //  64: xyz camera position; w frame jitter 0..1
    vec4 sky[6];    //  80: ambient cube +X, -X, +Y, -Y, +Z, -Z (irradiance)
    vec4 march;     // 176: x max distance (m), y thickness (m), z steps, w refinement steps
    vec4 surface;   // 192: x max roughness, y F0, z reflectance threshold, w max blur (half texels)
    vec4 upsample;  // 208: x reflectance tolerance, y plane tolerance (x distance), z 1: SSAO bound,
                    //      w unused
    ivec4 size;     // 224: xy full extent, zw half extent
    ivec4 tiles;    // 240: xy tile count (full-resolution tiles of kSsrTileSize), zw unused
};
SHARED_SIZE_CHECK(SsrConstants, 256);

// A tile of the reflection mask: 16 x 16 full-resolution pixels = 8 x 8 half-resolution pixels,
// one workgroup of the ray march.
SHARED_CONST int kSsrTileSize = 16;
// Threads per workgroup of the ray march, which runs one thread per listed reflective pixel.
SHARED_CONST int kSsrMarchGroup = 64;

// How much of the light a pixel reflects specularly, as SSR shows it: Schlick's Fresnel
// (Schlick, "An Inexpensive BRDF Model for Physically-based Rendering", 1994) with the grazing
// value limited by gloss (Lagarde, "Adopting a physically based shading model", 2011: rough
// surfaces do not reach full reflectance at grazing angles), faded out between 0.7 and 1 times
// the roughness cut-off so that no tile edge shows where SSR stops.
SHARED_FN float ssrReflectance(float nDotV, float roughness, float f0, float maxRoughness) {
    float c = saturateF(nDotV);
    float m = 1.0 - c;
    float m5 = m * m * m * m * m;
    float f90 = maxF(1.0 - roughness, f0);
    float fresnel = f0 + (f90 - f0) * m5;
    float fade = 1.0 - smoothStepF(0.7 * maxRoughness, maxRoughness, roughness);
    return fresnel * fade;
}

// Blur radius (half-resolution texels) of a pixel of this roughness: 0 for a mirror, growing
// linearly to maxRadius at the roughness cut-off (the reflection lobe widens with roughness).
SHARED_FN float ssrBlurRadius(float roughness, float maxRoughness, float maxRadius) {
    return maxRadius * saturateF(roughness / maxF(maxRoughness, 1e-4));
}

// March distance of step i of n (i = 1..n) over maxDistance: quadratic, so that steps near the
// reflecting surface are short (contact reflections) and far ones long.
SHARED_FN float ssrStepDistance(float i, float n, float maxDistance) {
    float f = i / n;
    return maxDistance * f * f;
}

MERIDIAN_SHARED_END

#endif
