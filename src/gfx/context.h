// The Vulkan context: instance, the chosen physical device, the logical device with one
// graphics+compute queue, the memory allocator and (optionally) the validation layer. Headless
// unless ContextDesc::createSurface is given (the viewer): then the instance also enables the
// window system's surface extensions, the device VK_KHR_swapchain, and the chosen device must
// present to that surface from its queue family (gfx/swapchain.h).
//
// Device choice (never "the first one"): MERIDIAN_DEVICE (or ContextDesc::device) names a
// substring of the device name to force one; otherwise the best suitable device by type
// (discrete > integrated > virtual > CPU, so Mesa lavapipe only when there is no GPU), then by
// device-local memory. Suitable: Vulkan 1.3 (or 1.2 with VK_KHR_dynamic_rendering,
// VK_KHR_synchronization2 and VK_KHR_maintenance4, whose entry points then stand in for the core
// ones: docs/gfx.md), dynamicRendering, synchronization2, maintenance4, VK_KHR_push_descriptor,
// a queue family with graphics + compute + timestamps.
#pragma once

#include "gfx/memory.h"
#include "gfx/vulkan.h"

#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace meridian::gfx {

struct ContextDesc {
    // VK_LAYER_KHRONOS_validation + a debug-utils messenger that counts and logs every message.
    bool validation = false;
    // With validation: also the layer's synchronization validation
    // (VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT), which reports missing or
    // too weak barriers (read-after-write, write-after-read, ... hazards, "SYNC-HAZARD-*") as
    // errors, counted like every other message.
    bool synchronizationValidation = true;
    // Substring (case-insensitive) of the device name to use; empty: $MERIDIAN_DEVICE, else the
    // automatic choice.
    std::string device;
    // Presentation, for `meridian view` only (headless otherwise): the instance extensions the
    // window system needs (glfwGetRequiredInstanceExtensions: VK_KHR_surface + the X11 one), and
    // a function that makes the window's surface once the instance exists. The context owns and
    // destroys the surface.
    std::vector<std::string> instanceExtensions;
    std::function<VkSurfaceKHR(VkInstance)> createSurface;
};

// What the validation layer said. Every error and warning is counted and logged (logWarn).
struct ValidationLog {
    std::atomic<uint32_t> errors{0};
    std::atomic<uint32_t> warnings{0};
    std::mutex mutex;
    std::vector<std::string> messages; // the first 100, "error: ..." / "warning: ..."
};

struct DeviceInfo {
    VkPhysicalDevice physicalDevice = VK_NULL_HANDLE;
    std::string name;
    VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
    std::string driverName; // "llvmpipe", "NVIDIA", ...
    std::string driverInfo; // "Mesa 22.3.6 (LLVM 15.0.6)", ...
    uint32_t apiVersion = 0;
    uint32_t driverVersion = 0;
    uint32_t vendorId = 0;
    uint32_t deviceId = 0;
    VkDeviceSize deviceLocalBytes = 0;
    VkPhysicalDeviceLimits limits{};
    uint32_t queueFamily = ~0u; // graphics + compute + timestamps; ~0u if none
    bool suitable = false;
    std::string unsuitable; // why not, when !suitable
};

struct Context {
    VkInstance instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    VkPhysicalDevice physicalDevice = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    uint32_t queueFamily = 0;
    VkQueue queue = VK_NULL_HANDLE;
    VkCommandPool commandPool = VK_NULL_HANDLE; // for one-shot submissions (commands.h)
    DeviceInfo info;
    VkPhysicalDeviceProperties properties{};
    VkPhysicalDeviceFeatures features{};   // the core features enabled (geometryShader, ...)
    double timestampPeriodNs = 1.0;        // VkPhysicalDeviceLimits::timestampPeriod
    bool debugUtils = false;               // VK_EXT_debug_utils enabled: objects get debug names
    VkSurfaceKHR surface = VK_NULL_HANDLE; // ContextDesc::createSurface's; VK_KHR_swapchain on
    Allocator allocator;
    std::unique_ptr<ValidationLog> validation; // null when validation is off
};

// Waits for the device to go idle and destroys everything the context owns. Resources made from
// it must have been destroyed before. Called by ContextPtr; safe on a half-built context.
void destroyContext(Context& ctx);

struct ContextDeleter {
    void operator()(Context* ctx) const;
};
// The context lives on the heap (the validation callback holds a pointer into it) and is
// destroyed with destroyContext when the pointer goes.
using ContextPtr = std::unique_ptr<Context, ContextDeleter>;

// Throws meridian::Error when Vulkan cannot be loaded, no device is suitable, the forced device
// does not exist, or validation was asked for and the layer is not installed.
ContextPtr createContext(const ContextDesc& desc = {});

// Validation messages (errors + warnings) so far; 0 when validation is off.
uint32_t validationMessageCount(const Context& ctx);
std::vector<std::string> validationMessages(const Context& ctx);

// Every physical device with the reason it is not suitable, if any (a bare instance, no layers).
std::vector<DeviceInfo> listDevices();
// The device createContext would choose with `desc`; throws like createContext.
DeviceInfo chooseDevice(const std::vector<DeviceInfo>& devices, const ContextDesc& desc = {});
// "llvmpipe (LLVM 15.0.6, 256 bits) (cpu; llvmpipe Mesa 22.3.6 (LLVM 15.0.6); Vulkan 1.3.230)".
std::string describeDevice(const DeviceInfo& info);
// describeDevice of the device createContext({}) would use, without creating a device or
// validation; never throws (returns "no Vulkan device: REASON" instead). For `meridian --version`.
std::string describeDefaultDevice();
const char* deviceTypeName(VkPhysicalDeviceType type);

// Names a Vulkan object for the validation layer and debuggers (no-op without debug utils).
void setDebugName(const Context& ctx, VkObjectType type, uint64_t handle, const char* name);
template <typename Handle>
void setDebugName(const Context& ctx, VkObjectType type, Handle handle, const char* name) {
    setDebugName(ctx, type, reinterpret_cast<uint64_t>(handle), name);
}

} // namespace meridian::gfx
