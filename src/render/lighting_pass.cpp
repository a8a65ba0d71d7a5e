#include "render/lighting_pass.h"
#include "render/pass.h"
#include "render/targets.h"

#include <cstring>

namespace meridian::render {

LightingPass createLightingPass(gfx::Context& ctx) {
    LightingPass pass;
    pass.vs = gfx::loadShader(ctx, "fullscreen.vert");
    pass.fs = gfx::loadShader(ctx, "lighting.frag");
    pass.pipeline = gfx::createGraphicsPipeline(
        ctx, {.shaders = {&pass.vs, &pass.fs},
              .colorFormats = {kLayerFormat, kLayerFormat, kLayerFormat},
              .name = "lighting"});
    pass.lightingUbo = gfx::createBuffer(
        ctx, {.size = sizeof(shared::LightingConstants),
              .usage = VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
              .memory = gfx::MemoryUsage::Upload,
              .name = "lighting constants"});
    pass.probeUbo = gfx::createBuffer(
        ctx, {.size = sizeof(shared::ProbeGiConstants),
              .usage = VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
              .memory = gfx::MemoryUsage::Upload,
              .name = "probe GI constants"});
    pass.pointSampler = gfx::createSampler(ctx, {.filter = VK_FILTER_NEAREST,
                                                 .mipmap = VK_SAMPLER_MIPMAP_MODE_NEAREST,
                                                 .maxLod = 0.0f,
                                                 .name = "point"});
    return pass;
}

void resize(gfx::Context& ctx, LightingPass& pass, VkExtent2D extent) {
    if (pass.extent.width == extent.width && pass.extent.height == extent.height &&
        pass.direct.image)
        return;
    gfx::destroyImage(ctx, pass.direct);
    gfx::destroyImage(ctx, pass.sky);
    gfx::destroyImage(ctx, pass.indirect);
    pass.direct = createColorTarget(ctx, kLayerFormat, extent, "layer direct");
    pass.sky = createColorTarget(ctx, kLayerFormat, extent, "layer sky");
    pass.indirect = createColorTarget(ctx, kLayerFormat, extent, "layer indirect");
    pass.extent = extent;
}

void record(VkCommandBuffer cmd, LightingPass& pass, const GBufferPass& gbuffer,
            const ShadowPass& shadows, const ProbeAtlas& atlas, const WorldAoTexture& ao,
            const shared::LightingConstants& lighting, const shared::ProbeGiConstants& probes,
            gfx::GpuTimer* timer) {
    using namespace gfx;
    const PassScope scope(cmd, timer, "lighting");
    std::memcpy(pass.lightingUbo.data, &lighting, sizeof(lighting));
    std::memcpy(pass.probeUbo.data, &probes, sizeof(probes));
    constexpr VkPipelineStageFlags2 fs = VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT;
    Barriers(cmd)
        .use(gbuffer.albedo, sampled(fs))
        .use(gbuffer.normal, sampled(fs))
        .use(gbuffer.position, sampled(fs))
        .use(shadows.maps, sampled(fs))
        .use(atlas.irradiance, sampled(fs))
        .use(atlas.info, sampled(fs))
        .use(ao.height, sampled(fs))
        .use(pass.direct, colorAttachment().discarding())
        .use(pass.sky, colorAttachment().discarding())
        .use(pass.indirect, colorAttachment().discarding());
    beginRendering(cmd, pass.extent,
                   {ColorTarget{.view = pass.direct.view}, ColorTarget{.view = pass.sky.view},
                    ColorTarget{.view = pass.indirect.view}});
    bindPipeline(cmd, pass.pipeline);
    pushBindings(cmd, pass.pipeline,
                 Bindings()
                     .sampled(0, gbuffer.albedo.view, pass.pointSampler)
                     .sampled(1, gbuffer.normal.view, pass.pointSampler)
                     .sampled(2, gbuffer.position.view, pass.pointSampler)
                     .sampled(3, shadows.maps.view, shadows.compareSampler)
                     .sampled(4, atlas.irradiance.view, pass.pointSampler)
                     .sampled(5, atlas.info.view, pass.pointSampler)
                     .sampled(6, ao.height.view, pass.pointSampler)
                     .buffer(7, pass.lightingUbo)
                     .buffer(8, pass.probeUbo));
    vkCmdDraw(cmd, 3, 1, 0, 0);
    endRendering(cmd);
}

void destroy(gfx::Context& ctx, LightingPass& pass) {
    gfx::destroyImage(ctx, pass.direct);
    gfx::destroyImage(ctx, pass.sky);
    gfx::destroyImage(ctx, pass.indirect);
    gfx::destroyBuffer(ctx, pass.lightingUbo);
    gfx::destroyBuffer(ctx, pass.probeUbo);
    gfx::destroySampler(ctx, pass.pointSampler);
    gfx::destroyPipeline(ctx, pass.pipeline);
    gfx::destroyShader(ctx, pass.vs);
    gfx::destroyShader(ctx, pass.fs);
    pass = {};
}

} // namespace meridian::render
