// Buffers, images, image views and samplers: plain structs and free functions. Every resource
// gets its memory from the context's allocator (memory.h). Images are created in
// VK_IMAGE_LAYOUT_UNDEFINED. Each image and buffer carries the record of its last use (SyncState),
// from which gfx/sync.h use() writes the next barrier.
#pragma once

#include "gfx/context.h"

#include <cstdint>

namespace meridian::gfx {

// How a resource was last used in the command stream recorded so far (synchronization2 terms).
// The next use() waits on it and updates it (docs/gfx.md, "Synchronization"). It describes the
// recording order: it is right as long as command buffers are submitted in the order they were
// recorded, which is how Meridian uses its single queue.
struct SyncState {
    VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED; // images only
    // The last write: the stages a barrier must wait on to follow it and the accesses it made.
    // After a layout transition done for a read, the "write" is the transition and its stage is
    // the stage the barrier released (a later barrier chains from there).
    VkPipelineStageFlags2 writeStages = VK_PIPELINE_STAGE_2_NONE;
    VkAccessFlags2 writeAccess = VK_ACCESS_2_NONE;
    // The stages and accesses the last write was made visible to (a read there needs no barrier).
    VkPipelineStageFlags2 visibleStages = VK_PIPELINE_STAGE_2_NONE;
    VkAccessFlags2 visibleAccess = VK_ACCESS_2_NONE;
    // The stages that read it since the last write: a later write must wait for them.
    VkPipelineStageFlags2 readStages = VK_PIPELINE_STAGE_2_NONE;
};

struct BufferDesc {
    VkDeviceSize size = 0;
    VkBufferUsageFlags usage = 0; // TRANSFER_SRC/DST are always added
    MemoryUsage memory = MemoryUsage::GpuOnly;
    const char* name = nullptr; // debug name (validation messages, RenderDoc)
};

struct Buffer {
    VkBuffer buffer = VK_NULL_HANDLE;
    Allocation allocation;
    VkDeviceSize size = 0;
    void* data = nullptr; // mapped pointer for Upload/Readback memory (and host-visible GpuOnly)
    // Last use (gfx/sync.h). Mutable: it follows the command stream, not the buffer's contents,
    // so a pass that only reads a buffer it was handed const still records the read.
    mutable SyncState sync;
};

// Throws meridian::Error naming the failed call (vkCreateBuffer, vkAllocateMemory, ...).
Buffer createBuffer(Context& ctx, const BufferDesc& desc);
void destroyBuffer(Context& ctx, Buffer& buffer); // clears `buffer`; a cleared one is ignored

enum class ImageKind {
    Image2D, // layers = 1
    Image3D, // depth > 1
    Cube,    // 6 layers (+X, -X, +Y, -Y, +Z, -Z); layers = 6·n makes a cube array
    Array2D, // `layers` 2D layers
};

struct ImageDesc {
    ImageKind kind = ImageKind::Image2D;
    VkFormat format = VK_FORMAT_R8G8B8A8_UNORM;
    uint32_t width = 1;
    uint32_t height = 1;
    uint32_t depth = 1;  // Image3D only
    uint32_t layers = 1; // Array2D: layer count; Cube: 6 (or 6·n); ignored otherwise
    uint32_t mips = 1;   // 0: the full chain down to 1×1
    VkImageUsageFlags usage = VK_IMAGE_USAGE_SAMPLED_BIT; // TRANSFER_SRC/DST always added
    const char* name = nullptr;
};

struct Image {
    VkImage image = VK_NULL_HANDLE;
    VkImageView view = VK_NULL_HANDLE; // all mips and layers (2D, 3D, CUBE or 2D_ARRAY view)
    Allocation allocation;
    ImageKind kind = ImageKind::Image2D;
    VkFormat format = VK_FORMAT_UNDEFINED;
    VkExtent3D extent{0, 0, 0};
    uint32_t mips = 1;
    uint32_t layers = 1;
    VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT;
    // Last use and layout of every mip and layer (gfx/sync.h). Mutable for the reason Buffer's is.
    mutable SyncState sync;
};

Image createImage(Context& ctx, const ImageDesc& desc);
void destroyImage(Context& ctx, Image& image); // also destroys image.view

// A further view (a single mip or layer, a 2D view of a cube face, ...); destroy it yourself.
VkImageView createImageView(Context& ctx, const Image& image, VkImageViewType type,
                            uint32_t baseMip = 0, uint32_t mipCount = VK_REMAINING_MIP_LEVELS,
                            uint32_t baseLayer = 0,
                            uint32_t layerCount = VK_REMAINING_ARRAY_LAYERS);
void destroyImageView(Context& ctx, VkImageView& view);

struct SamplerDesc {
    VkFilter filter = VK_FILTER_LINEAR;
    VkSamplerMipmapMode mipmap = VK_SAMPLER_MIPMAP_MODE_LINEAR;
    VkSamplerAddressMode address = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    float maxAnisotropy = 0.0f; // > 1 enables anisotropy (if the device has it)
    bool compare = false;       // shadow-map comparison sampler
    VkCompareOp compareOp = VK_COMPARE_OP_LESS_OR_EQUAL;
    float maxLod = VK_LOD_CLAMP_NONE;
    VkBorderColor border = VK_BORDER_COLOR_FLOAT_OPAQUE_WHITE;
    const char* name = nullptr;
};
VkSampler createSampler(Context& ctx, const SamplerDesc& desc = {});
void destroySampler(Context& ctx, VkSampler& sampler);

// Formats Meridian reads and writes (transfer.h converts them): how they are laid out.
enum class ChannelType { Unorm, Srgb, Uint, Sint, Float16, Float32, Depth32 };
struct FormatInfo {
    uint32_t channels = 0;
    uint32_t bytesPerChannel = 0;
    ChannelType type = ChannelType::Unorm;
    uint32_t texelBytes() const { return channels * bytesPerChannel; }
};
// Throws meridian::Error for a format this layer does not handle.
FormatInfo formatInfo(VkFormat format);
bool isDepthFormat(VkFormat format);
const char* formatName(VkFormat format);
uint32_t mipCount(uint32_t width, uint32_t height, uint32_t depth = 1); // full chain

} // namespace meridian::gfx
