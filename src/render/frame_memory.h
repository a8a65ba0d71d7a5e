// The memory a frame's size-dependent resources take, computed from the settings alone, before
// any of them is created: `render` and `view` refuse a resolution, a froxel volume or a shadow
// map size whose estimate is over the memory budget (docs/renderer.md "Memory budget"). Each term
// counts the bytes of the images and buffers the passes create at that size (their formats:
// gbuffer.h, lighting_pass.h, ssao_pass.h, ssr_pass.h, fog_pass.cpp, rain_pass.cpp); the render
// test FrameMemory.EstimateCoversWhatTheAllocatorHandsOut checks them against the device memory
// the allocator hands out (the driver's own sizes and alignments).
#pragma once

#include "gfx/vulkan.h"
#include "render/frame.h"

#include <string>

namespace meridian::render {

struct FrameMemoryEstimate {
    double targets = 0.0;  // per-pixel images and lists (G-buffer, layers, SSAO, SSR, rain, ...)
    double readback = 0.0; // the final image read back to the host, and its CPU copy
    double froxels = 0.0;  // the fog's four froxel volumes
    double shadows = 0.0;  // the cascades' shadow maps
    double total() const { return targets + readback + froxels + shadows; }
};

FrameMemoryEstimate estimateFrameMemory(const FrameSettings& settings, VkExtent2D extent);

// Throws meridian::Error "WHAT: refused: ..." naming the estimate, each term, the options that
// set them and the limit when the estimate is over `limitBytes`.
void checkFrameMemory(const FrameSettings& settings, VkExtent2D extent, double limitBytes,
                      const std::string& what);

} // namespace meridian::render
