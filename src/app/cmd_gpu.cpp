// `meridian gpu`: the Vulkan device Meridian would use, and every device it can see.
#include "app/command.h"
#include "gfx/context.h"

#include <fmt/format.h>

#include <memory>

namespace meridian::app {
namespace {

struct GpuOptions {
    bool validation = false;
};

std::string version(uint32_t v) {
    return fmt::format("{}.{}.{}", VK_API_VERSION_MAJOR(v), VK_API_VERSION_MINOR(v),
                       VK_API_VERSION_PATCH(v));
}

int runGpu(const GpuOptions& opts) {
    std::vector<gfx::DeviceInfo> devices = gfx::listDevices();
    // Creating the context proves the device works (features, queue), not only that it exists.
    gfx::ContextPtr ctx = gfx::createContext({.validation = opts.validation});
    const gfx::DeviceInfo& d = ctx->info;
    const VkPhysicalDeviceLimits& l = d.limits;
    fmt::print("device: {}\n", d.name);
    fmt::print("  type: {}\n", gfx::deviceTypeName(d.type));
    fmt::print("  driver: {} ({})\n", d.driverName, d.driverInfo);
    fmt::print("  api version: {}\n", version(d.apiVersion));
    fmt::print("  vendor/device id: {:#06x}/{:#06x}\n", d.vendorId, d.deviceId);
    fmt::print("  device-local memory: {} MiB\n", d.deviceLocalBytes >> 20);
    fmt::print("  max image 2D/3D/cube: {}/{}/{}, array layers: {}\n", l.maxImageDimension2D,
               l.maxImageDimension3D, l.maxImageDimensionCube, l.maxImageArrayLayers);
    fmt::print("  max storage buffer range: {} MiB, push constants: {} bytes\n",
               l.maxStorageBufferRange >> 20, l.maxPushConstantsSize);
    fmt::print("  max compute work group: {}x{}x{} ({} invocations), shared memory {} KiB\n",
               l.maxComputeWorkGroupSize[0], l.maxComputeWorkGroupSize[1],
               l.maxComputeWorkGroupSize[2], l.maxComputeWorkGroupInvocations,
               l.maxComputeSharedMemorySize >> 10);
    fmt::print("  timestamp period: {} ns\n", l.timestampPeriod);
    fmt::print("  geometry shaders: {}, sampler anisotropy: {}\n",
               ctx->features.geometryShader ? "yes" : "no",
               ctx->features.samplerAnisotropy ? "yes" : "no");
    if (opts.validation)
        fmt::print("  validation messages: {}\n", gfx::validationMessageCount(*ctx));
    fmt::print("all devices ({}):\n", devices.size());
    for (const gfx::DeviceInfo& dev : devices)
        fmt::print("  {}{}{}\n", dev.name == d.name ? "* " : "  ", gfx::describeDevice(dev),
                   dev.suitable ? "" : " -- unsuitable: " + dev.unsuitable);
    return 0;
}

} // namespace

MERIDIAN_COMMAND(gpu, "Show the Vulkan device in use (MERIDIAN_DEVICE forces one) and all others",
                 [](CLI::App& cmd) {
                     auto opts = std::make_shared<GpuOptions>();
                     cmd.add_flag("--validation", opts->validation,
                                  "Create the device with the Khronos validation layer");
                     return [opts] { return runGpu(*opts); };
                 });

} // namespace meridian::app
