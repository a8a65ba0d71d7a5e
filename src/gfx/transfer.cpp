// Blocking uploads and read-backs (transfer.h).
#include "gfx/transfer.h"

#include "core/error.h"
#include "gfx/commands.h"
#include "gfx/sync.h"

#include "core/math.h"

#include <glm/gtc/packing.hpp>

#include <algorithm>
#include <cmath>

namespace meridian::gfx {

namespace {

VkExtent3D mipExtent(const Image& image, uint32_t mip) {
    return {std::max(image.extent.width >> mip, 1u), std::max(image.extent.height >> mip, 1u),
            std::max(image.extent.depth >> mip, 1u)};
}

void checkMip(const Image& image, uint32_t mip, const char* what) {
    if (mip >= image.mips) fail("{}: mip {} of an image with {} mips", what, mip, image.mips);
}

VkBufferImageCopy mipCopy(const Image& image, uint32_t mip) {
    VkBufferImageCopy region{};
    region.imageSubresource = {image.aspect & ~VkImageAspectFlags(VK_IMAGE_ASPECT_STENCIL_BIT), mip,
                               0, image.layers};
    region.imageExtent = mipExtent(image, mip);
    return region;
}

} // namespace

size_t imageMipBytes(const Image& image, uint32_t mip) {
    VkExtent3D e = mipExtent(image, mip);
    return size_t(e.width) * e.height * e.depth * image.layers *
           formatInfo(image.format).texelBytes();
}

void uploadBuffer(Context& ctx, const Buffer& dst, const void* data, VkDeviceSize size,
                  VkDeviceSize offset) {
    if (offset + size > dst.size)
        fail("uploadBuffer: {} bytes at offset {} overrun a {}-byte buffer", size, offset,
             dst.size);
    if (size == 0) return;
    if (dst.data) {
        // Host-coherent memory: the memcpy is visible to the next queue submission.
        std::memcpy(static_cast<uint8_t*>(dst.data) + offset, data, size);
        return;
    }
    Buffer staging = createBuffer(ctx, {size, 0, MemoryUsage::Upload, "staging upload"});
    std::memcpy(staging.data, data, size);
    try {
        submitOnce(ctx, [&](VkCommandBuffer cmd) {
            // After whatever used `dst` before (its record); the host write of the staging buffer
            // is visible to the copy through the submission itself.
            use(cmd, dst, transferWrite());
            VkBufferCopy region{0, offset, size};
            vkCmdCopyBuffer(cmd, staging.buffer, dst.buffer, 1, &region);
            publish(cmd, dst);
        });
    } catch (...) {
        destroyBuffer(ctx, staging);
        throw;
    }
    destroyBuffer(ctx, staging);
}

Buffer createBufferWithData(Context& ctx, const BufferDesc& desc, const void* data) {
    Buffer buffer = createBuffer(ctx, desc);
    try {
        uploadBuffer(ctx, buffer, data, desc.size);
    } catch (...) {
        destroyBuffer(ctx, buffer);
        throw;
    }
    return buffer;
}

std::vector<uint8_t> readBuffer(Context& ctx, const Buffer& src, VkDeviceSize offset,
                                VkDeviceSize size) {
    if (offset > src.size) fail("readBuffer: offset {} past a {}-byte buffer", offset, src.size);
    if (size == VK_WHOLE_SIZE) size = src.size - offset;
    if (offset + size > src.size)
        fail("readBuffer: {} bytes at offset {} overrun a {}-byte buffer", size, offset, src.size);
    std::vector<uint8_t> out(size);
    if (size == 0) return out;
    if (src.data) {
        // The device's writes (its record) made visible to the host; the fence wait of
        // submitOnce orders the memcpy after them.
        submitOnce(ctx, [&](VkCommandBuffer cmd) { use(cmd, src, hostRead()); });
        std::memcpy(out.data(), static_cast<const uint8_t*>(src.data) + offset, size);
        return out;
    }
    Buffer staging = createBuffer(ctx, {size, 0, MemoryUsage::Readback, "staging readback"});
    try {
        submitOnce(ctx, [&](VkCommandBuffer cmd) {
            use(cmd, src, transferRead());
            use(cmd, staging, transferWrite());
            VkBufferCopy region{offset, 0, size};
            vkCmdCopyBuffer(cmd, src.buffer, staging.buffer, 1, &region);
            use(cmd, staging, hostRead());
        });
        std::memcpy(out.data(), staging.data, size);
    } catch (...) {
        destroyBuffer(ctx, staging);
        throw;
    }
    destroyBuffer(ctx, staging);
    return out;
}

namespace {

// A barrier for one mip of `image` from its record to `next` (the record is the whole image's:
// see uploadImage and readImage for why that stays true).
void useMip(VkCommandBuffer cmd, const Image& image, uint32_t mip, const Use& next) {
    VkImageMemoryBarrier2 b{};
    if (!planImageUse(image.sync, next, b)) return;
    b.image = image.image;
    b.subresourceRange = {image.aspect, mip, 1, 0, VK_REMAINING_ARRAY_LAYERS};
    pipelineBarrier(cmd, b);
}

// The last barrier of a blocking helper: the mip's writes visible to any later access, in
// `layout` (the helper cannot know the next use).
void publishMip(VkCommandBuffer cmd, const Image& image, uint32_t mip, VkImageLayout layout) {
    useMip(cmd, image, mip,
           {VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
            VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT, layout});
    image.sync = visibleToAll(layout);
}

} // namespace

void uploadImage(Context& ctx, const Image& image, const void* data, size_t size,
                 VkImageLayout layout, uint32_t mip) {
    checkMip(image, mip, "uploadImage");
    size_t expected = imageMipBytes(image, mip);
    if (size != expected)
        fail("uploadImage: {} bytes given, mip {} of a {}x{}x{} {} image with {} layers is {} "
             "bytes",
             size, mip, image.extent.width, image.extent.height, image.extent.depth,
             formatName(image.format), image.layers, expected);
    if (layout == VK_IMAGE_LAYOUT_UNDEFINED)
        fail("uploadImage: VK_IMAGE_LAYOUT_UNDEFINED is not a layout to leave data in");
    Buffer staging = createBuffer(ctx, {size, 0, MemoryUsage::Upload, "staging image upload"});
    std::memcpy(staging.data, data, size);
    try {
        submitOnce(ctx, [&](VkCommandBuffer cmd) {
            // The whole mip is replaced: its old contents are dropped, after its earlier uses.
            useMip(cmd, image, mip, transferWrite().discarding());
            VkBufferImageCopy region = mipCopy(image, mip);
            vkCmdCopyBufferToImage(cmd, staging.buffer, image.image,
                                   VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
            publishMip(cmd, image, mip, layout);
        });
    } catch (...) {
        destroyBuffer(ctx, staging);
        throw;
    }
    destroyBuffer(ctx, staging);
}

std::vector<uint8_t> readImage(Context& ctx, const Image& image, uint32_t mip) {
    checkMip(image, mip, "readImage");
    const VkImageLayout layout = image.sync.layout;
    if (layout == VK_IMAGE_LAYOUT_UNDEFINED)
        fail("readImage: the image is in VK_IMAGE_LAYOUT_UNDEFINED, its contents are undefined");
    size_t size = imageMipBytes(image, mip);
    Buffer staging = createBuffer(ctx, {size, 0, MemoryUsage::Readback, "staging image readback"});
    std::vector<uint8_t> out(size);
    try {
        submitOnce(ctx, [&](VkCommandBuffer cmd) {
            useMip(cmd, image, mip, transferRead());
            use(cmd, staging, transferWrite());
            VkBufferImageCopy region = mipCopy(image, mip);
            vkCmdCopyImageToBuffer(cmd, image.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                                   staging.buffer, 1, &region);
            // Back in the layout it was found in, for whoever binds it next.
            publishMip(cmd, image, mip, layout);
            use(cmd, staging, hostRead());
        });
        std::memcpy(out.data(), staging.data, size);
    } catch (...) {
        destroyBuffer(ctx, staging);
        throw;
    }
    destroyBuffer(ctx, staging);
    return out;
}

std::vector<float> decodeTexels(VkFormat format, std::span<const uint8_t> bytes) {
    FormatInfo f = formatInfo(format);
    size_t count = bytes.size() / f.bytesPerChannel;
    std::vector<float> out(count);
    const uint8_t* p = bytes.data();
    for (size_t i = 0; i < count; ++i, p += f.bytesPerChannel) {
        switch (f.type) {
        case ChannelType::Unorm:
        case ChannelType::Srgb:
            out[i] = f.bytesPerChannel == 1 ? float(*p) / 255.0f : 0.0f;
            if (f.bytesPerChannel == 2) {
                uint16_t v;
                std::memcpy(&v, p, 2);
                out[i] = float(v) / 65535.0f;
            }
            break;
        case ChannelType::Float16: {
            uint16_t v;
            std::memcpy(&v, p, 2);
            out[i] = glm::unpackHalf1x16(v);
            break;
        }
        case ChannelType::Float32:
        case ChannelType::Depth32:
            std::memcpy(&out[i], p, 4);
            break;
        case ChannelType::Uint:
        case ChannelType::Sint: {
            uint32_t v = 0;
            std::memcpy(&v, p, f.bytesPerChannel);
            out[i] = f.type == ChannelType::Sint && f.bytesPerChannel == 4 ? float(int32_t(v))
                                                                           : float(v);
            break;
        }
        }
    }
    return out;
}

std::vector<uint8_t> encodeTexels(VkFormat format, std::span<const float> values) {
    FormatInfo f = formatInfo(format);
    std::vector<uint8_t> out(values.size() * f.bytesPerChannel);
    uint8_t* p = out.data();
    for (float v : values) {
        switch (f.type) {
        case ChannelType::Unorm:
        case ChannelType::Srgb:
            if (f.bytesPerChannel == 1) {
                *p = uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
            } else {
                uint16_t u = uint16_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 65535.0f));
                std::memcpy(p, &u, 2);
            }
            break;
        case ChannelType::Float16: {
            uint16_t h = uint16_t(glm::packHalf1x16(v));
            std::memcpy(p, &h, 2);
            break;
        }
        case ChannelType::Float32:
        case ChannelType::Depth32:
            std::memcpy(p, &v, 4);
            break;
        case ChannelType::Uint: {
            uint32_t u = uint32_t(std::max(v, 0.0f));
            std::memcpy(p, &u, f.bytesPerChannel);
            break;
        }
        case ChannelType::Sint: {
            int32_t s = int32_t(v);
            std::memcpy(p, &s, f.bytesPerChannel);
            break;
        }
        }
        p += f.bytesPerChannel;
    }
    return out;
}

std::vector<float> readImageFloat(Context& ctx, const Image& image, uint32_t mip) {
    std::vector<uint8_t> bytes = readImage(ctx, image, mip);
    return decodeTexels(image.format, bytes);
}

std::vector<uint32_t> readImageUint(Context& ctx, const Image& image, uint32_t mip) {
    FormatInfo f = formatInfo(image.format);
    bool integer =
        f.type == ChannelType::Uint || f.type == ChannelType::Sint ||
        ((f.type == ChannelType::Unorm || f.type == ChannelType::Srgb) && f.bytesPerChannel == 1);
    if (!integer)
        fail("readImageUint: {} is not an integer or 8-bit format; use readImageFloat",
             formatName(image.format));
    std::vector<uint8_t> bytes = readImage(ctx, image, mip);
    std::vector<uint32_t> out(bytes.size() / f.bytesPerChannel);
    for (size_t i = 0; i < out.size(); ++i) {
        uint32_t v = 0;
        std::memcpy(&v, bytes.data() + i * f.bytesPerChannel, f.bytesPerChannel);
        out[i] = v;
    }
    return out;
}

} // namespace meridian::gfx
