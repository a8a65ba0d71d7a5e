// Sun shadows: cascade split distances, cascade selection and the PCF kernel. C++ and GLSL both
// compile this file (shaders/shared/common.h). The C++ side fits each cascade's light matrix
// (src/render/cascades.cpp: bounding sphere + texel snapping); docs/renderer.md describes both.
#ifndef MERIDIAN_SHARED_SHADOW_H
#define MERIDIAN_SHARED_SHADOW_H

#include "common.h"
#include "render_math.h"

MERIDIAN_SHARED_BEGIN

SHARED_CONST int kCascadeCount = 4;

// The "practical split scheme" of Zhang, Sun, Xu, Lo, "Parallel-Split Shadow Maps for Large-scale
// Virtual Environments" (VRCIA 2006), eq. 4: the far distance of split i (1..count) is a blend of
// the logarithmic split n (f/n)^(i/N) and the uniform split n + (f - n) i / N, by lambda in [0, 1]
// (1 = logarithmic). Split 0 is the near plane, split N the far plane.
SHARED_FN float cascadeSplitDistance(int i, int count, float nearZ, float farZ, float lambda) {
    float t = float(i) / float(count);
    float logSplit = nearZ * pow(farZ / nearZ, t);
    float uniformSplit = nearZ + (farZ - nearZ) * t;
    return lambda * logSplit + (1.0 - lambda) * uniformSplit;
}

// True when a light-space position (uv in [0, 1]^2, depth in [0, 1]) lies inside a cascade with a
// margin of `borderTexels` texels, so that the whole PCF footprint reads inside the map.
SHARED_FN bool insideCascade(vec3 shadowCoord, float borderTexels, float mapSize) {
    float b = borderTexels / mapSize;
    return shadowCoord.x >= b && shadowCoord.x <= 1.0 - b && shadowCoord.y >= b &&
           shadowCoord.y <= 1.0 - b && shadowCoord.z >= 0.0 && shadowCoord.z <= 1.0;
}

// PCF kernel: 4 x 4 taps of a hardware 2 x 2 bilinear depth comparison, one texel apart, centred
// on the lookup. Each tap already blends 4 texels with bilinear weights, so the 16 taps cover a
// 5 x 5 texel footprint with a separable tent-like falloff (the box-of-bilinear-taps filter, as in
// Bavoil, "Advanced Soft Shadow Mapping Techniques", GDC 2008). Offsets are in texels.
SHARED_CONST int kPcfTapCount = 16;
SHARED_FN vec2 pcfTapOffset(int i) {
    int x = i % 4;
    int y = i / 4;
    return vec2(float(x) - 1.5, float(y) - 1.5);
}
SHARED_CONST float kPcfTapWeight = 1.0 / 16.0;
// The footprint's half width in texels (1.5 for the taps + 1 for the bilinear neighbour).
SHARED_CONST float kPcfBorderTexels = 2.5;

// Receiver offset against shadow acne: the world position is pushed along the normal by a few
// texels of the cascade, more at grazing sun angles (normal-offset shadows, Holbert, "Saying
// Goodbye to Shadow Acne", GDC 2011 poster).
SHARED_FN vec3 shadowNormalOffset(vec3 normal, vec3 toLight, float texelWorldSize, float scale) {
    float cosTheta = saturateF(dot(normal, toLight));
    float sinTheta = sqrt(maxF(1.0 - cosTheta * cosTheta, 0.0));
    float offset = texelWorldSize * scale * (0.5 + sinTheta);
    return normal * offset;
}

MERIDIAN_SHARED_END

#endif
