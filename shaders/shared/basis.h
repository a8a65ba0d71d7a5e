// The 4 irradiance basis directions of a probe, and the weights that rebuild irradiance for any
// normal from the 4 stored values. C++ and GLSL both compile this file (shaders/shared/common.h);
// docs/probe-basis.md explains the choice.
//
// Directions 0..2 are the Half-Life 2 ambient basis (McTaggart, "Half-Life 2 / Valve Source
// Shading", GDC 2004): three orthonormal vectors 120° apart in azimuth, 35.26° above the horizon
// (z = 1/sqrt(3)). Direction 3 is the "wrap-around" vector straight down, which catches the bounce
// from the ground. In world axes (+X east, +Y north, +Z up): b0 leans east, b1 north-west,
// b2 south-west.
#ifndef MERIDIAN_SHARED_BASIS_H
#define MERIDIAN_SHARED_BASIS_H

#include "common.h"

MERIDIAN_SHARED_BEGIN

SHARED_CONST int kBasisCount = 4;

// b_i, unit length. b0, b1, b2 are mutually orthogonal; each has dot(b_i, b3) = -1/sqrt(3).
SHARED_FN vec3 basisDirection(int i) {
    if (i == 0) return vec3(0.81649658, 0.0, 0.57735027);         // ( sqrt(2/3), 0, 1/sqrt(3))
    if (i == 1) return vec3(-0.40824829, 0.70710678, 0.57735027); // (-1/sqrt(6),  1/sqrt(2), 1/sqrt(3))
    if (i == 2) return vec3(-0.40824829, -0.70710678, 0.57735027);
    return vec3(0.0, 0.0, -1.0);
}

// Reconstruction weights for a unit normal n: w_i = max(dot(n, b_i), 0)^2, normalized to sum 1.
// Because b0..b2 are orthonormal and b3 is opposite their mean, n = b_i gives w_i = 1 exactly, so
// the stored value is returned unchanged in each basis direction; the weights are continuous in n.
SHARED_FN vec4 basisWeights(vec3 n) {
    vec4 d = vec4(dot(n, basisDirection(0)), dot(n, basisDirection(1)), dot(n, basisDirection(2)),
                  dot(n, basisDirection(3)));
    vec4 w = max(d, vec4(0.0));
    w = w * w;
    float sum = w.x + w.y + w.z + w.w;
    return w / max(sum, float(1e-8));
}

// Irradiance for normal n from the 4 basis irradiances (RGB each).
SHARED_FN vec3 reconstructIrradiance(vec3 n, vec3 e0, vec3 e1, vec3 e2, vec3 e3) {
    vec4 w = basisWeights(n);
    return w.x * e0 + w.y * e1 + w.z * e2 + w.w * e3;
}

MERIDIAN_SHARED_END

#endif
