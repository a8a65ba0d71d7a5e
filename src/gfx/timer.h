// GPU timestamps: named scopes per pass, read back as milliseconds.
//
//   GpuTimer timer = createGpuTimer(ctx);
//   timerReset(cmd, timer);                  // first thing in the command buffer
//   timerBegin(cmd, timer, "gbuffer"); ...; timerEnd(cmd, timer);
//   ... submit, wait ...
//   for (auto& [name, ms] : timerResults(ctx, timer)) ...
//
// A scope's time runs from when all earlier commands have finished to when all commands inside
// it have finished (both timestamps are written at ALL_COMMANDS), so scopes in one command buffer
// add up to its time. Scopes do not nest.
#pragma once

#include "gfx/context.h"

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace meridian::gfx {

struct GpuTimer {
    VkQueryPool pool = VK_NULL_HANDLE;
    uint32_t capacity = 0; // scopes
    std::vector<std::string> names;
    bool open = false;
    uint64_t validMask = ~0ull; // from the queue family's timestampValidBits
    // Each scope is also a VK_EXT_debug_utils label of the same name (when the context enabled
    // the extension: validation, or a RenderDoc capture), so a capture reads pass by pass.
    bool labels = false;
};

GpuTimer createGpuTimer(Context& ctx, uint32_t maxScopes = 64);
void destroyGpuTimer(Context& ctx, GpuTimer& timer);
// Forgets the previous scopes and resets the queries (vkCmdResetQueryPool; outside rendering).
void timerReset(VkCommandBuffer cmd, GpuTimer& timer);
// Throws meridian::Error when a scope is already open or all maxScopes are used.
void timerBegin(VkCommandBuffer cmd, GpuTimer& timer, std::string_view name);
void timerEnd(VkCommandBuffer cmd, GpuTimer& timer);
// (name, milliseconds) per scope in recording order; waits for the results, so call it after the
// submission has finished (or is about to).
std::vector<std::pair<std::string, double>> timerResults(Context& ctx, const GpuTimer& timer);

} // namespace meridian::gfx
