// The window's swapchain (the viewer only; every other path is headless). The surface comes
// from the context (ContextDesc::createSurface), which also enabled VK_KHR_swapchain and chose a
// device whose queue family presents to it.
//
// One frame in flight: the caller waits for its frame's fence before acquiring again, so one
// "acquired" semaphore suffices; "presentReady" is per image, because an image's previous
// present may still wait on it until that image is acquired again.
#pragma once

#include "gfx/context.h"

#include <vector>

namespace meridian::gfx {

struct SwapchainDesc {
    VkExtent2D extent{0, 0}; // wanted (the window's framebuffer size); the surface may impose one
    bool vsync = true;       // FIFO; off: MAILBOX, else IMMEDIATE, else FIFO
};

struct Swapchain {
    VkSwapchainKHR swapchain = VK_NULL_HANDLE;
    VkFormat format = VK_FORMAT_UNDEFINED;
    VkColorSpaceKHR colorSpace = VK_COLOR_SPACE_SRGB_NONLINEAR_KHR;
    VkPresentModeKHR presentMode = VK_PRESENT_MODE_FIFO_KHR;
    VkExtent2D extent{0, 0};
    VkImageUsageFlags usage = 0; // COLOR_ATTACHMENT | TRANSFER_DST, and TRANSFER_SRC if possible
    uint32_t minImageCount = 0;
    std::vector<VkImage> images;
    std::vector<VkImageView> views;
    std::vector<VkSemaphore> presentReady; // per image
    VkSemaphore acquired = VK_NULL_HANDLE;
};

// Creates the swapchain, or recreates it (after a resize or VK_ERROR_OUT_OF_DATE_KHR: the old one
// is handed to the driver as oldSwapchain and destroyed). Waits for the device to go idle first.
// Returns false, with nothing created, while the surface has a zero extent (a minimized window).
bool createSwapchain(Context& ctx, Swapchain& sc, const SwapchainDesc& desc);
void destroySwapchain(Context& ctx, Swapchain& sc);

enum class SwapStatus {
    Ok,
    Suboptimal, // the image was acquired or presented, but the swapchain should be recreated
    OutOfDate,  // nothing acquired or presented: recreate and try again
};

// vkAcquireNextImageKHR signalling sc.acquired; other errors throw (VK_ERROR_DEVICE_LOST, ...).
SwapStatus acquireImage(Context& ctx, Swapchain& sc, uint32_t* index);
// vkQueuePresentKHR waiting for sc.presentReady[index].
SwapStatus presentImage(Context& ctx, Swapchain& sc, uint32_t index);

} // namespace meridian::gfx
