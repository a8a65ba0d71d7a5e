// The colour targets of the raster passes (G-buffer, lighting, compose, tone map): images that a
// pass draws into and later passes sample. One place for the usage flags. The barriers around
// them come from each image's record (gfx/sync.h): the pass that draws declares
// gfx::colorAttachment().discarding(), each reader declares its own read (docs/gfx.md,
// "Synchronization").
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

} // namespace meridian::render
