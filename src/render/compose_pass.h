// Compose pass (shaders/compose.frag.glsl): combined HDR radiance = direct + sky + indirect where
// there is geometry, the sky's radiance elsewhere.
#pragma once

#include "render/gbuffer.h"
#include "render/lighting_pass.h"

namespace meridian::render {

struct ComposePass {
    gfx::Shader vs, fs;
    gfx::Pipeline pipeline;
    gfx::Image combined; // RGBA16F linear radiance
    VkExtent2D extent{0, 0};
};

ComposePass createComposePass(gfx::Context& ctx);
void resize(gfx::Context& ctx, ComposePass& pass, VkExtent2D extent);
// Reads the lighting pass's layers and its constants buffer; leaves `combined` in
// SHADER_READ_ONLY_OPTIMAL.
void record(VkCommandBuffer cmd, ComposePass& pass, const GBufferPass& gbuffer,
            const LightingPass& lighting);
void destroy(gfx::Context& ctx, ComposePass& pass);

} // namespace meridian::render
