// A BC6H (unsigned half float, DXGI_FORMAT_BC6H_UF16 / VK_FORMAT_BC6H_UFLOAT_BLOCK) block
// encoder for `export --compress bc6h` (docs/export.md). It writes grey mode-11 blocks only (the
// spec's one-region mode with 10-bit endpoints and 4-bit indices, D3D11.3 functional
// specification §19.5.13 "BC6H / DXGI_FORMAT_BC6H") with R = G = B: each texel holds one value
// with its own index, so nothing ties it to another channel's rounding. Every decoder reads mode
// 11, and its interpolation runs on the half-float bit pattern, which is nearly logarithmic, so
// the error is close to relative — what a probe's irradiance needs.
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
    std::array<float, 16> decoded{}; // what a decoder returns (in R, G and B), texel i = y*4 + x
};

// Encodes 16 non-negative values (row-major in the 4x4 block) as a grey mode-11 block. weight[i]
// scales that value's share of the squared relative error that the endpoint search minimizes;
// 0 marks a value that does not matter (an empty probe, padding). All weights 0: all count.
Bc6hBlock encodeBc6hGreyBlock(const std::array<float, 16>& value,
                              const std::array<float, 16>& weight);

} // namespace meridian::probes
