#include "render/lighting_pass.h"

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
    pass.lightingUbo = gfx::createBuffer(ctx, {.size = sizeof(shared::LightingConstants),
                                               .usage = VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                                               .memory = gfx::MemoryUsage::Upload,
                                               .name = "lighting constants"});
    pass.probeUbo = gfx::createBuffer(ctx, {.size = sizeof(shared::ProbeGiConstants),
                                            .usage = VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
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
    const VkImageUsageFlags usage =
        VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
    pass.direct = gfx::createImage(ctx, {.format = kLayerFormat,
                                         .width = extent.width,
                                         .height = extent.height,
                                         .usage = usage,
                                         .name = "layer direct"});
    pass.sky = gfx::createImage(ctx, {.format = kLayerFormat,
                                      .width = extent.width,
                                      .height = extent.height,
                                      .usage = usage,
                                      .name = "layer sky"});
    pass.indirect = gfx::createImage(ctx, {.format = kLayerFormat,
                                           .width = extent.width,
                                           .height = extent.height,
                                           .usage = usage,
                                           .name = "layer indirect"});
    pass.extent = extent;
}

void record(VkCommandBuffer cmd, LightingPass& pass, const GBufferPass& gbuffer,
            const ShadowPass& shadows, const ProbeAtlas& atlas, const WorldAoTexture& ao,
            const shared::LightingConstants& lighting, const shared::ProbeGiConstants& probes) {
    using namespace gfx;
    std::memcpy(pass.lightingUbo.data, &lighting, sizeof(lighting));
    std::memcpy(pass.probeUbo.data, &probes, sizeof(probes));
    const auto toColor = [](const Image& img) {
        return imageBarrier(
            img, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_NONE,
            VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
            VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
    };
    pipelineBarrier(cmd, {toColor(pass.direct), toColor(pass.sky), toColor(pass.indirect)});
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
    const auto toRead = [](const Image& img) {
        return imageBarrier(
            img, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
            VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
            VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
            VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    };
    pipelineBarrier(cmd, {toRead(pass.direct), toRead(pass.sky), toRead(pass.indirect)});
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
