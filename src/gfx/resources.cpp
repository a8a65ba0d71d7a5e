// Buffers, images, views, samplers (resources.h).
#include "gfx/resources.h"

#include "core/error.h"

#include <algorithm>
#include <bit>

namespace meridian::gfx {

Buffer createBuffer(Context& ctx, const BufferDesc& desc) {
    const char* name = desc.name ? desc.name : "unnamed";
    if (desc.size == 0) fail("createBuffer({}): size is 0", name);
    // Past maxBufferSize, vkCreateBuffer is invalid usage rather than an error code.
    VkPhysicalDeviceMaintenance4Properties m4{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_4_PROPERTIES};
    VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    props.pNext = &m4;
    vkGetPhysicalDeviceProperties2(ctx.physicalDevice, &props);
    if (desc.size > m4.maxBufferSize)
        fail("createBuffer({}): {} bytes exceed the device's maxBufferSize of {}", name, desc.size,
             m4.maxBufferSize);
    VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = desc.size;
    info.usage = desc.usage | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    Buffer buffer;
    VK_CHECK(vkCreateBuffer(ctx.device, &info, nullptr, &buffer.buffer));
    buffer.size = desc.size;
    try {
        VkMemoryDedicatedRequirements dedicated{VK_STRUCTURE_TYPE_MEMORY_DEDICATED_REQUIREMENTS};
        VkMemoryRequirements2 req{VK_STRUCTURE_TYPE_MEMORY_REQUIREMENTS_2};
        req.pNext = &dedicated;
        VkBufferMemoryRequirementsInfo2 reqInfo{
            VK_STRUCTURE_TYPE_BUFFER_MEMORY_REQUIREMENTS_INFO_2};
        reqInfo.buffer = buffer.buffer;
        vkGetBufferMemoryRequirements2(ctx.device, &reqInfo, &req);
        VkMemoryDedicatedAllocateInfo dedicatedInfo{
            VK_STRUCTURE_TYPE_MEMORY_DEDICATED_ALLOCATE_INFO};
        dedicatedInfo.buffer = buffer.buffer;
        bool wantDedicated =
            dedicated.prefersDedicatedAllocation || dedicated.requiresDedicatedAllocation;
        buffer.allocation = allocateMemory(ctx.allocator, req.memoryRequirements, desc.memory, true,
                                           wantDedicated ? &dedicatedInfo : nullptr);
        VK_CHECK(vkBindBufferMemory(ctx.device, buffer.buffer, buffer.allocation.memory,
                                    buffer.allocation.offset));
    } catch (...) {
        freeMemory(ctx.allocator, buffer.allocation);
        vkDestroyBuffer(ctx.device, buffer.buffer, nullptr);
        throw;
    }
    buffer.data = buffer.allocation.mapped;
    setDebugName(ctx, VK_OBJECT_TYPE_BUFFER, buffer.buffer, desc.name);
    return buffer;
}

void destroyBuffer(Context& ctx, Buffer& buffer) {
    if (buffer.buffer) vkDestroyBuffer(ctx.device, buffer.buffer, nullptr);
    freeMemory(ctx.allocator, buffer.allocation);
    buffer = {};
}

uint32_t mipCount(uint32_t width, uint32_t height, uint32_t depth) {
    uint32_t largest = std::max({width, height, depth, 1u});
    return uint32_t(std::bit_width(largest));
}

bool isDepthFormat(VkFormat format) {
    return format == VK_FORMAT_D32_SFLOAT || format == VK_FORMAT_D16_UNORM ||
           format == VK_FORMAT_D24_UNORM_S8_UINT || format == VK_FORMAT_D32_SFLOAT_S8_UINT;
}

FormatInfo formatInfo(VkFormat format) {
    switch (format) {
    case VK_FORMAT_R8_UNORM:
        return {1, 1, ChannelType::Unorm};
    case VK_FORMAT_R8G8_UNORM:
        return {2, 1, ChannelType::Unorm};
    case VK_FORMAT_R8G8B8A8_UNORM:
        return {4, 1, ChannelType::Unorm};
    case VK_FORMAT_B8G8R8A8_UNORM:
        return {4, 1, ChannelType::Unorm};
    case VK_FORMAT_R8G8B8A8_SRGB:
        return {4, 1, ChannelType::Srgb};
    case VK_FORMAT_B8G8R8A8_SRGB:
        return {4, 1, ChannelType::Srgb};
    case VK_FORMAT_R8_UINT:
        return {1, 1, ChannelType::Uint};
    case VK_FORMAT_R8G8B8A8_UINT:
        return {4, 1, ChannelType::Uint};
    case VK_FORMAT_R16_SFLOAT:
        return {1, 2, ChannelType::Float16};
    case VK_FORMAT_R16G16_SFLOAT:
        return {2, 2, ChannelType::Float16};
    case VK_FORMAT_R16G16B16A16_SFLOAT:
        return {4, 2, ChannelType::Float16};
    case VK_FORMAT_R16_UINT:
        return {1, 2, ChannelType::Uint};
    case VK_FORMAT_R32_SFLOAT:
        return {1, 4, ChannelType::Float32};
    case VK_FORMAT_R32G32_SFLOAT:
        return {2, 4, ChannelType::Float32};
    case VK_FORMAT_R32G32B32A32_SFLOAT:
        return {4, 4, ChannelType::Float32};
    case VK_FORMAT_R32_UINT:
        return {1, 4, ChannelType::Uint};
    case VK_FORMAT_R32G32_UINT:
        return {2, 4, ChannelType::Uint};
    case VK_FORMAT_R32G32B32A32_UINT:
        return {4, 4, ChannelType::Uint};
    case VK_FORMAT_R32_SINT:
        return {1, 4, ChannelType::Sint};
    case VK_FORMAT_D32_SFLOAT:
        return {1, 4, ChannelType::Depth32};
    default:
        fail("gfx: image format {} is not supported here", formatName(format));
    }
}

const char* formatName(VkFormat format) {
    switch (format) {
#define MERIDIAN_FORMAT(name)                                                                      \
    case VK_FORMAT_##name:                                                                         \
        return #name;
        MERIDIAN_FORMAT(UNDEFINED)
        MERIDIAN_FORMAT(R8_UNORM)
        MERIDIAN_FORMAT(R8G8_UNORM)
        MERIDIAN_FORMAT(R8G8B8A8_UNORM)
        MERIDIAN_FORMAT(B8G8R8A8_UNORM)
        MERIDIAN_FORMAT(R8G8B8A8_SRGB)
        MERIDIAN_FORMAT(B8G8R8A8_SRGB)
        MERIDIAN_FORMAT(R8_UINT)
        MERIDIAN_FORMAT(R8G8B8A8_UINT)
        MERIDIAN_FORMAT(R16_SFLOAT)
        MERIDIAN_FORMAT(R16G16_SFLOAT)
        MERIDIAN_FORMAT(R16G16B16A16_SFLOAT)
        MERIDIAN_FORMAT(R16_UINT)
        MERIDIAN_FORMAT(R32_SFLOAT)
        MERIDIAN_FORMAT(R32G32_SFLOAT)
        MERIDIAN_FORMAT(R32G32B32_SFLOAT)
        MERIDIAN_FORMAT(R32G32B32A32_SFLOAT)
        MERIDIAN_FORMAT(R32_UINT)
        MERIDIAN_FORMAT(R32G32_UINT)
        MERIDIAN_FORMAT(R32G32B32_UINT)
        MERIDIAN_FORMAT(R32G32B32A32_UINT)
        MERIDIAN_FORMAT(R32_SINT)
        MERIDIAN_FORMAT(R32G32_SINT)
        MERIDIAN_FORMAT(R32G32B32_SINT)
        MERIDIAN_FORMAT(R32G32B32A32_SINT)
        MERIDIAN_FORMAT(D16_UNORM)
        MERIDIAN_FORMAT(D32_SFLOAT)
        MERIDIAN_FORMAT(D24_UNORM_S8_UINT)
        MERIDIAN_FORMAT(D32_SFLOAT_S8_UINT)
        MERIDIAN_FORMAT(B10G11R11_UFLOAT_PACK32)
        MERIDIAN_FORMAT(A2B10G10R10_UNORM_PACK32)
#undef MERIDIAN_FORMAT
    default:
        return "(unlisted format)";
    }
}

namespace {

VkImageViewType defaultViewType(ImageKind kind, uint32_t layers) {
    switch (kind) {
    case ImageKind::Image2D:
        return VK_IMAGE_VIEW_TYPE_2D;
    case ImageKind::Image3D:
        return VK_IMAGE_VIEW_TYPE_3D;
    case ImageKind::Cube:
        return layers > 6 ? VK_IMAGE_VIEW_TYPE_CUBE_ARRAY : VK_IMAGE_VIEW_TYPE_CUBE;
    case ImageKind::Array2D:
        return VK_IMAGE_VIEW_TYPE_2D_ARRAY;
    }
    return VK_IMAGE_VIEW_TYPE_2D;
}

VkImageAspectFlags aspectOf(VkFormat format) {
    if (format == VK_FORMAT_D24_UNORM_S8_UINT || format == VK_FORMAT_D32_SFLOAT_S8_UINT)
        return VK_IMAGE_ASPECT_DEPTH_BIT | VK_IMAGE_ASPECT_STENCIL_BIT;
    return isDepthFormat(format) ? VK_IMAGE_ASPECT_DEPTH_BIT : VK_IMAGE_ASPECT_COLOR_BIT;
}

} // namespace

Image createImage(Context& ctx, const ImageDesc& desc) {
    const char* name = desc.name ? desc.name : "unnamed";
    if (desc.width == 0 || desc.height == 0 || desc.depth == 0)
        fail("createImage({}): extent {}x{}x{} is empty", name, desc.width, desc.height,
             desc.depth);
    Image image;
    image.kind = desc.kind;
    image.format = desc.format;
    image.aspect = aspectOf(desc.format);
    image.extent = {desc.width, desc.height, desc.kind == ImageKind::Image3D ? desc.depth : 1};
    image.layers = 1;
    if (desc.kind == ImageKind::Array2D) image.layers = std::max(desc.layers, 1u);
    if (desc.kind == ImageKind::Cube) {
        image.layers = desc.layers < 6 ? 6 : desc.layers;
        if (image.layers % 6 != 0)
            fail("createImage({}): a cube image needs a multiple of 6 layers, not {}", name,
                 desc.layers);
        if (desc.width != desc.height)
            fail("createImage({}): cube faces must be square, not {}x{}", name, desc.width,
                 desc.height);
    }
    uint32_t fullChain = mipCount(image.extent.width, image.extent.height, image.extent.depth);
    image.mips = desc.mips == 0 ? fullChain : desc.mips;
    if (image.mips > fullChain)
        fail("createImage({}): {} mips asked for, a {}x{}x{} image has at most {}", name,
             image.mips, image.extent.width, image.extent.height, image.extent.depth, fullChain);

    VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    VkImageUsageFlags usage =
        desc.usage | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    info.flags = desc.kind == ImageKind::Cube ? VK_IMAGE_CREATE_CUBE_COMPATIBLE_BIT : 0;
    info.imageType = desc.kind == ImageKind::Image3D ? VK_IMAGE_TYPE_3D : VK_IMAGE_TYPE_2D;
    info.format = desc.format;
    info.extent = image.extent;
    info.mipLevels = image.mips;
    info.arrayLayers = image.layers;
    info.samples = VK_SAMPLE_COUNT_1_BIT;
    info.tiling = VK_IMAGE_TILING_OPTIMAL;
    info.usage = usage;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    // Ask first: an unsupported format/usage or an extent past the format's limits would be
    // invalid usage in vkCreateImage, while this query answers with an error code.
    VkImageFormatProperties limits{};
    try {
        VK_CHECK(vkGetPhysicalDeviceImageFormatProperties(ctx.physicalDevice, info.format,
                                                          info.imageType, info.tiling, usage,
                                                          info.flags, &limits));
    } catch (const Error& e) {
        fail("createImage({}): {} ({} with usage {:#x})", name, e.what(), formatName(desc.format),
             uint32_t(usage));
    }
    if (info.extent.width > limits.maxExtent.width ||
        info.extent.height > limits.maxExtent.height ||
        info.extent.depth > limits.maxExtent.depth || info.arrayLayers > limits.maxArrayLayers)
        fail("createImage({}): {}x{}x{} with {} layers exceeds the {} limit of {}x{}x{} with {} "
             "layers",
             name, info.extent.width, info.extent.height, info.extent.depth, info.arrayLayers,
             formatName(desc.format), limits.maxExtent.width, limits.maxExtent.height,
             limits.maxExtent.depth, limits.maxArrayLayers);
    VK_CHECK(vkCreateImage(ctx.device, &info, nullptr, &image.image));
    try {
        VkMemoryDedicatedRequirements dedicated{VK_STRUCTURE_TYPE_MEMORY_DEDICATED_REQUIREMENTS};
        VkMemoryRequirements2 req{VK_STRUCTURE_TYPE_MEMORY_REQUIREMENTS_2};
        req.pNext = &dedicated;
        VkImageMemoryRequirementsInfo2 reqInfo{VK_STRUCTURE_TYPE_IMAGE_MEMORY_REQUIREMENTS_INFO_2};
        reqInfo.image = image.image;
        vkGetImageMemoryRequirements2(ctx.device, &reqInfo, &req);
        VkMemoryDedicatedAllocateInfo dedicatedInfo{
            VK_STRUCTURE_TYPE_MEMORY_DEDICATED_ALLOCATE_INFO};
        dedicatedInfo.image = image.image;
        bool wantDedicated =
            dedicated.prefersDedicatedAllocation || dedicated.requiresDedicatedAllocation;
        image.allocation =
            allocateMemory(ctx.allocator, req.memoryRequirements, MemoryUsage::GpuOnly, false,
                           wantDedicated ? &dedicatedInfo : nullptr);
        VK_CHECK(vkBindImageMemory(ctx.device, image.image, image.allocation.memory,
                                   image.allocation.offset));
        image.view = createImageView(ctx, image, defaultViewType(desc.kind, image.layers));
    } catch (...) {
        freeMemory(ctx.allocator, image.allocation);
        vkDestroyImage(ctx.device, image.image, nullptr);
        throw;
    }
    setDebugName(ctx, VK_OBJECT_TYPE_IMAGE, image.image, desc.name);
    setDebugName(ctx, VK_OBJECT_TYPE_IMAGE_VIEW, image.view, desc.name);
    return image;
}

void destroyImage(Context& ctx, Image& image) {
    if (image.view) vkDestroyImageView(ctx.device, image.view, nullptr);
    if (image.image) vkDestroyImage(ctx.device, image.image, nullptr);
    freeMemory(ctx.allocator, image.allocation);
    image = {};
}

VkImageView createImageView(Context& ctx, const Image& image, VkImageViewType type,
                            uint32_t baseMip, uint32_t mipCount, uint32_t baseLayer,
                            uint32_t layerCount) {
    VkImageViewCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    info.image = image.image;
    info.viewType = type;
    info.format = image.format;
    // A view of a depth/stencil image reads depth only (what a shader samples).
    info.subresourceRange.aspectMask =
        image.aspect & ~VkImageAspectFlags(VK_IMAGE_ASPECT_STENCIL_BIT);
    info.subresourceRange.baseMipLevel = baseMip;
    info.subresourceRange.levelCount = mipCount;
    info.subresourceRange.baseArrayLayer = baseLayer;
    info.subresourceRange.layerCount = layerCount;
    VkImageView view = VK_NULL_HANDLE;
    VK_CHECK(vkCreateImageView(ctx.device, &info, nullptr, &view));
    return view;
}

void destroyImageView(Context& ctx, VkImageView& view) {
    if (view) vkDestroyImageView(ctx.device, view, nullptr);
    view = VK_NULL_HANDLE;
}

VkSampler createSampler(Context& ctx, const SamplerDesc& desc) {
    VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    info.magFilter = desc.filter;
    info.minFilter = desc.filter;
    info.mipmapMode = desc.mipmap;
    info.addressModeU = info.addressModeV = info.addressModeW = desc.address;
    bool anisotropy = desc.maxAnisotropy > 1.0f && ctx.features.samplerAnisotropy;
    info.anisotropyEnable = anisotropy ? VK_TRUE : VK_FALSE;
    info.maxAnisotropy =
        anisotropy ? std::min(desc.maxAnisotropy, ctx.properties.limits.maxSamplerAnisotropy)
                   : 1.0f;
    info.compareEnable = desc.compare ? VK_TRUE : VK_FALSE;
    info.compareOp = desc.compareOp;
    info.minLod = 0.0f;
    info.maxLod = desc.maxLod;
    info.borderColor = desc.border;
    VkSampler sampler = VK_NULL_HANDLE;
    VK_CHECK(vkCreateSampler(ctx.device, &info, nullptr, &sampler));
    setDebugName(ctx, VK_OBJECT_TYPE_SAMPLER, sampler, desc.name);
    return sampler;
}

void destroySampler(Context& ctx, VkSampler& sampler) {
    if (sampler) vkDestroySampler(ctx.device, sampler, nullptr);
    sampler = VK_NULL_HANDLE;
}

} // namespace meridian::gfx
