#include "render/gbuffer.h"
#include "render/pass.h"
#include "render/targets.h"

#include "core/error.h"

namespace meridian::render {

namespace {

std::vector<gfx::VertexAttribute> vertexAttributes() {
    return {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, uint32_t(offsetof(GpuVertex, position))},
            {1, 0, VK_FORMAT_R32G32B32_SFLOAT, uint32_t(offsetof(GpuVertex, normal))},
            {2, 0, VK_FORMAT_R32G32B32A32_SFLOAT, uint32_t(offsetof(GpuVertex, tangent))},
            {3, 0, VK_FORMAT_R32G32_SFLOAT, uint32_t(offsetof(GpuVertex, uv))}};
}

} // namespace

GBufferPass createGBufferPass(gfx::Context& ctx) {
    GBufferPass pass;
    pass.vs = gfx::loadShader(ctx, "gbuffer.vert");
    pass.fs = gfx::loadShader(ctx, "gbuffer.frag");
    pass.pipeline = gfx::createGraphicsPipeline(
        ctx, {.shaders = {&pass.vs, &pass.fs},
              .colorFormats = {kAlbedoFormat, kNormalFormat, kPositionFormat},
              .depthFormat = kDepthFormat,
              .cullMode = VK_CULL_MODE_NONE, // two-sided: the town has open shells and planes
              .depthTest = true,
              .depthWrite = true,
              .depthCompare = VK_COMPARE_OP_LESS,
              .vertexBindings = {{0, sizeof(GpuVertex), VK_VERTEX_INPUT_RATE_VERTEX}},
              .vertexAttributes = vertexAttributes(),
              .name = "gbuffer"});
    pass.noWorldAo = gfx::createImage(ctx, {.format = VK_FORMAT_R32G32_SFLOAT,
                                            .width = 1,
                                            .height = 1,
                                            .usage = VK_IMAGE_USAGE_SAMPLED_BIT,
                                            .name = "gbuffer no world AO"});
    const float zero[2] = {0.0f, 0.0f};
    gfx::uploadImage(ctx, pass.noWorldAo, zero, sizeof(zero));
    pass.pointSampler = gfx::createSampler(ctx, {.filter = VK_FILTER_NEAREST,
                                                 .mipmap = VK_SAMPLER_MIPMAP_MODE_NEAREST,
                                                 .maxLod = 0.0f,
                                                 .name = "gbuffer point"});
    return pass;
}

void resize(gfx::Context& ctx, GBufferPass& pass, VkExtent2D extent) {
    if (pass.extent.width == extent.width && pass.extent.height == extent.height &&
        pass.albedo.image)
        return;
    gfx::destroyImage(ctx, pass.albedo);
    gfx::destroyImage(ctx, pass.normal);
    gfx::destroyImage(ctx, pass.position);
    gfx::destroyImage(ctx, pass.depth);
    pass.albedo = createColorTarget(ctx, kAlbedoFormat, extent, "gbuffer albedo");
    pass.normal = createColorTarget(ctx, kNormalFormat, extent, "gbuffer normal");
    pass.position = createColorTarget(ctx, kPositionFormat, extent, "gbuffer position");
    pass.depth = gfx::createImage(ctx, {.format = kDepthFormat,
                                        .width = extent.width,
                                        .height = extent.height,
                                        .usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                                        .name = "gbuffer depth"});
    pass.extent = extent;
}

void record(VkCommandBuffer cmd, GBufferPass& pass, const SceneGpu& scene,
            const shared::GBufferPush& push, const gfx::Image* worldAo, gfx::GpuTimer* timer) {
    using namespace gfx;
    const PassScope scope(cmd, timer, "gbuffer");
    if (!worldAo && push.exposure.z > 0.5f)
        fail("gbuffer: rain exposure is on but no world-AO texture is bound");
    // Last frame's contents are not needed: every target is rewritten from scratch, after the
    // previous frame's readers (their records say which).
    Barriers(cmd)
        .use(pass.albedo, colorAttachment().discarding())
        .use(pass.normal, colorAttachment().discarding())
        .use(pass.position, colorAttachment().discarding())
        .use(pass.depth, depthAttachment().discarding());
    beginRendering(cmd, pass.extent,
                   {ColorTarget{.view = pass.albedo.view}, ColorTarget{.view = pass.normal.view},
                    ColorTarget{.view = pass.position.view}},
                   DepthTarget{.view = pass.depth.view});
    bindPipeline(cmd, pass.pipeline);
    pushBindings(cmd, pass.pipeline,
                 Bindings()
                     .buffer(0, scene.materials)
                     .buffer(1, scene.triangleMaterials)
                     .sampled(2, scene.baseColorTextures.view, scene.sampler)
                     .sampled(3, scene.normalTextures.view, scene.sampler)
                     .sampled(4, (worldAo ? worldAo : &pass.noWorldAo)->view, pass.pointSampler));
    pushConstants(cmd, pass.pipeline, push);
    VkDeviceSize offset = 0;
    vkCmdBindVertexBuffers(cmd, 0, 1, &scene.vertices.buffer, &offset);
    vkCmdBindIndexBuffer(cmd, scene.indices.buffer, 0, VK_INDEX_TYPE_UINT32);
    vkCmdDrawIndexed(cmd, scene.indexCount, 1, 0, 0, 0);
    endRendering(cmd);
}

void destroy(gfx::Context& ctx, GBufferPass& pass) {
    gfx::destroyImage(ctx, pass.albedo);
    gfx::destroyImage(ctx, pass.normal);
    gfx::destroyImage(ctx, pass.position);
    gfx::destroyImage(ctx, pass.depth);
    gfx::destroyImage(ctx, pass.noWorldAo);
    gfx::destroySampler(ctx, pass.pointSampler);
    gfx::destroyPipeline(ctx, pass.pipeline);
    gfx::destroyShader(ctx, pass.vs);
    gfx::destroyShader(ctx, pass.fs);
    pass = {};
}

} // namespace meridian::render
