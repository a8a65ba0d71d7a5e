#include "render/shadow_pass.h"

#include "core/error.h"
#include "render/pass.h"

#include <cstddef>
#include <vector>

namespace meridian::render {

ShadowPass createShadowPass(gfx::Context& ctx, uint32_t mapSize) {
    if (mapSize < 64 || mapSize > 8192)
        fail("shadow maps: size {} is outside 64..8192 texels", mapSize);
    ShadowPass pass;
    pass.size = mapSize;
    pass.vs = gfx::loadShader(ctx, "shadow.vert");
    pass.fs = gfx::loadShader(ctx, "shadow.frag");
    for (bool masked : {false, true}) {
        std::vector<const gfx::Shader*> shaders = {&pass.vs};
        if (masked) shaders.push_back(&pass.fs);
        (masked ? pass.maskedPipeline : pass.pipeline) = gfx::createGraphicsPipeline(
            ctx, {.shaders = shaders,
                  .depthFormat = VK_FORMAT_D32_SFLOAT,
                  .cullMode = VK_CULL_MODE_NONE,
                  .depthTest = true,
                  .depthWrite = true,
                  .depthCompare = VK_COMPARE_OP_LESS,
                  // Casters between the light and the near plane are clamped, not clipped
                  // ("pancaking"), where the device can.
                  .depthClamp = ctx.features.depthClamp == VK_TRUE,
                  .depthBias = true,
                  .vertexBindings = {{0, sizeof(GpuVertex), VK_VERTEX_INPUT_RATE_VERTEX}},
                  .vertexAttributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT,
                                        uint32_t(offsetof(GpuVertex, position))},
                                       {1, 0, VK_FORMAT_R32G32_SFLOAT,
                                        uint32_t(offsetof(GpuVertex, uv))}},
                  .name = masked ? "shadow (alpha cut-out)" : "shadow"});
    }
    pass.maps = gfx::createImage(
        ctx, {.kind = gfx::ImageKind::Array2D,
              .format = VK_FORMAT_D32_SFLOAT,
              .width = mapSize,
              .height = mapSize,
              .layers = 4,
              .usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
              .name = "shadow cascades"});
    for (uint32_t i = 0; i < 4; ++i)
        pass.layerViews[i] =
            gfx::createImageView(ctx, pass.maps, VK_IMAGE_VIEW_TYPE_2D, 0, 1, i, 1);
    // Outside the map the comparison reads the border (white = depth 1): unshadowed.
    pass.compareSampler =
        gfx::createSampler(ctx, {.filter = VK_FILTER_LINEAR,
                                 .mipmap = VK_SAMPLER_MIPMAP_MODE_NEAREST,
                                 .address = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER,
                                 .compare = true,
                                 .compareOp = VK_COMPARE_OP_LESS_OR_EQUAL,
                                 .maxLod = 0.0f,
                                 .border = VK_BORDER_COLOR_FLOAT_OPAQUE_WHITE,
                                 .name = "shadow compare"});
    return pass;
}

void resize(gfx::Context&, ShadowPass&, VkExtent2D) {}

void record(VkCommandBuffer cmd, ShadowPass& pass, const SceneGpu& scene, const Cascades& cascades,
            gfx::GpuTimer* timer) {
    using namespace gfx;
    const PassScope scope(cmd, timer, "shadows");
    // Every cascade is redrawn: the old depths are dropped, after last frame's readers.
    use(cmd, pass.maps, depthAttachment().discarding());
    for (size_t i = 0; i < cascades.size(); ++i) {
        beginRendering(cmd, {pass.size, pass.size}, std::span<const ColorTarget>{},
                       DepthTarget{.view = pass.layerViews[i]});
        const Pipeline& pipeline = scene.alphaMasked ? pass.maskedPipeline : pass.pipeline;
        bindPipeline(cmd, pipeline);
        if (scene.alphaMasked)
            pushBindings(cmd, pipeline,
                         Bindings()
                             .buffer(0, scene.materials)
                             .buffer(1, scene.triangleMaterials)
                             .sampled(2, scene.baseColorTextures.view, scene.sampler));
        vkCmdSetDepthBias(cmd, pass.constantBias, 0.0f, pass.slopeBias);
        pushConstants(cmd, pipeline, cascades[i].viewProj);
        VkDeviceSize offset = 0;
        vkCmdBindVertexBuffers(cmd, 0, 1, &scene.vertices.buffer, &offset);
        vkCmdBindIndexBuffer(cmd, scene.indices.buffer, 0, VK_INDEX_TYPE_UINT32);
        vkCmdDrawIndexed(cmd, scene.indexCount, 1, 0, 0, 0);
        endRendering(cmd);
    }
}

void destroy(gfx::Context& ctx, ShadowPass& pass) {
    for (VkImageView& v : pass.layerViews) gfx::destroyImageView(ctx, v);
    gfx::destroyImage(ctx, pass.maps);
    gfx::destroySampler(ctx, pass.compareSampler);
    gfx::destroyPipeline(ctx, pass.pipeline);
    gfx::destroyPipeline(ctx, pass.maskedPipeline);
    gfx::destroyShader(ctx, pass.vs);
    gfx::destroyShader(ctx, pass.fs);
    pass = {};
}

UnshadowedMap createUnshadowedMap(gfx::Context& ctx, const char* name) {
    UnshadowedMap map;
    map.compareSampler =
        gfx::createSampler(ctx, {.filter = VK_FILTER_LINEAR,
                                 .mipmap = VK_SAMPLER_MIPMAP_MODE_NEAREST,
                                 .address = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER,
                                 .compare = true,
                                 .compareOp = VK_COMPARE_OP_LESS_OR_EQUAL,
                                 .maxLod = 0.0f,
                                 .border = VK_BORDER_COLOR_FLOAT_OPAQUE_WHITE,
                                 .name = name});
    map.image = gfx::createImage(ctx, {.kind = gfx::ImageKind::Array2D,
                                       .format = VK_FORMAT_D32_SFLOAT,
                                       .width = 1,
                                       .height = 1,
                                       .layers = 1,
                                       .usage = VK_IMAGE_USAGE_SAMPLED_BIT,
                                       .name = name});
    gfx::submitOnce(ctx, [&](VkCommandBuffer cmd) {
        using namespace gfx;
        use(cmd, map.image, transferWrite().discarding());
        const VkClearDepthStencilValue far{1.0f, 0};
        const VkImageSubresourceRange range{VK_IMAGE_ASPECT_DEPTH_BIT, 0, 1, 0, 1};
        vkCmdClearDepthStencilImage(cmd, map.image.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                                    &far, 1, &range);
        // Made once and bound by passes that never write it: visible to every later read.
        publish(cmd, map.image, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    });
    return map;
}

void destroy(gfx::Context& ctx, UnshadowedMap& map) {
    gfx::destroyImage(ctx, map.image);
    gfx::destroySampler(ctx, map.compareSampler);
    map = {};
}

} // namespace meridian::render
