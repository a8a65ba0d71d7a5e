// The colour targets of the raster passes (G-buffer, lighting, compose, tone map): images that a
// pass draws into and later passes sample, and the two barriers around the draw. One place for
// the usage flags and the stage / access / layout pairs, so that every pass hands its targets on
// the same way (the synchronization2 rules: docs/gfx.md, "Barriers").
#pragma once

#include "gfx/gfx.h"

namespace meridian::render {

// A colour image of `extent` that a pass renders into and later passes sample.
inline gfx::Image createColorTarget(gfx::Context& ctx, VkFormat format, VkExtent2D extent,
                                    const char* name) {
    return gfx::createImage(
        ctx, {.format = format,
              .width = extent.width,
              .height = extent.height,
              .usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
              .name = name});
}

// Before the draw: the previous contents are discarded (UNDEFINED) and the image becomes a colour
// attachment. The wait is on the fragment shaders that sampled it in the previous frame.
inline VkImageMemoryBarrier2 beginColorTarget(const gfx::Image& image) {
    return gfx::imageBarrier(
        image, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED,
        VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
        VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
}

// After the draw: the attachment writes become visible to fragment-shader sampling.
inline VkImageMemoryBarrier2 colorTargetToSampled(const gfx::Image& image) {
    return gfx::imageBarrier(
        image, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
        VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
        VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
        VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
}

} // namespace meridian::render
