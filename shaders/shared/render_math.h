// Small scalar helpers for the renderer's shared headers. C++ and GLSL both compile this file
// (shaders/shared/common.h). They exist because in C++ the unsuffixed literals the shared rules
// require are doubles, and glm's max / clamp do not deduce a type from (float, double); spelled out
// with comparisons, both languages compute the same thing.
#ifndef MERIDIAN_SHARED_RENDER_MATH_H
#define MERIDIAN_SHARED_RENDER_MATH_H

#include "common.h"

MERIDIAN_SHARED_BEGIN

SHARED_FN float saturateF(float x) {
    if (x < 0.0) return 0.0;
    if (x > 1.0) return 1.0;
    return x;
}

SHARED_FN float maxF(float a, float b) {
    return a > b ? a : b;
}
SHARED_FN float minF(float a, float b) {
    return a < b ? a : b;
}

// Linear interpolation of two scalars (GLSL's mix; in C++ written out as glm's x (1 - a) + y a,
// since an unqualified mix(float, float, float) could find another namespace's mix first).
#ifdef __cplusplus
inline float mixF(float a, float b, float t) {
    return a * (1.0f - t) + b * t; // glm's and GLSL's mix, written out (also without glm)
}
#else
float mixF(float a, float b, float t) {
    return mix(a, b, t);
}
#endif

// (x - a) / (b - a) clamped to [0, 1]; a guarded against b <= a.
SHARED_FN float linearStepF(float a, float b, float x) {
    return saturateF((x - a) / maxF(b - a, 1e-6));
}

// Hermite smoothstep, as GLSL's built-in defines it.
SHARED_FN float smoothStepF(float a, float b, float x) {
    float t = linearStepF(a, b, x);
    return t * t * (3.0 - 2.0 * t);
}

MERIDIAN_SHARED_END

#endif
