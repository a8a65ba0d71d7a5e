// Compose pass (shaders/compose.frag.glsl): lit = direct + SSAO x (sky + indirect) where there is
// geometry, the sky's radiance elsewhere; combined = lit with the screen-space reflections blended
// in by their reflectance; then the volumetric fog is applied (one fetch of FogPass::integrated
// and shared/fog.h fogApply), to the sky too.
#pragma once

#include "render/fog_pass.h"
#include "render/gbuffer.h"
#include "render/lighting_pass.h"
#include "render/sky_pass.h"

namespace meridian::render {

struct ComposePass {
    gfx::Shader vs, fs;
    gfx::Pipeline pipeline;
    gfx::Image combined; // RGBA16F linear radiance
    gfx::Image lit;      // RGBA16F: direct + SSAO x ambient, before reflections ("combined_ssao")
    gfx::Image fog;      // RGBA16F: the fog texel apply used: rgb in-scattering, a transmittance
    VkExtent2D extent{0, 0};
};

ComposePass createComposePass(gfx::Context& ctx);
void resize(gfx::Context& ctx, ComposePass& pass, VkExtent2D extent);
// Reads the lighting pass's layers and its constants buffer, the SSAO image (r = AO) and the SSR
// image (rgb reflected radiance, a reflectance), declaring each read (gfx/sync.h: whatever wrote
// them, the barrier comes from their records); writes `combined`, `lit` and `fog`. `fog`: the
// FogPass recorded before (its integrated volume, its constants). `rain`: RainDrawPass::target
// (premultiplied, already fogged), laid over the fogged image: combined = combined (1 - rain.a) +
// rain.rgb. `sky`: its sky-view and transmittance LUTs and constants give the background where
// the lighting constants' terms.w is 1 (docs/sky.md); otherwise the background is the ambient
// cube's E_sky(d) / pi.
void record(VkCommandBuffer cmd, ComposePass& pass, const GBufferPass& gbuffer,
            const LightingPass& lighting, const gfx::Image& ssao, const gfx::Image& ssr,
            const FogPass& fog, const gfx::Image& rain, const SkyPass& sky,
            gfx::GpuTimer* timer = nullptr); // timer scope "compose"
void destroy(gfx::Context& ctx, ComposePass& pass);

} // namespace meridian::render
