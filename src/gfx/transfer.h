// Blocking transfers between the CPU and GPU resources: each call records a one-shot command
// buffer, submits it and waits (commands.h submitOnce), so they are for loading, tests and
// tools, not for per-frame streaming. Each starts from the resource's record of its last use
// (gfx/sync.h), so it waits for exactly what wrote or read it, and ends with the resource's writes
// visible to any later access (gfx/sync.h publish).
//
// Image data is tightly packed texels of the image's format, ordered layer (cube face +X, -X, +Y,
// -Y, +Z, -Z), then z, then y (top row first), then x.
#pragma once

#include "gfx/resources.h"

#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

namespace meridian::gfx {

// Writes `size` bytes at `offset` of `dst`: a memcpy when it is mapped, else through a staging
// buffer. On return the data is visible to any later GPU access.
void uploadBuffer(Context& ctx, const Buffer& dst, const void* data, VkDeviceSize size,
                  VkDeviceSize offset = 0);
template <typename T>
void uploadBuffer(Context& ctx, const Buffer& dst, std::span<const T> data,
                  VkDeviceSize offset = 0) {
    uploadBuffer(ctx, dst, data.data(), data.size_bytes(), offset);
}
// createBuffer + uploadBuffer of desc.size bytes.
Buffer createBufferWithData(Context& ctx, const BufferDesc& desc, const void* data);

// Bytes [offset, offset + size) of `src` (VK_WHOLE_SIZE: to the end), after its last recorded use
// (which must have been submitted) has finished.
std::vector<uint8_t> readBuffer(Context& ctx, const Buffer& src, VkDeviceSize offset = 0,
                                VkDeviceSize size = VK_WHOLE_SIZE);
template <typename T>
std::vector<T> readBufferAs(Context& ctx, const Buffer& src) {
    std::vector<uint8_t> bytes = readBuffer(ctx, src);
    std::vector<T> out(bytes.size() / sizeof(T));
    std::memcpy(out.data(), bytes.data(), out.size() * sizeof(T));
    return out;
}

// Uploads all layers of one mip (replacing its contents), leaving the image in `layout`, ready for
// any later access. `size` must be the mip's packed size. An image of several mips is uploaded
// mip by mip into the same layout before any other use (its record is the whole image's).
void uploadImage(Context& ctx, const Image& image, const void* data, size_t size,
                 VkImageLayout layout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, uint32_t mip = 0);

// All layers of one mip, packed, raw texel bytes, after the image's last recorded use (which must
// have been submitted). The image's recorded layout must not be UNDEFINED; it is back in that
// layout on return.
std::vector<uint8_t> readImage(Context& ctx, const Image& image, uint32_t mip = 0);
// The same converted to one float per channel: UNORM (and SRGB, as stored, not linearized) as
// v/255, half and single floats as values, integers as their value, D32 as depth.
std::vector<float> readImageFloat(Context& ctx, const Image& image, uint32_t mip = 0);
// One uint32 per channel: integer formats and the raw 0..255 of 8-bit UNORM/SRGB. Throws for
// float formats.
std::vector<uint32_t> readImageUint(Context& ctx, const Image& image, uint32_t mip = 0);

// Texel bytes of `format` from one float per channel (the inverse of readImageFloat): UNORM is
// round(clamp(v, 0, 1) * 255), half floats round to nearest.
std::vector<uint8_t> encodeTexels(VkFormat format, std::span<const float> values);
std::vector<float> decodeTexels(VkFormat format, std::span<const uint8_t> bytes);

// Packed byte size of one mip (all layers).
size_t imageMipBytes(const Image& image, uint32_t mip);

} // namespace meridian::gfx
