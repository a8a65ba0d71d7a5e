// Surface formats, present modes and the swapchain's life cycle (swapchain.h).
#include "gfx/swapchain.h"

#include "core/error.h"
#include "core/log.h"

#include <algorithm>

namespace meridian::gfx {

namespace {

VkSurfaceFormatKHR chooseFormat(VkPhysicalDevice device, VkSurfaceKHR surface) {
    uint32_t count = 0;
    VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(device, surface, &count, nullptr));
    std::vector<VkSurfaceFormatKHR> formats(count);
    VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(device, surface, &count, formats.data()));
    if (formats.empty()) fail("gfx: the window surface offers no formats");
    // An sRGB format: the renderer's final image is R8G8B8A8_SRGB, so a blit copies the encoded
    // values unchanged and ImGui's colours (sRGB-authored) are stored through the same curve.
    for (VkFormat want : {VK_FORMAT_B8G8R8A8_SRGB, VK_FORMAT_R8G8B8A8_SRGB})
        for (const VkSurfaceFormatKHR& f : formats)
            if (f.format == want && f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR) return f;
    return formats[0];
}

VkPresentModeKHR chooseMode(VkPhysicalDevice device, VkSurfaceKHR surface, bool vsync) {
    if (vsync) return VK_PRESENT_MODE_FIFO_KHR; // always supported
    uint32_t count = 0;
    VK_CHECK(vkGetPhysicalDeviceSurfacePresentModesKHR(device, surface, &count, nullptr));
    std::vector<VkPresentModeKHR> modes(count);
    VK_CHECK(vkGetPhysicalDeviceSurfacePresentModesKHR(device, surface, &count, modes.data()));
    for (VkPresentModeKHR want : {VK_PRESENT_MODE_MAILBOX_KHR, VK_PRESENT_MODE_IMMEDIATE_KHR})
        if (std::find(modes.begin(), modes.end(), want) != modes.end()) return want;
    return VK_PRESENT_MODE_FIFO_KHR;
}

void destroyViews(Context& ctx, Swapchain& sc) {
    for (VkImageView v : sc.views) vkDestroyImageView(ctx.device, v, nullptr);
    for (VkSemaphore s : sc.presentReady) vkDestroySemaphore(ctx.device, s, nullptr);
    sc.views.clear();
    sc.presentReady.clear();
    sc.images.clear();
}

VkSemaphore createSemaphore(Context& ctx) {
    VkSemaphoreCreateInfo info{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    VkSemaphore s = VK_NULL_HANDLE;
    VK_CHECK(vkCreateSemaphore(ctx.device, &info, nullptr, &s));
    return s;
}

} // namespace

bool createSwapchain(Context& ctx, Swapchain& sc, const SwapchainDesc& desc) {
    if (!ctx.surface) fail("gfx: the context has no surface (ContextDesc::createSurface)");
    VK_CHECK(vkDeviceWaitIdle(ctx.device));
    VkSurfaceCapabilitiesKHR caps{};
    VK_CHECK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(ctx.physicalDevice, ctx.surface, &caps));
    VkExtent2D extent = caps.currentExtent;
    if (extent.width == 0xFFFFFFFFu) // the surface takes the swapchain's size
        extent = {
            std::clamp(desc.extent.width, caps.minImageExtent.width, caps.maxImageExtent.width),
            std::clamp(desc.extent.height, caps.minImageExtent.height, caps.maxImageExtent.height)};
    if (extent.width == 0 || extent.height == 0 || desc.extent.width == 0 ||
        desc.extent.height == 0)
        return false; // minimized: no swapchain can exist now

    const VkSurfaceFormatKHR format = chooseFormat(ctx.physicalDevice, ctx.surface);
    uint32_t images = std::max(caps.minImageCount + 1, 2u);
    if (caps.maxImageCount > 0) images = std::min(images, caps.maxImageCount);
    const VkImageUsageFlags need =
        VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    if ((caps.supportedUsageFlags & need) != need)
        fail("gfx: the window surface cannot be a blit destination and a colour attachment");
    // TRANSFER_SRC lets --screenshot read back exactly what is presented.
    const VkImageUsageFlags usage =
        need | (caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT);

    VkSwapchainCreateInfoKHR info{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
    info.surface = ctx.surface;
    info.minImageCount = images;
    info.imageFormat = format.format;
    info.imageColorSpace = format.colorSpace;
    info.imageExtent = extent;
    info.imageArrayLayers = 1;
    info.imageUsage = usage;
    info.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
    info.preTransform = (caps.supportedTransforms & VK_SURFACE_TRANSFORM_IDENTITY_BIT_KHR)
                            ? VK_SURFACE_TRANSFORM_IDENTITY_BIT_KHR
                            : caps.currentTransform;
    info.compositeAlpha = (caps.supportedCompositeAlpha & VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR)
                              ? VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR
                              : VkCompositeAlphaFlagBitsKHR(caps.supportedCompositeAlpha &
                                                            -caps.supportedCompositeAlpha);
    info.presentMode = chooseMode(ctx.physicalDevice, ctx.surface, desc.vsync);
    info.clipped = VK_TRUE;
    info.oldSwapchain = sc.swapchain;
    VkSwapchainKHR created = VK_NULL_HANDLE;
    VK_CHECK(vkCreateSwapchainKHR(ctx.device, &info, nullptr, &created));

    destroyViews(ctx, sc);
    if (sc.swapchain) vkDestroySwapchainKHR(ctx.device, sc.swapchain, nullptr);
    sc.swapchain = created;
    sc.format = format.format;
    sc.colorSpace = format.colorSpace;
    sc.presentMode = info.presentMode;
    sc.extent = extent;
    sc.usage = usage;
    sc.minImageCount = images;
    uint32_t count = 0;
    VK_CHECK(vkGetSwapchainImagesKHR(ctx.device, sc.swapchain, &count, nullptr));
    sc.images.resize(count);
    VK_CHECK(vkGetSwapchainImagesKHR(ctx.device, sc.swapchain, &count, sc.images.data()));
    for (VkImage image : sc.images) {
        VkImageViewCreateInfo v{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
        v.image = image;
        v.viewType = VK_IMAGE_VIEW_TYPE_2D;
        v.format = sc.format;
        v.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        VkImageView view = VK_NULL_HANDLE;
        VK_CHECK(vkCreateImageView(ctx.device, &v, nullptr, &view));
        sc.views.push_back(view);
        sc.presentReady.push_back(createSemaphore(ctx));
    }
    if (!sc.acquired) sc.acquired = createSemaphore(ctx);
    logDebug("gfx: swapchain {}x{}, {} images, format {}, present mode {}", extent.width,
             extent.height, count, int(sc.format), int(sc.presentMode));
    return true;
}

void destroySwapchain(Context& ctx, Swapchain& sc) {
    if (!ctx.device) return;
    vkDeviceWaitIdle(ctx.device); // no throw: also used while unwinding after a device loss
    destroyViews(ctx, sc);
    if (sc.acquired) vkDestroySemaphore(ctx.device, sc.acquired, nullptr);
    if (sc.swapchain) vkDestroySwapchainKHR(ctx.device, sc.swapchain, nullptr);
    sc = {};
}

SwapStatus acquireImage(Context& ctx, Swapchain& sc, uint32_t* index) {
    VkResult r = vkAcquireNextImageKHR(ctx.device, sc.swapchain, UINT64_MAX, sc.acquired,
                                       VK_NULL_HANDLE, index);
    if (r == VK_ERROR_OUT_OF_DATE_KHR) return SwapStatus::OutOfDate;
    VK_CHECK(r);
    return r == VK_SUBOPTIMAL_KHR ? SwapStatus::Suboptimal : SwapStatus::Ok;
}

SwapStatus presentImage(Context& ctx, Swapchain& sc, uint32_t index) {
    VkPresentInfoKHR info{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
    info.waitSemaphoreCount = 1;
    info.pWaitSemaphores = &sc.presentReady[index];
    info.swapchainCount = 1;
    info.pSwapchains = &sc.swapchain;
    info.pImageIndices = &index;
    VkResult r = vkQueuePresentKHR(ctx.queue, &info);
    if (r == VK_ERROR_OUT_OF_DATE_KHR) return SwapStatus::OutOfDate;
    VK_CHECK(r);
    return r == VK_SUBOPTIMAL_KHR ? SwapStatus::Suboptimal : SwapStatus::Ok;
}

} // namespace meridian::gfx
