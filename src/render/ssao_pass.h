// Screen-space ambient occlusion (docs/ssao.md): a Scalable-Ambient-Obscurance-style spiral of
// cosine-distributed taps (McGuire, Mara, Luebke, "Scalable Ambient Obscurance", HPG 2012),
// rotated by 0, 120 and 240 degrees on successive frames and accumulated over time with
// reprojection and history rejection, then an edge-aware (depth + normal) separable blur that
// also upsamples from half resolution. The result multiplies the ambient terms (sky and probe
// GI), never direct light. Same lifecycle as every pass of the frame (render/pass.h): create,
// configure, resize, record, destroy. Three compute dispatches (shaders/ssao_raw, ssao_temporal,
// ssao_blur x 2).
#pragma once

#include "gfx/gfx.h"
#include "render/gbuffer.h"
#include "shaders/shared/ssao.h"

namespace meridian::render {

// User-facing options (defaults in docs/ssao.md). The GPU constants are made from them by
// makeSsaoConstants.
struct SsaoSettings {
    bool enabled = true;
    bool halfResolution = false; // estimate and accumulate at half resolution, upsample in the blur
    float radius = 1.0f;         // metres: occluders farther than this along a ray do not count
    float thickness = 2.0f;      // x radius: how far behind a visible surface a point still counts
    uint32_t taps = 8;           // directions per pixel per frame (1..64)
    uint32_t steps = 4;          // march steps per direction (1..16)
    float spiralTurns = 7.0f;    // turns of the tap spiral (coprime with the tap count)
    uint32_t historyFrames = 16; // accumulated frames at most (1 = no accumulation)
    uint32_t blurRadius = 4;     // taps either side in each blur pass (0..8)
    bool operator==(const SsaoSettings&) const = default;
};

// Throws Error naming the setting when one is out of range.
void validate(const SsaoSettings& settings);

struct SsaoCamera {
    mat4 viewProj;
    vec3 position;
};

struct SsaoPass {
    gfx::Shader rawShader, temporalShader, blurShader;
    gfx::Pipeline raw, temporal, blur;
    gfx::Image rawAo;      // work resolution, r = this frame's estimate
    gfx::Image history[2]; // work resolution, ping-pong: r AO, g frames, b distance
    gfx::Image blurTemp;   // work resolution, after the first blur pass
    gfx::Image ao;         // full resolution, r = AO
    gfx::Buffer ubo;       // SsaoConstants, Upload memory
    VkSampler pointSampler = VK_NULL_HANDLE;
    SsaoSettings settings;
    VkExtent2D extent{0, 0};
    VkExtent2D work{0, 0};
    uint32_t frame = 0;   // advances each record(): kernel rotation and step jitter
    uint32_t current = 0; // history image written this frame
    bool historyValid = false;
    SsaoCamera previous{};
    shared::SsaoConstants constants{};
};

inline constexpr VkFormat kSsaoFormat = VK_FORMAT_R16G16B16A16_SFLOAT;

SsaoPass createSsaoPass(gfx::Context& ctx, const SsaoSettings& settings = {});
// Changes the settings (validated): a new resolution recreates the targets at the next resize,
// and any change drops the accumulated history, which no longer matches.
void configure(gfx::Context& ctx, SsaoPass& pass, const SsaoSettings& settings);
// Recreates the targets for a new extent (and drops the history).
void resize(gfx::Context& ctx, SsaoPass& pass, VkExtent2D extent);
// Forgets the history (after a camera cut): the next frame starts the accumulation anew.
void resetHistory(SsaoPass& pass);
// The constants of the next record() for this camera (exposed for tests and the CPU reference).
shared::SsaoConstants makeSsaoConstants(const SsaoPass& pass, const SsaoCamera& camera);
// Reads the G-buffer's position and normal and writes `ao` (each use declared, gfx/sync.h; the
// readers of `ao` declare theirs). With settings.enabled false `ao` is cleared to 1. Advances the
// frame counter and the history.
// Timer scope "ssao".
void record(VkCommandBuffer cmd, SsaoPass& pass, const GBufferPass& gbuffer,
            const SsaoCamera& camera, gfx::GpuTimer* timer = nullptr);
void destroy(gfx::Context& ctx, SsaoPass& pass);

} // namespace meridian::render
