// Tone-map pass (shaders/tonemap.frag.glsl, operator in shaders/shared/tonemap.h): exposure and
// the fitted ACES curve into an 8-bit sRGB image, the frame's final output.
#pragma once

#include "render/compose_pass.h"

namespace meridian::render {

struct ToneMapPass {
    gfx::Shader vs, fs;
    gfx::Pipeline pipeline;
    gfx::Image final; // R8G8B8A8_SRGB (the hardware applies the sRGB curve on store)
    VkSampler pointSampler = VK_NULL_HANDLE;
    VkExtent2D extent{0, 0};
};

ToneMapPass createToneMapPass(gfx::Context& ctx);
void resize(gfx::Context& ctx, ToneMapPass& pass, VkExtent2D extent);
// Writes `final` (its readers, the read-back and the viewer's blit, declare their use).
// Timer scope "tonemap".
void record(VkCommandBuffer cmd, ToneMapPass& pass, const ComposePass& compose, float exposure,
            gfx::GpuTimer* timer = nullptr);
void destroy(gfx::Context& ctx, ToneMapPass& pass);

} // namespace meridian::render
