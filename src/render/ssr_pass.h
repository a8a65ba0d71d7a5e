// Screen-space reflections (docs/ssr.md): a tile reflection mask so that tiles with no reflective
// pixel are skipped (an indirect dispatch over the listed tiles), a compute ray march at half
// resolution with binary-search refinement, a blur whose radius follows gloss, and an upsampling
// that rejects samples by reflectance. Rays that leave the screen take the sky (the ambient cube
// in the reflected direction) occluded by world AO. Same lifecycle as every pass of the frame:
// create, resize, record, destroy. Four compute dispatches (shaders/ssr_tiles, ssr_march,
// ssr_blur, ssr_upsample).
#pragma once

#include "gfx/gfx.h"
#include "render/gbuffer.h"
#include "shaders/shared/ssr.h"

#include <array>

namespace meridian::render {

// User-facing options (defaults in docs/ssr.md).
struct SsrSettings {
    bool enabled = true;
    float maxRoughness = 0.5f;          // rougher pixels reflect nothing in SSR (faded from 0.7x)
    float f0 = 0.04f;                   // normal-incidence reflectance (dielectrics, water)
    float reflectanceThreshold = 0.01f; // pixels below it are not reflective (tile mask)
    float maxDistance = 40.0f;          // metres a ray marches at most
    float thickness = 0.5f;             // metres behind a surface a step still counts as a hit
    uint32_t steps = 48;                // march steps (1..256)
    uint32_t refineSteps = 6;           // binary-search steps after the first hit (0..16)
    float maxBlurRadius = 4.0f;         // half-resolution texels at the roughness cut-off
    float reflectanceTolerance = 0.25f; // relative reflectance difference rejected by upsampling
    bool operator==(const SsrSettings&) const = default;
};

void validate(const SsrSettings& settings);

// What SSR reflects: the lighting layers of this frame (render/lighting_pass.h), linear
// radiance (any state: the pass declares its reads, gfx/sync.h); `sky` carries world AO in alpha.
// With `ssao` (the SSAO pass's full-resolution AO) the reflected radiance is direct + AO x (sky +
// indirect), the lit image compose builds; without it, direct + sky + indirect.
struct SsrInputs {
    const gfx::Image* direct = nullptr;
    const gfx::Image* sky = nullptr;
    const gfx::Image* indirect = nullptr;
    const gfx::Image* ssao = nullptr; // optional
};

struct SsrView {
    mat4 viewProj;
    vec3 camera;
    std::array<vec3, 6> sky{}; // ambient cube +X, -X, +Y, -Y, +Z, -Z (irradiance)
};

struct SsrPass {
    gfx::Shader tilesShader, marchShader, blurShader, upsampleShader;
    gfx::Pipeline tiles, march, blur, upsample;
    gfx::Image hit;        // half resolution: xy hit uv, z 1 hit / 0 sky, w reflectance
    gfx::Image color;      // half resolution: rgb reflected radiance, a reflectance
    gfx::Image blurred;    // half resolution, after the gloss blur
    gfx::Image ssr;        // full resolution: rgb reflected radiance, a reflectance
    gfx::Buffer tileList;  // indirect arguments (x = listed tiles, 1, 1, 0) then the tiles
    gfx::Buffer pixelList; // march arguments (x = workgroups, 1, 1, w = pixels) then the pixels
    gfx::Buffer ubo;       // SsrConstants, Upload memory
    VkSampler pointSampler = VK_NULL_HANDLE;
    SsrSettings settings;
    VkExtent2D extent{0, 0};
    VkExtent2D half{0, 0};
    VkExtent2D tileCount{0, 0};
    uint32_t frame = 0;
    // With a timer: one scope per step ("ssr tiles", "ssr march", "ssr blur", "ssr upsample",
    // bench/ssr.cpp) instead of the one scope "ssr" the frame reports.
    bool stepScopes = false;
    shared::SsrConstants constants{};
};

inline constexpr VkFormat kSsrFormat = VK_FORMAT_R16G16B16A16_SFLOAT;

SsrPass createSsrPass(gfx::Context& ctx, const SsrSettings& settings = {});
// Changes the settings (validated); they apply from the next record().
void configure(gfx::Context& ctx, SsrPass& pass, const SsrSettings& settings);
void resize(gfx::Context& ctx, SsrPass& pass, VkExtent2D extent);
shared::SsrConstants makeSsrConstants(const SsrPass& pass, const SsrView& view,
                                      bool ssaoBound = false);
// Reads the G-buffer and the lighting layers and writes `ssr` (and `hit`, for tests), every use
// declared with gfx::use (the readers of `ssr` declare theirs). With
// settings.enabled false `ssr` is cleared to 0 (nothing reflects). With `timer`, the scope "ssr",
// or with stepScopes one scope per step (no scope may be open).
void record(VkCommandBuffer cmd, SsrPass& pass, const GBufferPass& gbuffer, const SsrInputs& in,
            const SsrView& view, gfx::GpuTimer* timer = nullptr);
// After the frame finished: how many tiles the last record() listed (blurred and upsampled), and
// how many half-resolution pixels it marched (read back).
uint32_t readListedTiles(gfx::Context& ctx, const SsrPass& pass);
uint32_t readMarchedPixels(gfx::Context& ctx, const SsrPass& pass);
void destroy(gfx::Context& ctx, SsrPass& pass);

} // namespace meridian::render
