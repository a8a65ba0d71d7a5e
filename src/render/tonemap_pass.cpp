#include "render/tonemap_pass.h"

#include "shaders/shared/frame.h"

namespace meridian::render {

ToneMapPass createToneMapPass(gfx::Context& ctx) {
    ToneMapPass pass;
    pass.vs = gfx::loadShader(ctx, "fullscreen.vert");
    pass.fs = gfx::loadShader(ctx, "tonemap.frag");
    pass.pipeline = gfx::createGraphicsPipeline(ctx, {.shaders = {&pass.vs, &pass.fs},
                                                      .colorFormats = {VK_FORMAT_R8G8B8A8_SRGB},
                                                      .name = "tonemap"});
    pass.pointSampler = gfx::createSampler(ctx, {.filter = VK_FILTER_NEAREST,
                                                 .mipmap = VK_SAMPLER_MIPMAP_MODE_NEAREST,
                                                 .maxLod = 0.0f,
                                                 .name = "tonemap point"});
    return pass;
}

void resize(gfx::Context& ctx, ToneMapPass& pass, VkExtent2D extent) {
    if (pass.extent.width == extent.width && pass.extent.height == extent.height &&
        pass.final.image)
        return;
    gfx::destroyImage(ctx, pass.final);
    pass.final = gfx::createImage(
        ctx, {.format = VK_FORMAT_R8G8B8A8_SRGB,
              .width = extent.width,
              .height = extent.height,
              .usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
              .name = "final"});
    pass.extent = extent;
}

void record(VkCommandBuffer cmd, ToneMapPass& pass, const ComposePass& compose, float exposure) {
    using namespace gfx;
    pipelineBarrier(cmd, imageBarrier(pass.final, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                                      VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED,
                                      VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                                      VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                                      VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL));
    beginRendering(cmd, pass.extent, {ColorTarget{.view = pass.final.view}});
    bindPipeline(cmd, pass.pipeline);
    pushBindings(cmd, pass.pipeline,
                 Bindings().sampled(0, compose.combined.view, pass.pointSampler));
    shared::ToneMapPush push{vec4(exposure, 0.0f, 0.0f, 0.0f)};
    pushConstants(cmd, pass.pipeline, push);
    vkCmdDraw(cmd, 3, 1, 0, 0);
    endRendering(cmd);
    pipelineBarrier(cmd, imageBarrier(pass.final, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                                      VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                                      VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                                      VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                                      VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
                                      VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL));
}

void destroy(gfx::Context& ctx, ToneMapPass& pass) {
    gfx::destroyImage(ctx, pass.final);
    gfx::destroySampler(ctx, pass.pointSampler);
    gfx::destroyPipeline(ctx, pass.pipeline);
    gfx::destroyShader(ctx, pass.vs);
    gfx::destroyShader(ctx, pass.fs);
    pass = {};
}

} // namespace meridian::render
