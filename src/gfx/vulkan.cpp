// VkResult names and the error thrown for a failed call (vulkan.h).
#include "gfx/vulkan.h"

#include "core/error.h"

#include <string_view>

namespace meridian::gfx {

const char* vkResultName(VkResult result) {
    switch (result) {
#define MERIDIAN_RESULT(name)                                                                      \
    case name:                                                                                     \
        return #name;
        MERIDIAN_RESULT(VK_SUCCESS)
        MERIDIAN_RESULT(VK_NOT_READY)
        MERIDIAN_RESULT(VK_TIMEOUT)
        MERIDIAN_RESULT(VK_EVENT_SET)
        MERIDIAN_RESULT(VK_EVENT_RESET)
        MERIDIAN_RESULT(VK_INCOMPLETE)
        MERIDIAN_RESULT(VK_ERROR_OUT_OF_HOST_MEMORY)
        MERIDIAN_RESULT(VK_ERROR_OUT_OF_DEVICE_MEMORY)
        MERIDIAN_RESULT(VK_ERROR_INITIALIZATION_FAILED)
        MERIDIAN_RESULT(VK_ERROR_DEVICE_LOST)
        MERIDIAN_RESULT(VK_ERROR_MEMORY_MAP_FAILED)
        MERIDIAN_RESULT(VK_ERROR_LAYER_NOT_PRESENT)
        MERIDIAN_RESULT(VK_ERROR_EXTENSION_NOT_PRESENT)
        MERIDIAN_RESULT(VK_ERROR_FEATURE_NOT_PRESENT)
        MERIDIAN_RESULT(VK_ERROR_INCOMPATIBLE_DRIVER)
        MERIDIAN_RESULT(VK_ERROR_TOO_MANY_OBJECTS)
        MERIDIAN_RESULT(VK_ERROR_FORMAT_NOT_SUPPORTED)
        MERIDIAN_RESULT(VK_ERROR_FRAGMENTED_POOL)
        MERIDIAN_RESULT(VK_ERROR_UNKNOWN)
        MERIDIAN_RESULT(VK_ERROR_OUT_OF_POOL_MEMORY)
        MERIDIAN_RESULT(VK_ERROR_INVALID_EXTERNAL_HANDLE)
        MERIDIAN_RESULT(VK_ERROR_FRAGMENTATION)
        MERIDIAN_RESULT(VK_ERROR_INVALID_OPAQUE_CAPTURE_ADDRESS)
        MERIDIAN_RESULT(VK_PIPELINE_COMPILE_REQUIRED)
        MERIDIAN_RESULT(VK_ERROR_SURFACE_LOST_KHR)
        MERIDIAN_RESULT(VK_ERROR_NATIVE_WINDOW_IN_USE_KHR)
        MERIDIAN_RESULT(VK_SUBOPTIMAL_KHR)
        MERIDIAN_RESULT(VK_ERROR_OUT_OF_DATE_KHR)
        MERIDIAN_RESULT(VK_ERROR_VALIDATION_FAILED_EXT)
        MERIDIAN_RESULT(VK_ERROR_INVALID_SHADER_NV)
#undef MERIDIAN_RESULT
    default:
        return nullptr;
    }
}

void vkFail(const char* call, VkResult result) {
    std::string_view name(call);
    name = name.substr(0, name.find('('));
    while (!name.empty() && name.back() == ' ') name.remove_suffix(1);
    const char* resultName = vkResultName(result);
    if (resultName) fail("{} failed: {}", name, resultName);
    fail("{} failed: VkResult({})", name, int(result));
}

} // namespace meridian::gfx
