#include "render/compose_pass.h"

namespace meridian::render {

ComposePass createComposePass(gfx::Context& ctx) {
    ComposePass pass;
    pass.vs = gfx::loadShader(ctx, "fullscreen.vert");
    pass.fs = gfx::loadShader(ctx, "compose.frag");
    pass.pipeline = gfx::createGraphicsPipeline(
        ctx, {.shaders = {&pass.vs, &pass.fs},
              .colorFormats = {kLayerFormat, kLayerFormat, kLayerFormat},
              .name = "compose"});
    return pass;
}

void resize(gfx::Context& ctx, ComposePass& pass, VkExtent2D extent) {
    if (pass.extent.width == extent.width && pass.extent.height == extent.height &&
        pass.combined.image)
        return;
    gfx::destroyImage(ctx, pass.combined);
    gfx::destroyImage(ctx, pass.lit);
    gfx::destroyImage(ctx, pass.fog);
    pass.fog = gfx::createImage(
        ctx, {.format = kLayerFormat,
              .width = extent.width,
              .height = extent.height,
              .usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
              .name = "compose fog texel"});
    pass.lit = gfx::createImage(
        ctx, {.format = kLayerFormat,
              .width = extent.width,
              .height = extent.height,
              .usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
              .name = "combined ssao"});
    pass.combined = gfx::createImage(
        ctx, {.format = kLayerFormat,
              .width = extent.width,
              .height = extent.height,
              .usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
              .name = "combined"});
    pass.extent = extent;
}

void record(VkCommandBuffer cmd, ComposePass& pass, const GBufferPass& gbuffer,
            const LightingPass& lighting, const gfx::Image& ssao, const gfx::Image& ssr,
            const FogPass& fog, const gfx::Image& rain) {
    using namespace gfx;
    const auto toTarget = [](const Image& img) {
        return imageBarrier(img, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_NONE,
                            VK_IMAGE_LAYOUT_UNDEFINED,
                            VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                            VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                            VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
    };
    pipelineBarrier(cmd, {toTarget(pass.combined), toTarget(pass.lit), toTarget(pass.fog)});
    beginRendering(cmd, pass.extent,
                   {ColorTarget{.view = pass.combined.view}, ColorTarget{.view = pass.lit.view},
                    ColorTarget{.view = pass.fog.view}});
    bindPipeline(cmd, pass.pipeline);
    pushBindings(cmd, pass.pipeline,
                 Bindings()
                     .sampled(0, lighting.direct.view, lighting.pointSampler)
                     .sampled(1, lighting.sky.view, lighting.pointSampler)
                     .sampled(2, lighting.indirect.view, lighting.pointSampler)
                     .sampled(3, gbuffer.position.view, lighting.pointSampler)
                     .buffer(4, lighting.lightingUbo)
                     .sampled(5, ssao.view, lighting.pointSampler)
                     .sampled(6, ssr.view, lighting.pointSampler)
                     .sampled(7, fog.integrated.view, fog.linearSampler)
                     .buffer(8, fog.constantsUbo)
                     .sampled(9, rain.view, lighting.pointSampler));
    vkCmdDraw(cmd, 3, 1, 0, 0);
    endRendering(cmd);
    const auto toRead = [](const Image& img) {
        return imageBarrier(
            img, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
            VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
            VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
            VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    };
    pipelineBarrier(cmd, {toRead(pass.combined), toRead(pass.lit), toRead(pass.fog)});
}

void destroy(gfx::Context& ctx, ComposePass& pass) {
    gfx::destroyImage(ctx, pass.combined);
    gfx::destroyImage(ctx, pass.lit);
    gfx::destroyImage(ctx, pass.fog);
    gfx::destroyPipeline(ctx, pass.pipeline);
    gfx::destroyShader(ctx, pass.vs);
    gfx::destroyShader(ctx, pass.fs);
    pass = {};
}

} // namespace meridian::render
