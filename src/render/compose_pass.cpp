#include "render/compose_pass.h"
#include "render/pass.h"
#include "render/targets.h"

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
    pass.fog = createColorTarget(ctx, kLayerFormat, extent, "compose fog texel");
    pass.lit = createColorTarget(ctx, kLayerFormat, extent, "combined ssao");
    pass.combined = createColorTarget(ctx, kLayerFormat, extent, "combined");
    pass.extent = extent;
}

void record(VkCommandBuffer cmd, ComposePass& pass, const GBufferPass& gbuffer,
            const LightingPass& lighting, const gfx::Image& ssao, const gfx::Image& ssr,
            const FogPass& fog, const gfx::Image& rain, const SkyPass& sky, gfx::GpuTimer* timer) {
    using namespace gfx;
    const PassScope scope(cmd, timer, "compose");
    constexpr VkPipelineStageFlags2 fs = VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT;
    Barriers(cmd)
        .use(lighting.direct, sampled(fs))
        .use(lighting.sky, sampled(fs))
        .use(lighting.indirect, sampled(fs))
        .use(gbuffer.position, sampled(fs))
        .use(ssao, sampled(fs))
        .use(ssr, sampled(fs))
        .use(fog.integrated, sampled(fs))
        .use(rain, sampled(fs))
        .use(sky.skyViewLut[0], sampled(fs))
        .use(sky.skyViewLut[1], sampled(fs))
        .use(sky.transmittanceLut, sampled(fs))
        .use(sky.aerialVolume, sampled(fs))
        .use(pass.combined, colorAttachment().discarding())
        .use(pass.lit, colorAttachment().discarding())
        .use(pass.fog, colorAttachment().discarding());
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
                     .sampled(9, rain.view, lighting.pointSampler)
                     .sampled(10, sky.skyViewLut[0].view, sky.linearSampler)
                     .sampled(11, sky.skyViewLut[1].view, sky.linearSampler)
                     .sampled(12, sky.transmittanceLut.view, sky.linearSampler)
                     .buffer(13, sky.constantsUbo[0])
                     .buffer(14, sky.constantsUbo[1])
                     .sampled(15, sky.aerialVolume.view, sky.linearSampler));
    vkCmdDraw(cmd, 3, 1, 0, 0);
    endRendering(cmd);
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
