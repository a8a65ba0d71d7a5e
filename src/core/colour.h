// Colour: the sRGB transfer function (IEC 61966-2-1:1999) and small helpers on linear RGB.
// Every buffer and file holds linear RGB, except 8-bit images meant for viewing (docs/design.md), which
// go through these functions on the way in and out.
#pragma once

#include "core/math.h"

#include <cmath>
#include <cstdint>

namespace meridian {

// sRGB-encoded value in [0, 1] -> linear value in [0, 1] (IEC 61966-2-1, section 5.2: the
// piecewise curve with the linear segment below 0.04045).
inline float srgbToLinear(float c) {
    if (c <= 0.04045f) return c / 12.92f;
    return std::pow((c + 0.055f) / 1.055f, 2.4f);
}

// Linear value in [0, 1] -> sRGB-encoded value in [0, 1] (IEC 61966-2-1, section 5.3: the inverse,
// linear below 0.0031308). Values outside [0, 1] are not clamped here; see linearToSrgb8.
inline float linearToSrgb(float c) {
    if (c <= 0.0031308f) return 12.92f * c;
    return 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

inline vec3 srgbToLinear(vec3 c) {
    return {srgbToLinear(c.x), srgbToLinear(c.y), srgbToLinear(c.z)};
}
inline vec3 linearToSrgb(vec3 c) {
    return {linearToSrgb(c.x), linearToSrgb(c.y), linearToSrgb(c.z)};
}

// Linear value -> 8-bit sRGB code, clamped to [0, 255] and rounded to nearest; NaN gives 0.
inline uint8_t linearToSrgb8(float c) {
    if (!(c > 0.0f)) return 0;
    if (c >= 1.0f) return 255;
    return static_cast<uint8_t>(linearToSrgb(c) * 255.0f + 0.5f);
}

// 8-bit sRGB code -> linear value.
inline float srgb8ToLinear(uint8_t c) {
    return srgbToLinear(static_cast<float>(c) / 255.0f);
}

// Relative luminance of linear Rec. 709 / sRGB primaries (ITU-R BT.709 weights).
inline float luminance(vec3 c) {
    return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z;
}

// An 8-bit RGBA colour for drawing on viewing images (sRGB-encoded, straight alpha).
struct Rgba8 {
    uint8_t r = 0, g = 0, b = 0, a = 255;
};

} // namespace meridian
