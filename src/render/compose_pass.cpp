#include "render/compose_pass.h"

namespace meridian::render {

ComposePass createComposePass(gfx::Context& ctx) {
    ComposePass pass;
    pass.vs = gfx::loadShader(ctx, "fullscreen.vert");
    pass.fs = gfx::loadShader(ctx, "compose.frag");
    pass.pipeline = gfx::createGraphicsPipeline(
        ctx, {.shaders = {&pass.vs, &pass.fs}, .colorFormats = {kLayerFormat}, .name = "compose"});
    return pass;
}

void resize(gfx::Context& ctx, ComposePass& pass, VkExtent2D extent) {
    if (pass.extent.width == extent.width && pass.extent.height == extent.height &&
        pass.combined.image)
        return;
    gfx::destroyImage(ctx, pass.combined);
    pass.combined = gfx::createImage(
        ctx, {.format = kLayerFormat,
              .width = extent.width,
              .height = extent.height,
              .usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
              .name = "combined"});
    pass.extent = extent;
}

void record(VkCommandBuffer cmd, ComposePass& pass, const GBufferPass& gbuffer,
            const LightingPass& lighting) {
    using namespace gfx;
    pipelineBarrier(cmd, imageBarrier(pass.combined, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                                      VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED,
                                      VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                                      VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                                      VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL));
    beginRendering(cmd, pass.extent, {ColorTarget{.view = pass.combined.view}});
    bindPipeline(cmd, pass.pipeline);
    pushBindings(cmd, pass.pipeline,
                 Bindings()
                     .sampled(0, lighting.direct.view, lighting.pointSampler)
                     .sampled(1, lighting.sky.view, lighting.pointSampler)
                     .sampled(2, lighting.indirect.view, lighting.pointSampler)
                     .sampled(3, gbuffer.position.view, lighting.pointSampler)
                     .buffer(4, lighting.lightingUbo));
    vkCmdDraw(cmd, 3, 1, 0, 0);
    endRendering(cmd);
    pipelineBarrier(
        cmd, imageBarrier(
                 pass.combined, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                 VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                 VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
                 VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL));
}

void destroy(gfx::Context& ctx, ComposePass& pass) {
    gfx::destroyImage(ctx, pass.combined);
    gfx::destroyPipeline(ctx, pass.pipeline);
    gfx::destroyShader(ctx, pass.vs);
    gfx::destroyShader(ctx, pass.fs);
    pass = {};
}

} // namespace meridian::render
