// The one include for Vulkan in Meridian: volk (function pointers loaded at run time, so nothing
// links libvulkan directly) and the result check every call goes through.
//
//   VK_CHECK(vkCreateImage(ctx.device, &info, nullptr, &image));
//   // throws meridian::Error("vkCreateImage failed: VK_ERROR_OUT_OF_DEVICE_MEMORY")
#pragma once

#include "core/error.h"

#include <volk.h>

namespace meridian::gfx {

// "VK_ERROR_OUT_OF_DEVICE_MEMORY" for VK_ERROR_OUT_OF_DEVICE_MEMORY; nullptr if unknown.
const char* vkResultName(VkResult result);

// Throws meridian::Error "NAME failed: RESULT", NAME being `call` up to its first '('.
[[noreturn]] void vkFail(const char* call, VkResult result);

// Negative results (errors) throw; VK_SUCCESS and the positive status codes (VK_TIMEOUT,
// VK_NOT_READY, VK_INCOMPLETE, ...) are returned for the caller to look at.
inline VkResult vkCheck(VkResult result, const char* call) {
    if (result < 0) vkFail(call, result);
    return result;
}

} // namespace meridian::gfx

#define VK_CHECK(call) ::meridian::gfx::vkCheck((call), #call)
