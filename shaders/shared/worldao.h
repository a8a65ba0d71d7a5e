// World ambient occlusion: how much of the sky a pixel sees, estimated from the world's top-down
// height field blurred by a 7x7 Gaussian (scene/heightfield.h blurHeightField7x7). C++ and GLSL
// both compile this file (shaders/shared/common.h); docs/renderer.md ("Sky light and world AO")
// explains the constants, which the renderer exposes as options (render/frame.h WorldAoSettings).
//
// The blurred height H(x, y) is the mean height of the surfaces around (x, y) within ~2 sigma
// (sigma = 1.5 texels). A pixel lying below H sits in a street, courtyard or under eaves whose
// surroundings rise above it, and sees less sky the deeper it lies:
//
//     lookup = p.xy + n.xy * normalOffset         (walls look out into the open side they face,
//                                                  not at their own roof line)
//     depth  = H(lookup) - p.z - bias             (metres below the surrounding surface height)
//     ao     = 1 - strength * saturate(depth / falloff)
//
// so an open square or a roof top gets 1, and the floor of a street as deep as `falloff` gets
// 1 - strength. The sky light is E_sky(n) * ao (shaders/shared/sky.h).
#ifndef MERIDIAN_SHARED_WORLDAO_H
#define MERIDIAN_SHARED_WORLDAO_H

#include "common.h"
#include "render_math.h"

MERIDIAN_SHARED_BEGIN

struct WorldAoConstants {
    vec4 field;  // xy: height-field origin (m, south-west corner); zw: size (m)
    vec4 params; // x: normal offset (m); y: bias (m); z: falloff (m); w: strength (0..1)
};
// The texture (render/world_ao.h) is RG32F: r the blurred height (world AO), g the topmost
// surface height, unblurred (rain exposure, below).

// Where to read the blurred height for a pixel at p with unit normal n.
SHARED_FN vec2 worldAoLookup(vec3 p, vec3 n, float normalOffset) {
    return vec2(p.x, p.y) + vec2(n.x, n.y) * normalOffset;
}

// Texture coordinate of a world XY in the height-field texture (row 0 = south edge = v 0).
SHARED_FN vec2 worldAoUv(vec2 xy, vec4 field) {
    return (xy - vec2(field.x, field.y)) / vec2(field.z, field.w);
}

// AO from the blurred height at the lookup point and the pixel's height.
SHARED_FN float worldAoFromHeight(float blurredHeight, float pixelZ, vec4 params) {
    float depth = blurredHeight - pixelZ - params.y;
    return 1.0 - params.w * saturateF(depth / maxF(params.z, 1e-4));
}

// The blurred height at xy: bilinear over the 4 texel centres around it, texels clamped to the
// grid (the weights of HeightField::sample). heights: the world-AO texture (r = blurred height),
// size: its texels, field: WorldAoConstants::field.
SHARED_FN float worldAoBlurredHeight(SharedTexture2D heights, ivec2 size, vec4 field, vec2 xy) {
    vec2 texel = vec2(field.z, field.w) / vec2(size);
    vec2 g = (xy - vec2(field.x, field.y)) / texel - vec2(0.5);
    ivec2 g0 = ivec2(floor(g));
    vec2 f = g - vec2(g0);
    ivec2 hi = size - ivec2(1);
    float h00 = sharedFetch(heights, clamp(g0, ivec2(0), hi)).x;
    float h10 = sharedFetch(heights, clamp(g0 + ivec2(1, 0), ivec2(0), hi)).x;
    float h01 = sharedFetch(heights, clamp(g0 + ivec2(0, 1), ivec2(0), hi)).x;
    float h11 = sharedFetch(heights, clamp(g0 + ivec2(1, 1), ivec2(0), hi)).x;
    return mixF(mixF(h00, h10, f.x), mixF(h01, h11, f.x), f.y);
}

// The whole world-AO lookup of a pixel at p with unit normal n (the lighting pass's sky term).
// size: xy the texture's texels, z 1 when world AO is on (0: the result is 1).
SHARED_FN float worldAoEvaluate(SharedTexture2D heights, ivec4 size, vec4 field, vec4 params,
                                vec3 p, vec3 n) {
    if (size.z == 0) return 1.0;
    vec2 xy = worldAoLookup(p, n, params.x);
    return worldAoFromHeight(worldAoBlurredHeight(heights, ivec2(size.x, size.y), field, xy), p.z,
                             params);
}

// ---- Rain exposure (the wet look of docs/ssr.md) ----
// Rain falls (nearly) straight down, so a surface is out of the rain when the world's topmost
// surface above its XY lies higher than it: under an arcade, an awning or eaves. The world-AO
// texture carries that topmost height (the unblurred height field, before the 7x7 blur) in its
// second channel. With T the lowest of the 4 texels around p.xy (the bilinear footprint: an
// overhang must cover the whole footprint, so that a street pixel beside a wall, whose footprint
// reaches onto the roof, stays wet):
//
//     cover    = T - p.z - bias                 (metres of structure above the surface)
//     exposure = 1 - saturate(cover / fade)
//
// An open street or a roof top (T = its own height) gets 1; a floor a fade below an overhang
// gets 0. The G-buffer multiplies the weather's wetness by it (shaders/gbuffer.frag.glsl).
// The lower-left texel of the 4-texel footprint around xy (texel values live at texel centres;
// the same convention as HeightField::sample). The caller clamps the 4 texels to the grid.
SHARED_FN ivec2 worldAoFootprint(vec2 xy, vec4 field, ivec2 size) {
    vec2 texel = vec2(field.z, field.w) / vec2(size);
    vec2 g = (xy - vec2(field.x, field.y)) / texel - vec2(0.5);
    return ivec2(floor(g));
}

// params: x bias (m: structure this close above a surface does not shelter it), y fade (m).
SHARED_FN float rainExposureFromHeight(float topHeight, float pixelZ, vec4 params) {
    float cover = topHeight - pixelZ - params.x;
    return 1.0 - saturateF(cover / maxF(params.y, 1e-4));
}

// The whole rain-exposure lookup of a surface at p (the G-buffer's wetness mask): the lowest
// topmost height of the 4-texel footprint (texels clamped to the grid), then
// rainExposureFromHeight. heights: the world-AO texture (g = topmost height), size: its texels,
// field: WorldAoConstants::field; exposure: x bias, y fade, z 1 when the masking is on (0: 1).
SHARED_FN float rainExposureEvaluate(SharedTexture2D heights, ivec2 size, vec4 field, vec4 exposure,
                                     vec3 p) {
    if (exposure.z < 0.5) return 1.0;
    ivec2 g0 = worldAoFootprint(vec2(p), field, size);
    ivec2 hi = size - ivec2(1);
    float t = sharedFetch(heights, clamp(g0, ivec2(0), hi)).y;
    t = minF(t, sharedFetch(heights, clamp(g0 + ivec2(1, 0), ivec2(0), hi)).y);
    t = minF(t, sharedFetch(heights, clamp(g0 + ivec2(0, 1), ivec2(0), hi)).y);
    t = minF(t, sharedFetch(heights, clamp(g0 + ivec2(1, 1), ivec2(0), hi)).y);
    return rainExposureFromHeight(t, p.z, exposure);
}

// Wetness of a surface (Lagarde, "Water drop 2a - Dynamic rain and its effects", 2013): up-facing
// surfaces take the rain (walls stay drier), scaled by the weather's wetness and the exposure.
SHARED_FN float surfaceWetness(float weatherWetness, float normalZ, float exposure) {
    return weatherWetness * saturateF(normalZ * 1.25) * exposure;
}

// What wetness does to the material: porous diffuse surfaces darken (albedo towards ~60 %) and
// get glossier (water fills the micro-surface: roughness towards 0.15).
SHARED_FN float wetAlbedoScale(float wetness) {
    return 1.0 + (0.6 - 1.0) * wetness;
}
SHARED_FN float wetRoughness(float roughness, float wetness) {
    return roughness + (0.15 - roughness) * wetness;
}

MERIDIAN_SHARED_END

#endif
