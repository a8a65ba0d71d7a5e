// Shadow pass: renders the scene's depth into the 4 cascades of the main light (one layer of a
// D32 array per cascade; matrices from render/cascades.h), read by the lighting pass through a
// comparison sampler with PCF (shaders/shared/shadow.h).
#pragma once

#include "gfx/gfx.h"
#include "render/cascades.h"
#include "render/scene_gpu.h"

#include <array>

namespace meridian::render {

struct ShadowPass {
    gfx::Shader vs;
    gfx::Shader fs;               // alpha cut-out (shadow.frag)
    gfx::Pipeline pipeline;       // depth only, no fragment shader: opaque scenes
    gfx::Pipeline maskedPipeline; // with shadow.frag: scenes with alpha-masked materials
    gfx::Image maps;              // Array2D D32_SFLOAT, 4 layers
    std::array<VkImageView, 4> layerViews{};
    VkSampler compareSampler = VK_NULL_HANDLE;
    uint32_t size = 0;
    float constantBias = 1.25f; // depth-bias factors (vkCmdSetDepthBias), in units of the format
    float slopeBias = 1.75f;
};

ShadowPass createShadowPass(gfx::Context& ctx, uint32_t mapSize);
// Scenes with alpha-masked materials (SceneGpu::alphaMasked) are drawn with the cut-out fragment
// shader.
// Writes the maps (depth attachment); readers declare their use (gfx/sync.h), e.g.
// gfx::sampled(FRAGMENT) for the lighting pass.
// Timer scope "shadows".
void record(VkCommandBuffer cmd, ShadowPass& pass, const SceneGpu& scene, const Cascades& cascades,
            gfx::GpuTimer* timer = nullptr);
// The maps are sized at creation (CascadeSettings::mapSize), not by the output extent: nothing to
// do (the pass contract's resize, render/pass.h).
void resize(gfx::Context& ctx, ShadowPass& pass, VkExtent2D extent);
void destroy(gfx::Context& ctx, ShadowPass& pass);

// What a pass that samples the shadow maps binds when the frame has none (shadows off, or a test
// without a shadow pass): a 1 x 1 D32 array at depth 1 with a comparison sampler whose border is
// white, so every lookup reads "lit". Left in SHADER_READ_ONLY_OPTIMAL for every shader stage.
struct UnshadowedMap {
    gfx::Image image;
    VkSampler compareSampler = VK_NULL_HANDLE;
};
UnshadowedMap createUnshadowedMap(gfx::Context& ctx, const char* name);
void destroy(gfx::Context& ctx, UnshadowedMap& map);

} // namespace meridian::render
