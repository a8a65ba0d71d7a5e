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
    if (i == 0) return vec3(0.81649658, 0.0, 0.57735027); // ( sqrt(2/3), 0, 1/sqrt(3))
    if (i == 1)
        return vec3(-0.40824829, 0.70710678, 0.57735027); // (-1/sqrt(6),  1/sqrt(2), 1/sqrt(3))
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

// The bake file's basis (INFO basis, docs/probe-basis.md "Which basis"). Both store 4 values per
// colour channel for the directions b_i above; they differ in what the values are and how they
// are blended.
//   kBasisSeed: E_i is the irradiance of a surface facing b_i; squared-cosine blend (above).
//   kBasisSh1:  E_i is the irradiance for normal b_i of the radiance's spherical-harmonic
//               projection up to l = 1 (Ramamoorthi and Hanrahan, SIGGRAPH 2001): a function
//               c + dot(d, n) of the normal, which the 4 values fix exactly.
SHARED_CONST int kBasisSeed = 0;
SHARED_CONST int kBasisSh1 = 1;

// kBasisSh1: the weights with E(n) = sum w_i E_i for the linear function through the 4 values.
// With s = c the constant term, E_i = s + dot(d, b_i); b0..b2 orthonormal give
// d = sum_{i<3} (E_i - s) b_i, and b3 = -(b0 + b1 + b2) / sqrt(3) gives
// s = (E_3 + (E_0 + E_1 + E_2) / sqrt(3)) / (1 + sqrt(3)); so, with m = (1 - sqrt(3) n.z) / (1 +
// sqrt(3)): w_3 = m, w_i = dot(n, b_i) + m / sqrt(3). n = b_i gives w_i = 1 exactly, the weights
// sum to 1 and may be negative (a linear function is extrapolated, not blended).
SHARED_FN vec4 basisWeightsSh1(vec3 n) {
    float m = (float(1.0) - float(1.7320508) * n.z) * float(0.36602540); // 1 / (1 + sqrt(3))
    float mi = m * float(0.57735027);                                    // m / sqrt(3)
    return vec4(dot(n, basisDirection(0)) + mi, dot(n, basisDirection(1)) + mi,
                dot(n, basisDirection(2)) + mi, m);
}

// The weights of either basis.
SHARED_FN vec4 basisWeightsFor(int basis, vec3 n) {
    if (basis == kBasisSh1) return basisWeightsSh1(n);
    return basisWeights(n);
}

// Irradiance for normal n from the 4 stored values of either basis; an SH L1 irradiance can dip
// below 0 opposite a strong source, which no surface receives, so it is clamped there.
SHARED_FN vec3 reconstructIrradianceFor(int basis, vec3 n, vec3 e0, vec3 e1, vec3 e2, vec3 e3) {
    vec4 w = basisWeightsFor(basis, n);
    return max(w.x * e0 + w.y * e1 + w.z * e2 + w.w * e3, vec3(0.0));
}

MERIDIAN_SHARED_END

#endif
