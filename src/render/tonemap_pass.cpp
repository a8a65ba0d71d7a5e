#include "render/tonemap_pass.h"
#include "render/pass.h"
#include "render/targets.h"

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
    pass.final = createColorTarget(ctx, VK_FORMAT_R8G8B8A8_SRGB, extent, "final");
    pass.extent = extent;
}

void record(VkCommandBuffer cmd, ToneMapPass& pass, const ComposePass& compose, float exposure,
            gfx::GpuTimer* timer) {
    using namespace gfx;
    const PassScope scope(cmd, timer, "tonemap");
    Barriers(cmd)
        .use(compose.combined, sampled(VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT))
        .use(pass.final, colorAttachment().discarding());
    beginRendering(cmd, pass.extent, {ColorTarget{.view = pass.final.view}});
    bindPipeline(cmd, pass.pipeline);
    pushBindings(cmd, pass.pipeline,
                 Bindings().sampled(0, compose.combined.view, pass.pointSampler));
    shared::ToneMapPush push{vec4(exposure, 0.0f, 0.0f, 0.0f)};
    pushConstants(cmd, pass.pipeline, push);
    vkCmdDraw(cmd, 3, 1, 0, 0);
    endRendering(cmd);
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
