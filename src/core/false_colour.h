// False-colour maps for showing a quantity, not light (the report's irradiance maps and
// difference images, the viewer's overlay). Outputs are sRGB-encoded components in [0, 1], ready
// for an 8-bit image.
#pragma once

#include "core/math.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace meridian {

// Viridis (van der Walt & Smith, matplotlib 2.0's default, 2015): perceptually uniform, its
// lightness rises monotonically and it reads in greyscale and for the common colour
// blindnesses. The 10 stops are viridis(10) of R's viridisLite (the same table), linearly
// interpolated in sRGB between them. t is clamped to [0, 1].
inline vec3 viridis(double t) {
    static constexpr std::array<std::array<int, 3>, 10> kStops = {{{0x44, 0x01, 0x54},
                                                                   {0x48, 0x28, 0x78},
                                                                   {0x3E, 0x4A, 0x89},
                                                                   {0x31, 0x68, 0x8E},
                                                                   {0x26, 0x82, 0x8E},
                                                                   {0x1F, 0x9E, 0x89},
                                                                   {0x35, 0xB7, 0x79},
                                                                   {0x6D, 0xCD, 0x59},
                                                                   {0xB4, 0xDE, 0x2C},
                                                                   {0xFD, 0xE7, 0x25}}};
    const double x = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * 9.0;
    const int i = std::min(8, int(x));
    const float f = float(x - i);
    vec3 a(kStops[i][0], kStops[i][1], kStops[i][2]),
        b(kStops[i + 1][0], kStops[i + 1][1], kStops[i + 1][2]);
    return (a + (b - a) * f) / 255.0f;
}

// The logarithmic scale of an irradiance map: `decades` decades below `top` (the largest value
// shown) onto [0, 1], so the dim side of a street and the sunlit square both read on one scale.
// The report's irradiance maps and the viewer's irradiance overlay share it.
struct LogScale {
    double top = 1.0;
    double decades = 3.0;
    double lo() const { return std::log10(top > 0.0 ? top : 1.0) - decades; }
    // 0 for v <= 0 (no light) and everything 'decades' below top; 1 at top.
    double operator()(double v) const {
        return v > 0.0 ? std::clamp((std::log10(v) - lo()) / decades, 0.0, 1.0) : 0.0;
    }
    // The value at tick d of 0..decades (10^(lo + d)).
    double valueAt(int d) const { return std::pow(10.0, lo() + d); }
};

// A diverging map for signed differences: blue below 0, near-white at 0, red above; the end and
// middle colours of ColorBrewer's RdBu (Brewer, colorbrewer2.org), linear in sRGB between them.
// t in [-1, 1] (clamped).
inline vec3 divergingBlueRed(double t) {
    const vec3 blue(0x21, 0x66, 0xAC), white(0xF7, 0xF7, 0xF7), red(0xB2, 0x18, 0x2B);
    const float x = float(std::clamp(std::isfinite(t) ? t : 0.0, -1.0, 1.0));
    const vec3 c = x < 0.0f ? white + (blue - white) * -x : white + (red - white) * x;
    return c / 255.0f;
}

} // namespace meridian
