// The GPU constant blocks of the deferred frame (src/render/frame.cpp fills them). C++ and GLSL
// both compile this file (shaders/shared/common.h). Members are vec4 / ivec4 / mat4 only, so that
// std140 (GLSL uniform blocks) and the C++ struct (glm) have the same layout without padding
// rules: byte offsets are 16 * (index of the vec4 slot), listed in the comments.
#ifndef MERIDIAN_SHARED_FRAME_H
#define MERIDIAN_SHARED_FRAME_H

#include "common.h"
#include "worldao.h"

MERIDIAN_SHARED_BEGIN

// The lighting and compose passes' constants (uniform block, std140).
struct LightingConstants {
    mat4 invViewProj;     //   0: clip -> world, for the sky behind geometry
    vec4 camera;          //  64: xyz camera position (m)
    vec4 lightDirection;  //  80: xyz unit vector towards the main light; w: 1 shadows on
    vec4 lightIrradiance; //  96: rgb main-light colour * intensity (irradiance facing it)
    vec4 sky[6];          // 112: ambient cube faces +X, -X, +Y, -Y, +Z, -Z (irradiance)
    vec4 shadow;          // 208: x map size (texels), y normal-offset scale, z PCF on, w depth bias
    mat4 cascade[4];      // 224: world -> (u, v, depth) of each cascade
    vec4 cascadeTexel;    // 480: world size of one texel in each cascade (m)
    vec4 cascadeFar;      // 496: far split distance of each cascade (m)
    vec4 worldAoField;    // 512: WorldAoConstants::field
    vec4 worldAoParams;   // 528: WorldAoConstants::params
    ivec4 worldAoSize;    // 544: xy height-field texels; z: 1 world AO on
    vec4 terms;           // 560: x direct on, y sky on, z indirect on, w unused
};
SHARED_SIZE_CHECK(LightingConstants, 576);

// Push constants of the G-buffer pass (vertex + fragment; 128 bytes, the guaranteed minimum).
// Left zero past `camera` (exposure.z = 0), every up-facing surface counts as exposed to the rain.
struct GBufferPush {
    mat4 viewProj;     //   0
    vec4 camera;       //  64: xyz camera position; w: weather wetness 0..1
    vec4 worldAoField; //  80: WorldAoConstants::field (the texture's origin and size, m)
    vec4 exposure;     //  96: x rain-exposure bias (m), y fade (m), z 1: mask wetness by exposure
    ivec4 worldAoSize; // 112: xy world-AO texels
};
SHARED_SIZE_CHECK(GBufferPush, 128);

// Push constants of the tone-map pass.
struct ToneMapPush {
    vec4 params; // x exposure multiplier, yzw unused
};
SHARED_SIZE_CHECK(ToneMapPush, 16);

MERIDIAN_SHARED_END

#endif
