// Timestamp queries (timer.h).
#include "gfx/timer.h"

#include "core/error.h"

namespace meridian::gfx {

GpuTimer createGpuTimer(Context& ctx, uint32_t maxScopes) {
    if (maxScopes == 0) fail("createGpuTimer: maxScopes is 0");
    GpuTimer timer;
    timer.capacity = maxScopes;
    timer.labels = ctx.debugUtils;
    VkQueryPoolCreateInfo info{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    info.queryType = VK_QUERY_TYPE_TIMESTAMP;
    info.queryCount = maxScopes * 2;
    VK_CHECK(vkCreateQueryPool(ctx.device, &info, nullptr, &timer.pool));

    uint32_t familyCount = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(ctx.physicalDevice, &familyCount, nullptr);
    std::vector<VkQueueFamilyProperties> families(familyCount);
    vkGetPhysicalDeviceQueueFamilyProperties(ctx.physicalDevice, &familyCount, families.data());
    uint32_t bits = families[ctx.queueFamily].timestampValidBits;
    timer.validMask = bits >= 64 ? ~0ull : ((1ull << bits) - 1);
    return timer;
}

void destroyGpuTimer(Context& ctx, GpuTimer& timer) {
    if (timer.pool) vkDestroyQueryPool(ctx.device, timer.pool, nullptr);
    timer = {};
}

void timerReset(VkCommandBuffer cmd, GpuTimer& timer) {
    vkCmdResetQueryPool(cmd, timer.pool, 0, timer.capacity * 2);
    timer.names.clear();
    timer.open = false;
}

void timerBegin(VkCommandBuffer cmd, GpuTimer& timer, std::string_view name) {
    if (timer.open)
        fail("timerBegin({}): scope '{}' is still open (scopes do not nest)", name,
             timer.names.back());
    if (timer.names.size() >= timer.capacity)
        fail("timerBegin({}): all {} scopes are used; reset the timer each frame", name,
             timer.capacity);
    uint32_t index = uint32_t(timer.names.size());
    timer.names.emplace_back(name);
    timer.open = true;
    vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, timer.pool, index * 2);
    if (timer.labels) {
        VkDebugUtilsLabelEXT label{VK_STRUCTURE_TYPE_DEBUG_UTILS_LABEL_EXT};
        label.pLabelName = timer.names.back().c_str();
        vkCmdBeginDebugUtilsLabelEXT(cmd, &label);
    }
}

void timerEnd(VkCommandBuffer cmd, GpuTimer& timer) {
    if (!timer.open) fail("timerEnd: no scope is open");
    uint32_t index = uint32_t(timer.names.size() - 1);
    timer.open = false;
    vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, timer.pool, index * 2 + 1);
    if (timer.labels) vkCmdEndDebugUtilsLabelEXT(cmd);
}

std::vector<std::pair<std::string, double>> timerResults(Context& ctx, const GpuTimer& timer) {
    std::vector<std::pair<std::string, double>> results;
    if (timer.open) fail("timerResults: scope '{}' was never ended", timer.names.back());
    if (timer.names.empty()) return results;
    std::vector<uint64_t> stamps(timer.names.size() * 2);
    VK_CHECK(vkGetQueryPoolResults(
        ctx.device, timer.pool, 0, uint32_t(stamps.size()), stamps.size() * sizeof(uint64_t),
        stamps.data(), sizeof(uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    for (size_t i = 0; i < timer.names.size(); ++i) {
        // Differences modulo the valid bits survive one wrap of the counter.
        uint64_t ticks = (stamps[2 * i + 1] - stamps[2 * i]) & timer.validMask;
        results.emplace_back(timer.names[i], double(ticks) * ctx.timestampPeriodNs * 1e-6);
    }
    return results;
}

} // namespace meridian::gfx
