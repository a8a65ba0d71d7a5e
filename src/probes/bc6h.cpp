#include "probes/bc6h.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace meridian::probes {

uint16_t floatToHalfUnsigned(float f) {
    if (!(f > 0.0f)) return 0; // zero, negative, NaN
    if (f >= 65504.0f) return 0x7BFF;
    uint32_t x;
    std::memcpy(&x, &f, 4);
    const int e = int((x >> 23) & 0xFF) - 127 + 15; // biased half exponent
    const uint32_t mant = x & 0x7FFFFF;
    if (e <= 0) {
        // Subnormal half: value = m * 2^-24, m = (1.mant as 24 bits) >> (14 - e).
        const int shift = 14 - e;
        if (shift > 24) return 0;
        const uint32_t full = mant | 0x800000;
        uint32_t h = full >> shift;
        const uint32_t rem = full & ((1u << shift) - 1), half = 1u << (shift - 1);
        if (rem > half || (rem == half && (h & 1))) ++h; // may carry into the smallest normal
        return uint16_t(h);
    }
    uint32_t h = (uint32_t(e) << 10) | (mant >> 13);
    const uint32_t rem = mant & 0x1FFF;
    if (rem > 0x1000 || (rem == 0x1000 && (h & 1))) ++h;
    return uint16_t(std::min<uint32_t>(h, 0x7BFF));
}

float halfToFloat(uint16_t h) {
    const uint32_t e = (h >> 10) & 0x1F, m = h & 0x3FF;
    float v;
    if (e == 0)
        v = std::ldexp(float(m), -24);
    else if (e == 31)
        v = m ? std::numeric_limits<float>::quiet_NaN() : std::numeric_limits<float>::infinity();
    else
        v = std::ldexp(float(m | 0x400), int(e) - 25);
    return (h & 0x8000) ? -v : v;
}

namespace {

// D3D11.3 §19.5.13: the 4-bit index weights (out of 64) and, for unsigned BC6H, the endpoint
// unquantization and the final scaling by 31/64 that maps the 16-bit range onto [0, 0x7BFF].
constexpr int kWeights[16] = {0, 4, 9, 13, 17, 21, 26, 30, 34, 38, 43, 47, 51, 55, 60, 64};
constexpr int kBits = 10; // mode 11 endpoint precision
constexpr int kMaxComp = (1 << kBits) - 1;

int unquantize(int comp) {
    if (comp == 0) return 0;
    if (comp == kMaxComp) return 0xFFFF;
    return ((comp << 16) + 0x8000) >> kBits;
}

int interpolate(int u0, int u1, int index) {
    return (u0 * (64 - kWeights[index]) + u1 * kWeights[index] + 32) >> 6;
}

int finish(int v) {
    return (v * 31) >> 6;
}

// The 10-bit endpoint whose unquantized value is nearest to x (the pre-scaling 16-bit space).
int quantize(double x) {
    x = std::clamp(x, 0.0, 65535.0);
    const int lo = std::clamp(int(std::floor((x - 32.0) / 64.0)), 0, kMaxComp);
    const int hi = std::min(lo + 1, kMaxComp);
    return std::abs(unquantize(hi) - x) < std::abs(unquantize(lo) - x) ? hi : lo;
}

void putBits(std::array<uint8_t, 16>& bytes, int& pos, uint32_t value, int count) {
    for (int i = 0; i < count; ++i, ++pos)
        if ((value >> i) & 1) bytes[pos / 8] |= uint8_t(1u << (pos % 8));
}

// One candidate: the two 10-bit endpoints (the same in R, G and B), each texel's nearest level
// and the weighted squared error. The error is measured on the half bit patterns divided by the
// pattern's significand (1024 + mantissa): a difference of d patterns within one binade is a
// relative error of d / (1024 + mantissa).
struct GreyFit {
    int q0 = 0, q1 = 0;
    int index[16] = {};
    double error = std::numeric_limits<double>::infinity();
};

GreyFit fitGrey(int q0, int q1, const int h[16], const double relWeight[16]) {
    GreyFit f;
    f.q0 = std::clamp(q0, 0, kMaxComp);
    f.q1 = std::clamp(q1, 0, kMaxComp);
    const int u0 = unquantize(f.q0), u1 = unquantize(f.q1);
    // The levels are monotonic: ascending when u0 <= u1, else descending (read backwards).
    const bool up = u0 <= u1;
    int level[16];
    for (int i = 0; i < 16; ++i) level[i] = finish(interpolate(u0, u1, up ? i : 15 - i));
    f.error = 0.0;
    for (int t = 0; t < 16; ++t) {
        const int at = int(std::lower_bound(level, level + 16, h[t]) - level);
        int best = std::min(at, 15);
        if (at > 0 && std::abs(level[at - 1] - h[t]) <= std::abs(level[best] - h[t])) best = at - 1;
        const double d = level[best] - h[t];
        f.index[t] = up ? best : 15 - best;
        f.error += relWeight[t] * d * d;
    }
    return f;
}

// Least-squares endpoints for the candidate's indices (weighted, in the pre-scaling space where a
// level is (u0 (64 - w) + u1 w) / 64 and a half pattern h sits at h * 64 / 31), then the best of
// the 9 roundings around them.
GreyFit refineGrey(const GreyFit& in, const int h[16], const double relWeight[16]) {
    double aa = 0, ab = 0, bb = 0, ax = 0, bx = 0;
    for (int t = 0; t < 16; ++t) {
        const double a = kWeights[in.index[t]] / 64.0, b = 1.0 - a, w = relWeight[t];
        const double x = h[t] * 64.0 / 31.0;
        aa += w * a * a;
        ab += w * a * b;
        bb += w * b * b;
        ax += w * a * x;
        bx += w * b * x;
    }
    const double det = aa * bb - ab * ab;
    if (!(std::abs(det) > 1e-12 * (aa + bb) * (aa + bb))) return in;
    const int base1 = quantize((ax * bb - bx * ab) / det);
    const int base0 = quantize((bx * aa - ax * ab) / det);
    GreyFit best = in;
    for (int d0 = -1; d0 <= 1; ++d0)
        for (int d1 = -1; d1 <= 1; ++d1)
            if (const GreyFit f = fitGrey(base0 + d0, base1 + d1, h, relWeight);
                f.error < best.error)
                best = f;
    return best;
}

// Every endpoint pair within `radius` of the candidate's, `step` apart.
GreyFit searchAround(const GreyFit& start, int radius, int step, const int h[16],
                     const double relWeight[16]) {
    GreyFit best = start;
    for (int a = -radius; a <= radius; a += step)
        for (int b = -radius; b <= radius; b += step)
            if (const GreyFit f = fitGrey(start.q0 + a, start.q1 + b, h, relWeight);
                f.error < best.error)
                best = f;
    return best;
}

// Writes a mode-11 block: endpoints rw gw bw = q0, rx gx bx = q1, then the indices. The anchor
// texel 0 stores 3 index bits (its top bit is implied 0), so the endpoints are swapped when its
// index is 8 or more (the weights are symmetric: w[15 - i] = 64 - w[i]).
Bc6hBlock packGrey(GreyFit f) {
    if (f.index[0] >= 8) {
        std::swap(f.q0, f.q1);
        for (int& i : f.index) i = 15 - i;
    }
    Bc6hBlock out;
    int pos = 0;
    putBits(out.bytes, pos, 0x03, 5); // mode 11: bits 00011
    for (int k = 0; k < 3; ++k) putBits(out.bytes, pos, uint32_t(f.q0), kBits);
    for (int k = 0; k < 3; ++k) putBits(out.bytes, pos, uint32_t(f.q1), kBits);
    putBits(out.bytes, pos, uint32_t(f.index[0]), 3);
    for (int t = 1; t < 16; ++t) putBits(out.bytes, pos, uint32_t(f.index[t]), 4);
    for (int t = 0; t < 16; ++t)
        out.decoded[t] = halfToFloat(
            uint16_t(finish(interpolate(unquantize(f.q0), unquantize(f.q1), f.index[t]))));
    return out;
}

} // namespace

Bc6hBlock encodeBc6hGreyBlock(const std::array<float, 16>& value,
                              const std::array<float, 16>& weightIn) {
    int h[16];
    double relWeight[16], wmax = 0.0;
    for (int t = 0; t < 16; ++t) {
        h[t] = floatToHalfUnsigned(value[t]);
        wmax = std::max(wmax, double(weightIn[t]));
    }
    for (int t = 0; t < 16; ++t) {
        const double w = wmax > 0.0 ? weightIn[t] : 1.0, sig = 1024.0 + (h[t] & 0x3FF);
        relWeight[t] = w / (sig * sig);
    }
    // Starts: the endpoints at the smallest and largest values that count fully, and with one or
    // two of the most extreme left out on either side (a value that barely counts should not
    // stretch the 16 levels, and one outlier may cost less than coarser levels for all), each
    // refined by least squares. The squared error over the levels has many local minima (each
    // texel's index jumps), so the best start is then searched exhaustively around: every pair
    // within 24 codes 3 apart, then within 2 codes (measured on town bakes, docs/export.md).
    int sorted[16], m = 0;
    for (int t = 0; t < 16; ++t)
        if (wmax <= 0.0 || weightIn[t] >= 0.5 * wmax) sorted[m++] = h[t];
    std::sort(sorted, sorted + m);
    GreyFit best;
    for (int i = 0; i < std::min(m, 3); ++i)
        for (int j = 0; j < 3 && m - 1 - j >= i; ++j) {
            GreyFit f = fitGrey(quantize(sorted[i] * 64.0 / 31.0),
                                quantize(sorted[m - 1 - j] * 64.0 / 31.0), h, relWeight);
            for (int it = 0; it < 3; ++it) f = refineGrey(f, h, relWeight);
            if (f.error < best.error) best = f;
        }
    best = searchAround(best, 24, 3, h, relWeight);
    best = searchAround(best, 2, 1, h, relWeight);
    return packGrey(best);
}

} // namespace meridian::probes
