// The 8-bit encoding of normalized irradiance in sector textures, and the time-of-day blend that
// the runtime and `meridian probe` share. C++ and GLSL both compile this file
// (shaders/shared/common.h); docs/bake-format.md documents both.
//
// The file's encoding is the scaled one below (E = M (q / 255)^3, M per probe). The seed's curve
// first, kept for the comparison `bench_bake --only encoding` prints:
// a stored byte q in [0, 255] means E = kIrradianceMax * (q / 255)^2, i.e. the texel
// holds sqrt(E / kIrradianceMax). The square-root curve spends the 8 bits where the eye and the
// renderer need them (dark bounce light); decoding from a UNORM texture fetch is one multiply-add
// and a square, no pow(). With kIrradianceMax = 2, the step at E = 1 is 0.011 (half step 0.55 %
// relative), at E = 0.1 it is 0.0035, and the first non-zero value is 3.1e-5.
// Normalized one-bounce irradiance stays below 1 in practice (it is at most max albedo times the
// light's irradiance 1, plus the optional ambient term), so [0, 2] leaves headroom; larger values
// clamp to 2.
#ifndef MERIDIAN_SHARED_ENCODING_H
#define MERIDIAN_SHARED_ENCODING_H

#include "common.h"

MERIDIAN_SHARED_BEGIN

// Largest representable normalized irradiance.
SHARED_CONST float kIrradianceMax = 2.0;
// Largest scale of a probe's sky set (docs/bake-format.md, "SKYS"): irradiance from a sky of unit
// radiance divided by pi is 1 on an open surface facing up; the bounces add at most a geometric
// series of the albedo (0.85 at most in the town: 1 / (1 - 0.85) < 7 in theory, under 1.5
// measured), so 4 clamps nothing a real bake holds.
SHARED_CONST float kSkyScaleMax = 4.0;

// x clamped to [0, 1]; written out so that C++ (float against double literals) and GLSL agree.
SHARED_FN float encodingSaturate(float x) {
    if (x < 0.0) return 0.0;
    if (x > 1.0) return 1.0;
    return x;
}

// Normalized irradiance -> byte value (0..255), rounded to nearest. Negative values encode 0.
SHARED_FN uint encodeIrradiance(float e) {
    float s = sqrt(encodingSaturate(e / kIrradianceMax));
    return uint(floor(s * 255.0 + 0.5));
}

// A UNORM texel value u = q / 255 (what a texture fetch returns) -> normalized irradiance.
SHARED_FN float decodeIrradianceUnorm(float u) {
    return kIrradianceMax * u * u;
}
SHARED_FN vec4 decodeIrradianceUnorm4(vec4 u) {
    return kIrradianceMax * u * u;
}

// A byte value q (0..255) -> normalized irradiance.
SHARED_FN float decodeIrradiance(uint q) {
    return decodeIrradianceUnorm(float(q) / 255.0);
}

// Upper bound of |decode(encode(e)) - e| for e in [0, kIrradianceMax]: half a quantization step
// of s = sqrt(e / max) maps to at most max * ((s + h)^2 - s^2) = max * (2 s h + h^2), h = 0.5/255.
SHARED_FN float irradianceEncodingErrorBound(float e) {
    float s = sqrt(encodingSaturate(e / kIrradianceMax));
    float h = 0.5 / 255.0;
    return kIrradianceMax * (2.0 * s * h + h * h);
}

// The scaled encoding of the bake file (docs/bake-format.md, "PSCL"): each probe stores its
// largest value M (a float in the file's PSCL section) and every byte q means E = M (q / 255)^3.
// The cube-root curve relative to the probe's own largest value keeps dark probes: one code step
// is 3 (q / 255)^2 / 255 of M, so the rounding error is at most 0.59 % of M (0.34 % RMS for
// uniformly spread rounding) and, for a value of 1 % of M (u = 0.215), at most
// ((u + h)^3 - u^3) / u^3 = 2.73 % of the value (h = 0.5 / 255). The square curve with the same
// scale would be 3.9 % there. Decoding stays one texel fetch per channel set: u^3 * M, with M read
// once per probe from the probe-info texel the renderer fetches anyway. Measured over the town
// bake by `bench_bake --only encoding`.
SHARED_FN uint encodeIrradianceScaled(float e, float scale) {
    if (!(scale > 0.0)) return 0u;
    float x = encodingSaturate(e / scale);
    float u = x > 0.0 ? pow(x, float(1.0 / 3.0)) : 0.0;
    return uint(floor(u * 255.0 + 0.5));
}
SHARED_FN float decodeIrradianceScaledUnorm(float u, float scale) {
    return scale * u * u * u;
}
SHARED_FN vec4 decodeIrradianceScaledUnorm4(vec4 u, float scale) {
    return scale * u * u * u;
}
SHARED_FN float decodeIrradianceScaled(uint q, float scale) {
    return decodeIrradianceScaledUnorm(float(q) / 255.0, scale);
}

// Time-of-day blending. The baked hours are sorted ascending, distinct, in [0, 24). For an hour h
// (any value; wrapped into [0, 24)) the result names the two baked times around h, going forward
// in time from `lo` to `hi` (wrapping through midnight), and the weight `t` of `hi`:
//   irradiance(h) = (1 - t) * irradiance(lo) + t * irradiance(hi).
// With one baked time, lo = hi = 0 and t = 0. At exactly a baked hour h_i, lo = i and t = 0.
SHARED_CONST int kMaxBakeTimes = 24;

struct TimeBlend {
    int lo;
    int hi;
    float t;
};

SHARED_FN TimeBlend timeBlend(float hours[kMaxBakeTimes], int count, float hour) {
    TimeBlend r;
    r.lo = 0;
    r.hi = 0;
    r.t = 0.0;
    if (count <= 1) return r;
    float h = hour - 24.0 * floor(hour / 24.0);
    if (h >= 24.0) h = 0.0; // floating-point edge: hour just below a multiple of 24
    // Last baked time at or before h; -1 when h precedes the first (then lo wraps to the last).
    int lo = -1;
    for (int i = 0; i < count; ++i)
        if (hours[i] <= h) lo = i;
    float span;
    float since;
    if (lo < 0 || lo == count - 1) {
        // Between the last baked time and the first one of the next day.
        r.lo = count - 1;
        r.hi = 0;
        span = hours[0] + 24.0 - hours[count - 1];
        since = h - hours[count - 1];
        if (since < 0.0) since += 24.0;
    } else {
        r.lo = lo;
        r.hi = lo + 1;
        span = hours[lo + 1] - hours[lo];
        since = h - hours[lo];
    }
    r.t = span > 0.0 ? encodingSaturate(since / span) : 0.0;
    return r;
}

MERIDIAN_SHARED_END

#endif
