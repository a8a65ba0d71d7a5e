// GPU rain (docs/rain.md): drops simulated in 9 clusters, a 3 x 3 grid of world-aligned squares
// centred on the camera, entirely on the GPU:
//   1. update    integrates every drop (shared/rain.h: gravity, quadratic drag on its mass,
//                wind), kills those that left the window or went under cover (the rain map), and
//                turns a drop that crossed the depth buffer into exactly 6 short-lived, wider
//                splash droplets at the hit point (shaders/rain_update.comp.glsl);
//   2. spawn     appends the frame's new drops on top of each cluster, at positions from a
//                precomputed random buffer, masked by the rain map, as many as the weather's
//                rain intensity asks for (rain_spawn.comp.glsl);
//   3. finalize  clamps the counts and writes the indirect draw and dispatch arguments
//                (rain_finalize.comp.glsl).
// Drops ping-pong between two buffers (frame N reads one and writes the other); each buffer is
// cut into 9 cluster segments, so a cluster is drawn by one indirect draw and only the clusters
// that intersect the view frustum are drawn. Streaks are drawn either by a geometry shader that
// culls each drop and emits one 4-vertex strip, or by instancing 4 vertices per drop
// (RainSettings::path). Counts and indirect arguments never leave the GPU to drive anything; a
// copy of the counters goes to mapped memory only for the statistics (rainStats).
//
// Two passes, each with the pass contract (render/pass.h): RainSimulatePass (update, spawn,
// finalize) and RainDrawPass (the streaks of one path), each created, configured, resized,
// // recorded (per frame: the simulation, then the draw that reads it) and destroyed. One frame in
// flight: the simulation rewrites the mapped constants.
#pragma once

#include "core/heightfield.h"
#include "core/math.h"
#include "gfx/gfx.h"
#include "render/camera.h"
#include "render/cascades.h"
#include "render/shadow_pass.h"
#include "shaders/shared/rain.h"

#include <array>
#include <optional>
#include <vector>

namespace meridian::render {

struct FogPass;

// The rain layer (premultiplied rgb, a coverage) at the frame's resolution.
inline constexpr VkFormat kRainLayerFormat = VK_FORMAT_R16G16B16A16_SFLOAT;

enum class RainRenderPath { GeometryShader, Instanced };
const char* rainRenderPathName(RainRenderPath path);
// "gs" / "geometry" or "instanced"; throws Error naming the text otherwise.
RainRenderPath parseRainRenderPath(const std::string& text);

// User-facing rain options (defaults and ranges in docs/rain.md).
struct RainSettings {
    bool enabled = true;
    uint32_t capacity = 9 * 16384; // live drops + droplets over the 9 clusters (9..2^27)
    float clusterSize = 16.0f;     // metres, side of each of the 3 x 3 clusters (1..1000)
    float above = 12.0f;           // metres above the camera where drops appear (0.1..1000)
    float below = 30.0f;       // metres below the camera where drops leave (0.1..1000): the ground
                               // (rain map) usually stops them first
    float density = 1.5f;      // drops per cubic metre at rain intensity 1 (>= 0)
    float minRadius = 0.4e-3f; // drop radius range (m), 0.05..5 mm
    float maxRadius = 1.6e-3f;
    float splashUpSpeed = 1.6f;      // m/s, the droplets' throw
    float splashOutSpeed = 1.1f;     // m/s
    float splashLife = 0.3f;         // seconds (> 0)
    float splashMassFraction = 0.5f; // of the drop's mass, over the 6 droplets (0..1]
    float collisionThickness = 0.5f; // metres behind the depth buffer that still count as a hit
    float dropWidth = 0.008f;        // streak width (m)
    float splashWidth = 0.02f;       // splash droplet width (m): wider than a drop's streak
    float exposure = 0.03f;          // seconds of motion a streak shows
    float minLength = 0.03f;         // metres, shortest streak
    float opacity = 0.35f;           // of a streak at its nominal width (0..1)
    float skyWeight = 1.0f;          // of the sky's radiance refracted through a drop
    float lightWeight = 1.0f;        // of the main light scattered forward
    float timeStep = 1.0f / 60.0f;   // seconds simulated per frame (0..0.1]
    uint32_t seed = 1;
    uint32_t randomCount = 65536; // entries of the random buffer (a power of two, 256..2^22)
    // Unset: the default path (the faster on bench/rain.cpp, docs/rain.md), instancing when the
    // device has no geometry shaders.
    std::optional<RainRenderPath> path;
};

// Throws Error naming the field and its allowed range.
void validate(const RainSettings& settings);

// The default streak path: geometry shader where the device has them (bench/rain.cpp measured it
// faster, docs/rain.md), else instancing.
RainRenderPath defaultRainRenderPath(const gfx::Context& ctx);

// What one frame of rain is simulated and drawn from.
struct RainInputs {
    Camera camera;
    float aspect = 16.0f / 9.0f; // draw target width / height
    float intensity = 0.0f;      // the weather's rain, 0..1
    vec3 wind{0.0f};             // m/s, world axes
    vec3 lightDirection{0.0f, 0.0f, 1.0f};
    vec3 lightIrradiance{0.0f};
    std::array<vec3, 6> sky{};
    // The fog volume FogPass::record wrote; null: no fog on the rain.
    const FogPass* fog = nullptr;
    // The main light's cascaded shadow maps ShadowPass::record wrote (the draw pass declares
    // their read by the vertex / geometry stage that lights each drop) and their matrices; either
    // null: the drops are lit unshadowed. Both must outlive the draw pass's recording.
    const ShadowPass* shadows = nullptr;
    const Cascades* cascades = nullptr;
};

// Counts of the last finished frame (from the mapped copy of the GPU counters).
struct RainStats {
    uint32_t capacity = 0;
    uint32_t simulated = 0;     // live drops + droplets in all 9 clusters
    uint32_t drawn = 0;         // those in the clusters that intersected the frustum
    uint32_t clustersDrawn = 0; // of 9
    uint32_t spawned = 0;       // this frame
    uint32_t masked = 0;        // spawns under cover (rain map)
    uint32_t collided = 0;      // drops that hit the depth buffer this frame
    uint32_t splashes = 0;      // droplets they became (6 each)
    uint32_t covered = 0;       // drops and droplets that went under cover this frame
    uint32_t overflow = 0;      // appends lost to full segments this frame
    std::array<uint32_t, 9> perCluster{};
};

// The simulation pass: the drops, their counters and indirect arguments, the rain map and the
// frame's constants (which the draw pass binds too).
struct RainSimulatePass {
    RainSettings settings;
    uint32_t segment = 0; // drops per cluster segment (capacity / 9)
    gfx::Shader spawnCs, updateCs, finalizeCs;
    gfx::Pipeline spawn, update, finalize;
    std::array<gfx::Buffer, 2> drops; // RainDrop[9 * segment] each; ping-pong
    gfx::Buffer counters;             // uint[kRainCounterWords]: counts, stats, indirect args
    gfx::Buffer randoms;              // vec4[randomCount], uniform in [0, 1)
    gfx::Buffer rainMap;              // float[width * height] occluder heights
    gfx::Buffer constantsUbo;         // RainConstants, Upload memory
    gfx::Buffer statsReadback;        // copy of `counters` after each frame, Readback memory
    VkSampler pointSampler = VK_NULL_HANDLE;
    HeightField occlusion;       // the rain map (CPU copy)
    VkExtent2D drawExtent{0, 0}; // the extent the streaks are drawn at (resize)
    uint32_t current = 0;        // the side the last frame wrote
    uint64_t spawnKey = 0;       // spawn key of the next spawn
    double spawnCarry = 0.0;     // fraction of a spawn carried to the next frame
    bool warm = false;           // the window has been filled since the last reset
    bool clearCounters = true;   // the next frame starts from no drops
    uint32_t frameIndex = 0;
    std::array<bool, 9> visible{}; // clusters in the frustum of the last step
    shared::RainConstants constants{};
    const FogPass* fog = nullptr;        // of the last step
    const ShadowPass* shadows = nullptr; // of the last step; null: unshadowed
};

// The draw pass: the streaks of the simulated drops into the rain layer, with the pipeline of
// one path (the one it draws with, and no other).
struct RainDrawPass {
    RainRenderPath path = RainRenderPath::Instanced;
    bool enabled = true;
    gfx::Shader vs, gs, fs; // gs only on the geometry-shader path
    gfx::Pipeline pipeline;
    gfx::Image target;      // RGBA16F premultiplied rain layer
    gfx::Image noFog;       // 1 x 1 x 1 RGBA16F (0, 0, 0, 1): "no fog"
    UnshadowedMap noShadow; // bound when the frame has no shadow maps
    VkSampler linearSampler = VK_NULL_HANDLE;
    VkExtent2D extent{0, 0};
};

// `occlusion`: the rain map (scene/heightfield.h buildRainOcclusion); null: nothing is covered.
RainSimulatePass createRainSimulatePass(gfx::Context& ctx, const RainSettings& settings = {},
                                        const HeightField* occlusion = nullptr);
// The path: `path`, else settings.path, else the default (defaultRainRenderPath); the
// geometry-shader path falls back to instancing on a device without geometry shaders.
RainDrawPass createRainDrawPass(gfx::Context& ctx, const RainSettings& settings = {},
                                std::optional<RainRenderPath> path = std::nullopt);
// Both take `settings.enabled` (the viewer's toggle); the rest is fixed at creation.
void configure(gfx::Context& ctx, RainSimulatePass& pass, const RainSettings& settings);
void configure(gfx::Context& ctx, RainDrawPass& pass, const RainSettings& settings);
// The simulation keeps the draw extent for its constants (streaks at least one pixel wide);
// the draw pass recreates the rain layer.
void resize(gfx::Context& ctx, RainSimulatePass& pass, VkExtent2D extent);
void resize(gfx::Context& ctx, RainDrawPass& pass, VkExtent2D extent);
// Replaces the rain map. The pass's last submitted frame must have finished (no wait here).
void setRainMap(gfx::Context& ctx, RainSimulatePass& pass, const HeightField& occlusion);
// The rain map FrameRenderer builds: the world's height field over its bounds (plus a margin).
// Kills every drop; the next frame fills the window anew (a camera cut).
void reset(RainSimulatePass& pass);

// One simulation step: update, spawn, finalize, plus the statistics copy. `positions` is the
// G-buffer's position layer (xyz world, w distance from the camera, 0 where there is none) of
// this frame's camera, written before this call (its read is declared here, gfx/sync.h); its size
// is the collision resolution. Timer scope "rain simulate".
void record(VkCommandBuffer cmd, RainSimulatePass& pass, const RainInputs& in,
            const gfx::Image& positions, gfx::GpuTimer* timer = nullptr);
// Draws the streaks of `sim`'s last step (its visible clusters) into `target` (cleared first),
// depth-tested against `depth` (the G-buffer's D32, the draw extent; its values are not changed).
// Writes `target` (its readers declare their use). Timer scope "rain draw".
void record(VkCommandBuffer cmd, RainDrawPass& pass, const RainSimulatePass& sim,
            const gfx::Image& depth, gfx::GpuTimer* timer = nullptr);

// Which of the 9 clusters (row-major from the south-west) intersect the frustum of viewProj.
std::array<bool, 9> rainVisibleClusters(const shared::RainConstants& c);
// The spawns per cluster of the next frame and the z slab they start in (exposed for tests).
struct RainSpawnPlan {
    uint32_t perCluster = 0;
    float slabLow = 0.0f, slabHigh = 0.0f;
    double carry = 0.0; // the fraction of a spawn left for the next frame
};
RainSpawnPlan planRainSpawn(const RainSimulatePass& pass, const RainInputs& in);

// Counts of the last finished frame.
RainStats rainStats(const RainSimulatePass& pass);
// Blocking read-back of the live drops of the last frame, cluster by cluster (tests).
std::vector<shared::RainDrop> readRainDrops(gfx::Context& ctx, const RainSimulatePass& pass);
void destroy(gfx::Context& ctx, RainSimulatePass& pass);
void destroy(gfx::Context& ctx, RainDrawPass& pass);

} // namespace meridian::render
