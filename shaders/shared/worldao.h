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

MERIDIAN_SHARED_END

#endif
