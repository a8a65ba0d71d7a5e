// Texture containers for `meridian export` (docs/export.md): DDS with the DX10 header extension
// and KTX 2.0, each with one 2D image, one mip level, one layer. Both are written from their
// specifications: Microsoft's "DDS_HEADER structure" and "DDS_HEADER_DXT10 structure" pages, and
// the Khronos "KTX File Format Specification" version 2.0 with the Khronos Data Format
// Specification 1.3 (the data format descriptor, "DFD").
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace meridian::probes {

enum class TexelFormat {
    Rgba8Unorm, // 4 bytes per texel, linear (not sRGB): the stored sector bytes unchanged
    Bc6hUfloat, // 16 bytes per 4x4 block, unsigned half float RGB (bake/bc6h.h)
};

// DXGI_FORMAT values (dxgiformat.h) and VkFormat values (vulkan_core.h) of the two formats.
inline constexpr uint32_t kDxgiR8G8B8A8Unorm = 28, kDxgiBc6hUf16 = 95;
inline constexpr uint32_t kVkR8G8B8A8Unorm = 37, kVkBc6hUfloatBlock = 143;

// Bytes of the one image: width * height * 4, or 16 per 4x4 block (partial blocks rounded up).
size_t imageBytes(TexelFormat format, uint32_t width, uint32_t height);

// "DDS " + DDS_HEADER + DDS_HEADER_DXT10 + the image. Throws Error when `data` is not
// imageBytes() long or the size is zero.
std::vector<uint8_t> ddsFile(TexelFormat format, uint32_t width, uint32_t height,
                             std::span<const uint8_t> data);

// A KTX 2.0 file: identifier, header, index, one level index entry, the DFD, key/value data
// ("KTXwriter", sorted by key), the image at an offset aligned to lcm(texel block bytes, 4); no
// supercompression.
std::vector<uint8_t> ktx2File(TexelFormat format, uint32_t width, uint32_t height,
                              std::span<const uint8_t> data);

} // namespace meridian::probes
