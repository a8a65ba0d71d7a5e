// Instance and device creation (context.h).
#include "gfx/context.h"

#include "core/error.h"
#include "core/log.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <set>

#if defined(__SANITIZE_ADDRESS__)
#include <dlfcn.h>
#include <link.h>
#endif

namespace meridian::gfx {

namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

void loadVulkan() {
    static VkResult result = volkInitialize();
    if (result != VK_SUCCESS)
        fail("gfx: cannot load the Vulkan loader (libvulkan.so.1): {}", vkResultName(result));
    uint32_t version = volkGetInstanceVersion();
    if (version < VK_API_VERSION_1_3)
        fail("gfx: the Vulkan loader is version {}.{}, Meridian needs 1.3",
             VK_API_VERSION_MAJOR(version), VK_API_VERSION_MINOR(version));
}

std::string lower(std::string s) {
    for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

bool hasDeviceExtension(VkPhysicalDevice device, const char* name) {
    uint32_t count = 0;
    VK_CHECK(vkEnumerateDeviceExtensionProperties(device, nullptr, &count, nullptr));
    std::vector<VkExtensionProperties> extensions(count);
    VK_CHECK(vkEnumerateDeviceExtensionProperties(device, nullptr, &count, extensions.data()));
    for (const auto& e : extensions)
        if (std::strcmp(e.extensionName, name) == 0) return true;
    return false;
}

// The features queried and enabled. Dynamic rendering, synchronization2 and maintenance4 are
// core in Vulkan 1.3 and the KHR extensions of the same names on a 1.2 device (docs/gfx.md,
// "Vulkan 1.2 + extensions"): their own feature structures (valid on both, unlike
// VkPhysicalDeviceVulkan13Features on a 1.2 device) carry them.
struct FeatureChain {
    VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    VkPhysicalDeviceVulkan11Features f11{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_FEATURES};
    VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    VkPhysicalDeviceDynamicRenderingFeatures rendering{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DYNAMIC_RENDERING_FEATURES};
    VkPhysicalDeviceSynchronization2Features sync2{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SYNCHRONIZATION_2_FEATURES};
    VkPhysicalDeviceMaintenance4Features maintenance4{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_4_FEATURES};
    FeatureChain() { link(); }
    FeatureChain(const FeatureChain& other)
        : f2(other.f2), f11(other.f11), f12(other.f12), rendering(other.rendering),
          sync2(other.sync2), maintenance4(other.maintenance4) {
        link();
    }
    void link() {
        f2.pNext = &f11;
        f11.pNext = &f12;
        f12.pNext = &rendering;
        rendering.pNext = &sync2;
        sync2.pNext = &maintenance4;
        maintenance4.pNext = nullptr;
    }
};

// What a device below Vulkan 1.3 must offer as extensions instead: the three parts of 1.3 the
// renderer uses (the entry points of the first two are aliased in useKhrEntryPoints;
// maintenance4 is for its relaxed shader interface matching: a fullscreen vertex shader's output
// that a fragment shader does not read, which the validation layer flags without it).
constexpr const char* kKhrFor13[] = {VK_KHR_DYNAMIC_RENDERING_EXTENSION_NAME,
                                     VK_KHR_SYNCHRONIZATION_2_EXTENSION_NAME,
                                     VK_KHR_MAINTENANCE_4_EXTENSION_NAME};

// Why a device below 1.3 cannot stand in for it ("" when it can: 1.2 with both extensions).
std::string below13(VkPhysicalDevice device, uint32_t apiVersion) {
    const std::string version = fmt::format("Vulkan {}.{}", VK_API_VERSION_MAJOR(apiVersion),
                                            VK_API_VERSION_MINOR(apiVersion));
    if (apiVersion < VK_API_VERSION_1_2) return version + " (1.3, or 1.2 with extensions, needed)";
    for (const char* e : kKhrFor13)
        if (!hasDeviceExtension(device, e)) return fmt::format("{} without {}", version, e);
    return "";
}

// On a 1.2 device the core 1.3 names volk loaded are null: they take the KHR extensions' entry
// points, which have the same signatures and semantics (the extensions were promoted unchanged),
// so the renderer calls vkCmdBeginRendering, vkCmdPipelineBarrier2, ... either way.
void useKhrEntryPoints() {
    vkCmdBeginRendering = vkCmdBeginRenderingKHR;
    vkCmdEndRendering = vkCmdEndRenderingKHR;
    vkCmdPipelineBarrier2 = vkCmdPipelineBarrier2KHR;
    vkCmdWriteTimestamp2 = vkCmdWriteTimestamp2KHR;
    vkQueueSubmit2 = vkQueueSubmit2KHR;
    if (!vkCmdBeginRendering || !vkCmdEndRendering || !vkCmdPipelineBarrier2 ||
        !vkCmdWriteTimestamp2 || !vkQueueSubmit2)
        fail("gfx: the device offers VK_KHR_dynamic_rendering and VK_KHR_synchronization2 but "
             "not all of their entry points");
}

DeviceInfo describePhysicalDevice(VkPhysicalDevice device) {
    DeviceInfo info;
    info.physicalDevice = device;
    VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
    VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    props.pNext = &driver;
    vkGetPhysicalDeviceProperties2(device, &props);
    info.name = props.properties.deviceName;
    info.type = props.properties.deviceType;
    info.apiVersion = props.properties.apiVersion;
    info.driverVersion = props.properties.driverVersion;
    info.vendorId = props.properties.vendorID;
    info.deviceId = props.properties.deviceID;
    info.limits = props.properties.limits;
    info.driverName = driver.driverName;
    info.driverInfo = driver.driverInfo;

    VkPhysicalDeviceMemoryProperties memory{};
    vkGetPhysicalDeviceMemoryProperties(device, &memory);
    for (uint32_t i = 0; i < memory.memoryHeapCount; ++i)
        if (memory.memoryHeaps[i].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT)
            info.deviceLocalBytes += memory.memoryHeaps[i].size;

    uint32_t familyCount = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(device, &familyCount, nullptr);
    std::vector<VkQueueFamilyProperties> families(familyCount);
    vkGetPhysicalDeviceQueueFamilyProperties(device, &familyCount, families.data());
    for (uint32_t i = 0; i < familyCount; ++i) {
        VkQueueFlags need = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
        if ((families[i].queueFlags & need) == need && families[i].timestampValidBits > 0) {
            info.queueFamily = i;
            break;
        }
    }

    // Below 1.3 the feature structures may only be chained when the extensions are there.
    if (info.apiVersion < VK_API_VERSION_1_3) info.unsuitable = below13(device, info.apiVersion);
    FeatureChain features;
    if (info.unsuitable.empty()) {
        vkGetPhysicalDeviceFeatures2(device, &features.f2);
        if (!features.rendering.dynamicRendering)
            info.unsuitable = "no dynamicRendering";
        else if (!features.sync2.synchronization2)
            info.unsuitable = "no synchronization2";
        else if (!features.maintenance4.maintenance4)
            info.unsuitable = "no maintenance4";
        else if (!hasDeviceExtension(device, VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME))
            info.unsuitable = "no VK_KHR_push_descriptor";
        else if (info.queueFamily == ~0u)
            info.unsuitable = "no queue family with graphics, compute and timestamps";
    }
    info.suitable = info.unsuitable.empty();
    return info;
}

std::vector<DeviceInfo> enumerateDevices(VkInstance instance) {
    uint32_t count = 0;
    VK_CHECK(vkEnumeratePhysicalDevices(instance, &count, nullptr));
    std::vector<VkPhysicalDevice> devices(count);
    VK_CHECK(vkEnumeratePhysicalDevices(instance, &count, devices.data()));
    std::vector<DeviceInfo> infos;
    for (VkPhysicalDevice d : devices) infos.push_back(describePhysicalDevice(d));
    return infos;
}

int typeRank(VkPhysicalDeviceType type) {
    switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
        return 4;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
        return 3;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
        return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU:
        return 1;
    default:
        return 0;
    }
}

// Under AddressSanitizer only: the loader unloads the Vulkan drivers and layers in
// vkDestroyInstance, and LeakSanitizer, which reports at exit, cannot name a library that is no
// longer mapped ("<unknown module>"), so the suppressions for driver-internal leaks in
// tests/lsan.supp could never match them. One extra reference keeps each one mapped to the end.
void keepDriverLibrariesLoaded() {
#if defined(__SANITIZE_ADDRESS__)
    static std::set<std::string> pinned;
    std::vector<std::string> names;
    dl_iterate_phdr(
        [](dl_phdr_info* info, size_t, void* user) {
            std::string name = info->dlpi_name ? info->dlpi_name : "";
            if (name.find("libvulkan_") != std::string::npos ||
                name.find("libVkLayer_") != std::string::npos)
                static_cast<std::vector<std::string>*>(user)->push_back(name);
            return 0;
        },
        &names);
    for (const std::string& name : names)
        if (pinned.insert(name).second) dlopen(name.c_str(), RTLD_NOW | RTLD_NOLOAD);
#endif
}

VkInstance createInstance(bool validation, bool* debugUtils,
                          const VkDebugUtilsMessengerCreateInfoEXT* messengerInfo,
                          const std::vector<std::string>& extraExtensions = {},
                          bool synchronizationValidation = false) {
    loadVulkan();
    std::vector<const char*> layers;
    std::vector<const char*> extensions;
    for (const std::string& e : extraExtensions) extensions.push_back(e.c_str());
    // Debug utils come with validation, or when asked for (a RenderDoc capture: labels and names).
    const bool askedDebugUtils =
        std::any_of(extraExtensions.begin(), extraExtensions.end(),
                    [](const std::string& e) { return e == VK_EXT_DEBUG_UTILS_EXTENSION_NAME; });
    if (validation) {
        uint32_t count = 0;
        VK_CHECK(vkEnumerateInstanceLayerProperties(&count, nullptr));
        std::vector<VkLayerProperties> available(count);
        VK_CHECK(vkEnumerateInstanceLayerProperties(&count, available.data()));
        bool found = std::any_of(available.begin(), available.end(), [](const auto& l) {
            return std::strcmp(l.layerName, kValidationLayer) == 0;
        });
        if (!found)
            fail("gfx: validation was asked for but {} is not installed "
                 "(Debian: vulkan-validationlayers)",
                 kValidationLayer);
        layers.push_back(kValidationLayer);
        if (!askedDebugUtils) extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
        // The validation layer provides it; VkValidationFeaturesEXT below belongs to it.
        if (synchronizationValidation)
            extensions.push_back(VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);
    }
    if (debugUtils) *debugUtils = validation || askedDebugUtils;

    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "meridian";
    app.pEngineName = "meridian";
    app.apiVersion = VK_API_VERSION_1_3;
    VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    // Chaining the messenger's create info reports messages from vkCreate/DestroyInstance too.
    info.pNext = validation ? messengerInfo : nullptr;
    // Synchronization validation (the layer's hazard tracking across commands, command buffers
    // and submissions) is off in the layer by default; it is switched on per instance here.
    const VkValidationFeatureEnableEXT enables[] = {
        VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
    VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = enables;
    if (validation && synchronizationValidation) {
        features.pNext = info.pNext;
        info.pNext = &features;
    }
    info.pApplicationInfo = &app;
    info.enabledLayerCount = uint32_t(layers.size());
    info.ppEnabledLayerNames = layers.data();
    info.enabledExtensionCount = uint32_t(extensions.size());
    info.ppEnabledExtensionNames = extensions.data();
    VkInstance instance = VK_NULL_HANDLE;
    VK_CHECK(vkCreateInstance(&info, nullptr, &instance));
    volkLoadInstanceOnly(instance);
    keepDriverLibrariesLoaded();
    return instance;
}

VKAPI_ATTR VkBool32 VKAPI_CALL debugCallback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                             VkDebugUtilsMessageTypeFlagsEXT,
                                             const VkDebugUtilsMessengerCallbackDataEXT* data,
                                             void* user) {
    auto* log = static_cast<ValidationLog*>(user);
    bool error = severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    bool warning = severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT;
    if (!error && !warning) return VK_FALSE;
    (error ? log->errors : log->warnings)++;
    std::string message = fmt::format("{}: {}", error ? "error" : "warning",
                                      data && data->pMessage ? data->pMessage : "(no message)");
    logWarn("vulkan validation {}", message);
    std::lock_guard<std::mutex> lock(log->mutex);
    if (log->messages.size() < 100) log->messages.push_back(std::move(message));
    return VK_FALSE; // never abort the call: the test that counts messages fails instead
}

std::string forcedDevice(const ContextDesc& desc) {
    if (!desc.device.empty()) return desc.device;
    const char* env = std::getenv("MERIDIAN_DEVICE");
    return env ? env : "";
}

// Required features, then what a deferred renderer uses where the device has it (lavapipe has
// all of these; docs/design.md, "Dependencies").
FeatureChain featuresToEnable(VkPhysicalDevice device) {
    FeatureChain supported;
    vkGetPhysicalDeviceFeatures2(device, &supported.f2);
    FeatureChain enable;
    enable.rendering.dynamicRendering = VK_TRUE;
    enable.sync2.synchronization2 = VK_TRUE;
    enable.maintenance4.maintenance4 = VK_TRUE;
    const VkPhysicalDeviceFeatures& s = supported.f2.features;
    VkPhysicalDeviceFeatures& e = enable.f2.features;
    e.geometryShader = s.geometryShader;
    e.imageCubeArray = s.imageCubeArray;
    e.independentBlend = s.independentBlend;
    e.depthClamp = s.depthClamp;
    e.depthBiasClamp = s.depthBiasClamp;
    e.fillModeNonSolid = s.fillModeNonSolid;
    e.largePoints = s.largePoints;
    e.samplerAnisotropy = s.samplerAnisotropy;
    e.multiDrawIndirect = s.multiDrawIndirect;
    e.drawIndirectFirstInstance = s.drawIndirectFirstInstance;
    e.fragmentStoresAndAtomics = s.fragmentStoresAndAtomics;
    e.vertexPipelineStoresAndAtomics = s.vertexPipelineStoresAndAtomics;
    e.shaderStorageImageWriteWithoutFormat = s.shaderStorageImageWriteWithoutFormat;
    e.shaderStorageImageReadWithoutFormat = s.shaderStorageImageReadWithoutFormat;
    e.shaderImageGatherExtended = s.shaderImageGatherExtended;
    e.shaderClipDistance = s.shaderClipDistance;
    e.shaderInt16 = s.shaderInt16;
    e.shaderInt64 = s.shaderInt64;
    e.textureCompressionBC = s.textureCompressionBC;
    enable.f11.shaderDrawParameters = supported.f11.shaderDrawParameters;
    enable.f11.storageBuffer16BitAccess = supported.f11.storageBuffer16BitAccess;
    enable.f12.scalarBlockLayout = supported.f12.scalarBlockLayout;
    enable.f12.hostQueryReset = supported.f12.hostQueryReset;
    enable.f12.timelineSemaphore = supported.f12.timelineSemaphore;
    enable.f12.shaderFloat16 = supported.f12.shaderFloat16;
    enable.f12.shaderInt8 = supported.f12.shaderInt8;
    enable.f12.storageBuffer8BitAccess = supported.f12.storageBuffer8BitAccess;
    enable.f12.samplerFilterMinmax = supported.f12.samplerFilterMinmax;
    enable.f12.drawIndirectCount = supported.f12.drawIndirectCount;
    enable.f12.separateDepthStencilLayouts = supported.f12.separateDepthStencilLayouts;
    enable.f12.uniformBufferStandardLayout = supported.f12.uniformBufferStandardLayout;

    return enable;
}

} // namespace

const char* deviceTypeName(VkPhysicalDeviceType type) {
    switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
        return "discrete";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
        return "integrated";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
        return "virtual";
    case VK_PHYSICAL_DEVICE_TYPE_CPU:
        return "cpu";
    default:
        return "other";
    }
}

std::string describeDevice(const DeviceInfo& info) {
    return fmt::format("{} ({}; {} {}; Vulkan {}.{}.{})", info.name, deviceTypeName(info.type),
                       info.driverName, info.driverInfo, VK_API_VERSION_MAJOR(info.apiVersion),
                       VK_API_VERSION_MINOR(info.apiVersion),
                       VK_API_VERSION_PATCH(info.apiVersion));
}

DeviceInfo chooseDevice(const std::vector<DeviceInfo>& devices, const ContextDesc& desc) {
    std::string names;
    for (const DeviceInfo& d : devices)
        names += fmt::format("{}'{}'{}", names.empty() ? "" : ", ", d.name,
                             d.suitable ? "" : " (" + d.unsuitable + ")");
    if (devices.empty()) fail("gfx: Vulkan reports no physical devices");

    std::string forced = forcedDevice(desc);
    if (!forced.empty()) {
        for (const DeviceInfo& d : devices) {
            if (lower(d.name).find(lower(forced)) == std::string::npos) continue;
            if (!d.suitable)
                fail("gfx: device '{}' (MERIDIAN_DEVICE={}) is not suitable: {}", d.name, forced,
                     d.unsuitable);
            return d;
        }
        fail("gfx: no device name contains '{}' (MERIDIAN_DEVICE); devices: {}", forced, names);
    }
    const DeviceInfo* best = nullptr;
    for (const DeviceInfo& d : devices) {
        if (!d.suitable) continue;
        if (!best || typeRank(d.type) > typeRank(best->type) ||
            (typeRank(d.type) == typeRank(best->type) &&
             d.deviceLocalBytes > best->deviceLocalBytes))
            best = &d;
    }
    if (!best) fail("gfx: no suitable Vulkan device; devices: {}", names);
    return *best;
}

std::vector<DeviceInfo> listDevices() {
    VkInstance instance = createInstance(false, nullptr, nullptr);
    std::vector<DeviceInfo> devices;
    try {
        devices = enumerateDevices(instance);
    } catch (...) {
        vkDestroyInstance(instance, nullptr);
        throw;
    }
    vkDestroyInstance(instance, nullptr);
    for (DeviceInfo& d : devices) d.physicalDevice = VK_NULL_HANDLE; // dangling once destroyed
    return devices;
}

std::string describeDefaultDevice() {
    try {
        return describeDevice(chooseDevice(listDevices()));
    } catch (const std::exception& e) {
        return fmt::format("no Vulkan device: {}", e.what());
    }
}

void setDebugName(const Context& ctx, VkObjectType type, uint64_t handle, const char* name) {
    if (!ctx.debugUtils || !name || !handle) return;
    VkDebugUtilsObjectNameInfoEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_OBJECT_NAME_INFO_EXT};
    info.objectType = type;
    info.objectHandle = handle;
    info.pObjectName = name;
    VK_CHECK(vkSetDebugUtilsObjectNameEXT(ctx.device, &info));
}

ContextPtr createContext(const ContextDesc& desc) {
    ContextPtr ctx(new Context);
    VkDebugUtilsMessengerCreateInfoEXT messengerInfo{
        VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    if (desc.validation) {
        ctx->validation = std::make_unique<ValidationLog>();
        messengerInfo.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                                        VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
        messengerInfo.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                                    VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                                    VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
        messengerInfo.pfnUserCallback = debugCallback;
        messengerInfo.pUserData = ctx->validation.get();
    }
    ctx->instance = createInstance(desc.validation, &ctx->debugUtils, &messengerInfo,
                                   desc.instanceExtensions, desc.synchronizationValidation);
    if (desc.validation)
        VK_CHECK(vkCreateDebugUtilsMessengerEXT(ctx->instance, &messengerInfo, nullptr,
                                                &ctx->messenger));

    std::vector<DeviceInfo> devices = enumerateDevices(ctx->instance);
    const bool present = bool(desc.createSurface);
    if (present) {
        ctx->surface = desc.createSurface(ctx->instance);
        if (!ctx->surface) fail("gfx: the window system gave no Vulkan surface");
        // Presenting narrows the choice: the swapchain extension, and the queue family that
        // renders must also present (one queue does everything, context.h).
        for (DeviceInfo& d : devices) {
            if (!d.suitable) continue;
            VkBool32 supported = VK_FALSE;
            if (!hasDeviceExtension(d.physicalDevice, VK_KHR_SWAPCHAIN_EXTENSION_NAME))
                d.unsuitable = "no VK_KHR_swapchain";
            else if (vkGetPhysicalDeviceSurfaceSupportKHR(d.physicalDevice, d.queueFamily,
                                                          ctx->surface, &supported) != VK_SUCCESS ||
                     !supported)
                d.unsuitable = "its queue family cannot present to the window";
            d.suitable = d.unsuitable.empty();
        }
    }
    ctx->info = chooseDevice(devices, desc);
    ctx->physicalDevice = ctx->info.physicalDevice;
    ctx->queueFamily = ctx->info.queueFamily;
    vkGetPhysicalDeviceProperties(ctx->physicalDevice, &ctx->properties);
    ctx->timestampPeriodNs = ctx->properties.limits.timestampPeriod;

    const FeatureChain enable = featuresToEnable(ctx->physicalDevice);
    ctx->features = enable.f2.features;

    float priority = 1.0f;
    VkDeviceQueueCreateInfo queueInfo{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    queueInfo.queueFamilyIndex = ctx->queueFamily;
    queueInfo.queueCount = 1;
    queueInfo.pQueuePriorities = &priority;
    // A 1.2 device also enables the KHR extensions of the 1.3 parts the renderer uses.
    const bool khr13 = ctx->info.apiVersion < VK_API_VERSION_1_3;
    std::vector<const char*> extensions = {VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME};
    if (present) extensions.push_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);
    if (khr13) extensions.insert(extensions.end(), std::begin(kKhrFor13), std::end(kKhrFor13));
    VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    info.pNext = &enable.f2;
    info.queueCreateInfoCount = 1;
    info.pQueueCreateInfos = &queueInfo;
    info.enabledExtensionCount = uint32_t(extensions.size());
    info.ppEnabledExtensionNames = extensions.data();
    VK_CHECK(vkCreateDevice(ctx->physicalDevice, &info, nullptr, &ctx->device));
    volkLoadDevice(ctx->device);
    if (khr13) {
        useKhrEntryPoints();
        logInfo("gfx: {} offers Vulkan {}.{}: using VK_KHR_dynamic_rendering, "
                "VK_KHR_synchronization2 and VK_KHR_maintenance4 in place of 1.3",
                ctx->info.name, VK_API_VERSION_MAJOR(ctx->info.apiVersion),
                VK_API_VERSION_MINOR(ctx->info.apiVersion));
    }
    vkGetDeviceQueue(ctx->device, ctx->queueFamily, 0, &ctx->queue);

    VkCommandPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    poolInfo.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
    poolInfo.queueFamilyIndex = ctx->queueFamily;
    VK_CHECK(vkCreateCommandPool(ctx->device, &poolInfo, nullptr, &ctx->commandPool));
    initAllocator(ctx->allocator, ctx->device, ctx->physicalDevice);
    logDebug("gfx: using {}", describeDevice(ctx->info));
    return ctx;
}

void destroyContext(Context& ctx) {
    if (ctx.device) {
        vkDeviceWaitIdle(ctx.device);
        destroyAllocator(ctx.allocator);
        if (ctx.commandPool) vkDestroyCommandPool(ctx.device, ctx.commandPool, nullptr);
        vkDestroyDevice(ctx.device, nullptr);
        ctx.device = VK_NULL_HANDLE;
        ctx.commandPool = VK_NULL_HANDLE;
    }
    if (ctx.surface) {
        vkDestroySurfaceKHR(ctx.instance, ctx.surface, nullptr);
        ctx.surface = VK_NULL_HANDLE;
    }
    if (ctx.messenger) {
        vkDestroyDebugUtilsMessengerEXT(ctx.instance, ctx.messenger, nullptr);
        ctx.messenger = VK_NULL_HANDLE;
    }
    if (ctx.instance) {
        vkDestroyInstance(ctx.instance, nullptr);
        ctx.instance = VK_NULL_HANDLE;
    }
}

void ContextDeleter::operator()(Context* ctx) const {
    if (!ctx) return;
    destroyContext(*ctx);
    delete ctx;
}

uint32_t validationMessageCount(const Context& ctx) {
    if (!ctx.validation) return 0;
    return ctx.validation->errors + ctx.validation->warnings;
}

std::vector<std::string> validationMessages(const Context& ctx) {
    if (!ctx.validation) return {};
    std::lock_guard<std::mutex> lock(ctx.validation->mutex);
    return ctx.validation->messages;
}

} // namespace meridian::gfx
