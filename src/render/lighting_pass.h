// The full-screen lighting pass (shaders/lighting.frag.glsl): sun shadow mask, probe GI and sky
// light with world AO in one pass, as the shipped renderer did, written to three layers so that
// every term of the image can be inspected.
#pragma once

#include "gfx/gfx.h"
#include "render/gbuffer.h"
#include "render/probe_atlas.h"
#include "render/shadow_pass.h"
#include "render/world_ao.h"
#include "shaders/shared/frame.h"
#include "shaders/shared/probe_gi.h"

namespace meridian::render {

inline constexpr VkFormat kLayerFormat = VK_FORMAT_R16G16B16A16_SFLOAT;

struct LightingPass {
    gfx::Shader vs, fs;
    gfx::Pipeline pipeline;
    gfx::Image direct;       // rgb direct radiance, a shadow mask
    gfx::Image sky;          // rgb sky radiance with world AO, a world AO
    gfx::Image indirect;     // rgb probe GI radiance, a GI confidence
    gfx::Buffer lightingUbo; // LightingConstants, Upload memory (also read by compose)
    gfx::Buffer probeUbo;    // ProbeGiConstants, Upload memory
    VkSampler pointSampler = VK_NULL_HANDLE;
    VkExtent2D extent{0, 0};
};

LightingPass createLightingPass(gfx::Context& ctx);
void resize(gfx::Context& ctx, LightingPass& pass, VkExtent2D extent);
// Writes the constants into the mapped uniform buffers (the previous frame must have finished)
// and records the pass: its inputs' reads and its three layers' writes are declared with
// gfx::use (the layers' readers declare theirs).
void record(VkCommandBuffer cmd, LightingPass& pass, const GBufferPass& gbuffer,
            const ShadowPass& shadows, const ProbeAtlas& atlas, const WorldAoTexture& ao,
            const shared::LightingConstants& lighting, const shared::ProbeGiConstants& probes,
            gfx::GpuTimer* timer = nullptr); // timer scope "lighting"
void destroy(gfx::Context& ctx, LightingPass& pass);

} // namespace meridian::render
