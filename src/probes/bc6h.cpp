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
    const int lo = std::clamp(int(std::floor((x - 32.0) / 64.0)), 0, kMaxComp);
    int best = lo;
    double bestErr = std::abs(unquantize(lo) - x);
    for (int c = lo + 1; c <= std::min(lo + 1, kMaxComp); ++c)
        if (double err = std::abs(unquantize(c) - x); err < bestErr) {
            best = c;
            bestErr = err;
        }
    return best;
}

struct Candidate {
    int q0[3], q1[3]; // quantized endpoints
    int index[16];
    double error = std::numeric_limits<double>::infinity();
};

using Targets = std::array<std::array<int, 3>, 16>; // half bit patterns

// Chooses every texel's index for the candidate's endpoints and sums the weighted squared error,
// measured on the half bit patterns (nearly log2 * 1024, i.e. relative).
void assignIndices(Candidate& c, const Targets& h, const Bc6hTexels& weight) {
    int palette[16][3];
    for (int k = 0; k < 3; ++k) {
        const int u0 = unquantize(c.q0[k]), u1 = unquantize(c.q1[k]);
        for (int i = 0; i < 16; ++i) palette[i][k] = finish(interpolate(u0, u1, i));
    }
    c.error = 0.0;
    for (int t = 0; t < 16; ++t) {
        double best = std::numeric_limits<double>::infinity();
        int bestIndex = 0;
        for (int i = 0; i < 16; ++i) {
            double e = 0.0;
            for (int k = 0; k < 3; ++k) {
                const double d = palette[i][k] - h[t][k];
                e += weight[t][k] * d * d;
            }
            if (e < best) {
                best = e;
                bestIndex = i;
            }
        }
        c.index[t] = bestIndex;
        c.error += best;
    }
}

Candidate fromEndpoints(const double e0[3], const double e1[3], const Targets& h,
                        const Bc6hTexels& weight) {
    Candidate c;
    for (int k = 0; k < 3; ++k) {
        c.q0[k] = quantize(std::clamp(e0[k], 0.0, 65535.0));
        c.q1[k] = quantize(std::clamp(e1[k], 0.0, 65535.0));
    }
    assignIndices(c, h, weight);
    return c;
}

// Least-squares endpoints for fixed indices (each channel independently; the 2x2 normal
// equations are shared), then for each channel the best of the four roundings of its endpoints.
Candidate refine(const Candidate& in, const double x[16][3], const Targets& h,
                 const Bc6hTexels& weight) {
    double e0[3], e1[3];
    for (int k = 0; k < 3; ++k) {
        double aa = 0, ab = 0, bb = 0, ax = 0, bx = 0;
        for (int t = 0; t < 16; ++t) {
            const double a = kWeights[in.index[t]] / 64.0, b = 1.0 - a, w = weight[t][k];
            aa += w * a * a;
            ab += w * a * b;
            bb += w * b * b;
            ax += w * a * x[t][k];
            bx += w * b * x[t][k];
        }
        const double det = aa * bb - ab * ab;
        if (std::abs(det) < 1e-12 * (aa + bb) * (aa + bb) || aa + bb <= 0.0) {
            // All this channel's texels share one index (or none counts): keep its endpoints.
            e0[k] = unquantize(in.q0[k]);
            e1[k] = unquantize(in.q1[k]);
            continue;
        }
        e1[k] = (ax * bb - bx * ab) / det;
        e0[k] = (bx * aa - ax * ab) / det;
    }
    Candidate c = fromEndpoints(e0, e1, h, weight);
    // Per-channel rounding: with the indices fixed the channels are independent.
    for (int k = 0; k < 3; ++k) {
        const int base0 = std::clamp(int(std::floor((e0[k] - 32.0) / 64.0)), 0, kMaxComp);
        const int base1 = std::clamp(int(std::floor((e1[k] - 32.0) / 64.0)), 0, kMaxComp);
        double best = std::numeric_limits<double>::infinity();
        int b0 = c.q0[k], b1 = c.q1[k];
        for (int q0 = base0; q0 <= std::min(base0 + 1, kMaxComp); ++q0)
            for (int q1 = base1; q1 <= std::min(base1 + 1, kMaxComp); ++q1) {
                double err = 0.0;
                for (int t = 0; t < 16; ++t) {
                    const double d =
                        finish(interpolate(unquantize(q0), unquantize(q1), c.index[t])) - h[t][k];
                    err += weight[t][k] * d * d;
                }
                if (err < best) {
                    best = err;
                    b0 = q0;
                    b1 = q1;
                }
            }
        c.q0[k] = b0;
        c.q1[k] = b1;
    }
    assignIndices(c, h, weight);
    return c.error < in.error ? c : in;
}

void putBits(std::array<uint8_t, 16>& bytes, int& pos, uint32_t value, int count) {
    for (int i = 0; i < count; ++i, ++pos)
        if ((value >> i) & 1) bytes[pos / 8] |= uint8_t(1u << (pos % 8));
}

} // namespace

Bc6hBlock encodeBc6hBlock(const Bc6hTexels& rgb, const Bc6hTexels& weightIn) {
    Bc6hTexels weight = weightIn;
    // A texel's weight in the principal-axis fit: the largest of its channels' weights.
    double tw[16], total = 0.0;
    for (int t = 0; t < 16; ++t) {
        tw[t] = std::max({weight[t][0], weight[t][1], weight[t][2]});
        total += tw[t];
    }
    if (total <= 0.0) {
        for (auto& w : weight) w = {1.0f, 1.0f, 1.0f};
        for (double& w : tw) w = 1.0;
        total = 16.0;
    }

    // Targets: the half bit patterns h and the pre-scaling values x = h * 64 / 31 that the
    // endpoints and their interpolation live in.
    Targets h;
    double x[16][3];
    for (int t = 0; t < 16; ++t)
        for (int k = 0; k < 3; ++k) {
            h[t][k] = floatToHalfUnsigned(rgb[t][k]);
            x[t][k] = h[t][k] * 64.0 / 31.0;
        }

    // Principal axis of the weighted texels in x space (power iteration on the covariance).
    double mean[3] = {0, 0, 0};
    for (int t = 0; t < 16; ++t)
        for (int k = 0; k < 3; ++k) mean[k] += tw[t] * x[t][k] / total;
    double cov[3][3] = {};
    for (int t = 0; t < 16; ++t)
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b)
                cov[a][b] += tw[t] * (x[t][a] - mean[a]) * (x[t][b] - mean[b]);
    double axis[3] = {1, 1, 1};
    for (int it = 0; it < 16; ++it) {
        double next[3] = {0, 0, 0};
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) next[a] += cov[a][b] * axis[b];
        const double len = std::sqrt(next[0] * next[0] + next[1] * next[1] + next[2] * next[2]);
        if (len < 1e-9) break;
        for (int a = 0; a < 3; ++a) axis[a] = next[a] / len;
    }
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    double boxLo[3] = {65535, 65535, 65535}, boxHi[3] = {0, 0, 0};
    // The extents come from the texels that count fully (weight 1) when there are any: a value
    // that barely counts should not stretch the 16 levels over a range it alone needs.
    double wmax = 0.0;
    for (double w : tw) wmax = std::max(wmax, w);
    for (int t = 0; t < 16; ++t) {
        if (tw[t] < 0.5 * wmax) continue;
        double p = 0.0;
        for (int k = 0; k < 3; ++k) {
            p += (x[t][k] - mean[k]) * axis[k];
            boxLo[k] = std::min(boxLo[k], x[t][k]);
            boxHi[k] = std::max(boxHi[k], x[t][k]);
        }
        lo = std::min(lo, p);
        hi = std::max(hi, p);
    }
    double e0[3], e1[3];
    for (int k = 0; k < 3; ++k) {
        e0[k] = mean[k] + lo * axis[k];
        e1[k] = mean[k] + hi * axis[k];
    }
    Candidate best = fromEndpoints(e0, e1, h, weight);
    const Candidate box = fromEndpoints(boxLo, boxHi, h, weight);
    if (box.error < best.error) best = box;
    for (int it = 0; it < 3; ++it) best = refine(best, x, h, weight);

    // The anchor texel 0 stores 3 index bits (its top bit is implied 0): swap the endpoints when
    // its index is 8 or more (the weights are symmetric: w[15 - i] = 64 - w[i]).
    if (best.index[0] >= 8) {
        for (int k = 0; k < 3; ++k) std::swap(best.q0[k], best.q1[k]);
        for (int& i : best.index) i = 15 - i;
    }

    Bc6hBlock out;
    int pos = 0;
    putBits(out.bytes, pos, 0x03, 5); // mode 11: bits 00011
    for (int k = 0; k < 3; ++k) putBits(out.bytes, pos, uint32_t(best.q0[k]), kBits); // rw gw bw
    for (int k = 0; k < 3; ++k) putBits(out.bytes, pos, uint32_t(best.q1[k]), kBits); // rx gx bx
    putBits(out.bytes, pos, uint32_t(best.index[0]), 3);
    for (int t = 1; t < 16; ++t) putBits(out.bytes, pos, uint32_t(best.index[t]), 4);
    for (int t = 0; t < 16; ++t)
        for (int k = 0; k < 3; ++k)
            out.decoded[t][k] = halfToFloat(uint16_t(finish(
                interpolate(unquantize(best.q0[k]), unquantize(best.q1[k]), best.index[t]))));
    return out;
}

} // namespace meridian::probes
