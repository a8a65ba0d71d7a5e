// A BC6H (unsigned half float, DXGI_FORMAT_BC6H_UF16 / VK_FORMAT_BC6H_UFLOAT_BLOCK) block
// encoder for `export --compress bc6h` (docs/export.md). It writes mode 11 only (the spec's
// one-region mode with 10-bit endpoints and 4-bit indices, D3D11.3 functional specification
// §19.5.13 "BC6H / DXGI_FORMAT_BC6H"): every decoder reads it, and its interpolation runs on the
// half-float bit pattern, which is nearly logarithmic, so the error is close to relative — what a
// probe's irradiance needs (dark and bright probes side by side). Endpoints are fitted along the
// principal axis of the block in that space, refined by least squares, and indices are chosen
// by exhaustive search; the best of the candidates is kept.
#pragma once

#include <array>
#include <cstdint>

namespace meridian::probes {

// IEEE 754 binary16 from float (round to nearest even; subnormals kept; values above 65504 and
// infinities clamp to 65504, NaN and negative values give 0 — the unsigned format has no sign).
uint16_t floatToHalfUnsigned(float f);
float halfToFloat(uint16_t h);

struct Bc6hBlock {
    std::array<uint8_t, 16> bytes{};
    std::array<std::array<float, 3>, 16> decoded{}; // what a decoder returns, texel i = y*4 + x
};

using Bc6hTexels = std::array<std::array<float, 3>, 16>;

// Encodes 16 texels (row-major in the 4x4 block) of non-negative linear RGB. weight[i][c] scales
// that value's share of the fitting error; 0 marks a value that does not matter (an empty probe,
// padding), which is then left out of the fit.
Bc6hBlock encodeBc6hBlock(const Bc6hTexels& rgb, const Bc6hTexels& weight);

} // namespace meridian::probes
