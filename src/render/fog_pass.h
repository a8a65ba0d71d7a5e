// Volumetric fog (docs/fog.md): a camera-aligned froxel volume (default 160 x 90 x 64, slices
// spaced exponentially in view depth out to the range) in which three compute passes find
//   1. density   the medium at every froxel: height fog times wind-blown noise, plus local boxes
//                (shaders/fog_density.comp.glsl);
//   2. lighting  what each froxel scatters towards the camera: the main light through its
//                cascaded shadow map (god rays, volumetric shadows), the sky's ambient cube and
//                the scene's point and spot lights, with the Henyey-Greenstein phase function;
//                optionally blended with the previous frame's volume (temporal reprojection of
//                jittered slices) (shaders/fog_lighting.comp.glsl);
//   3. accumulate front to back, the energy-conserving per-slice integral of in-scattering and
//                extinction (shaders/fog_accumulate.comp.glsl).
// The result, `integrated` (rgb in-scattered radiance, a transmittance from the camera to each
// slice's far boundary), is applied with one 3D fetch and one blend (shaders/shared/fog.h
// fogVolumeCoord + fogApply) by compose, transparent surfaces and particles. Its cost depends on
// the froxel count, not on the output resolution.
//
// Lifecycle, the pass contract (render/pass.h): createFogPass, configure, resize (nothing to do),
// record (per frame), destroy. One frame in
// flight: record() rewrites the mapped constant and light buffers, so the previous frame must
// have finished.
#pragma once

#include "core/image.h"
#include "core/math.h"
#include "core/weather.h"
#include "core/world.h"
#include "gfx/gfx.h"
#include "render/camera.h"
#include "render/cascades.h"
#include "render/shadow_pass.h"
#include "render/sky_pass.h"
#include "shaders/shared/fog.h"

#include <array>
#include <optional>
#include <span>
#include <vector>

namespace meridian::render {

// The froxel volumes: density (r), lighting (two: the history and this frame) and integrated
// (rgb in-scattering, a transmittance). render/frame_memory.cpp counts their bytes.
inline constexpr VkFormat kFogDensityFormat = VK_FORMAT_R16_SFLOAT;
inline constexpr VkFormat kFogVolumeFormat = VK_FORMAT_R16G16B16A16_SFLOAT;

// A box of extra fog (harbour steam, a misty hollow): `density` in units of the weather's
// sea-level medium, fading in over `edge` metres from the faces.
struct FogBoxSettings {
    Aabb bounds;
    float density = 1.0f;
    float edge = 2.0f;
    bool operator==(const FogBoxSettings& o) const {
        return bounds.min == o.bounds.min && bounds.max == o.bounds.max && density == o.density &&
               edge == o.edge;
    }
};

// User-facing fog options (defaults and ranges in docs/fog.md).
struct FogSettings {
    bool enabled = true;     // off: the integrated volume stays "no fog" (T = 1, nothing added)
    uint32_t width = 160;    // froxels across (1..512)
    uint32_t height = 90;    // froxels down (1..512)
    uint32_t slices = 64;    // depth slices (1..512)
    float range = 100.0f;    // metres of view depth the volume covers (1..5000)
    float depthCurve = 4.0f; // n of the slice distribution z(t) = n ((1 + R/n)^t - 1), metres
    std::optional<float> anisotropy; // Henyey-Greenstein g in (-1, 1); unset: the weather's
    bool shadows = true;             // main-light shadows in the fog (when a shadow map is given)
    bool temporal = true;            // jittered slices blended with the reprojected previous frame
    bool air = true; // the sky's air in the medium when FogInputs::atmosphere is set ("Air")
    float historyWeight = 0.9f; // weight of the previous frame where it reprojects (0..0.99)
    // The history belongs to the frame just before: a jump in FogInputs::time of more than this
    // (a cut, another hour of the day, a still frame of another weather) drops it, so that
    // unrelated frames never blend (seconds, 0..3600). A minute: a time-lapse that moves the
    // hour a few seconds a frame keeps its history, a jump of hours does not.
    float historyMaxGap = 60.0f;
    // Point and spot lights: main-light irradiance units per candela at 1 m. Their intensities
    // are in candela (KHR_lights_punctual); the frame's light is in "clear noon sun = 3" units.
    float punctualScale = 0.002f;
    uint32_t maxLights = 64; // the nearest lights whose range reaches the volume (0..1024)
    std::vector<FogBoxSettings> boxes;
    bool operator==(const FogSettings&) const = default;
};

// Throws Error naming the field and its allowed range.
void validate(const FogSettings& settings);

// What one frame of fog is computed from.
struct FogInputs {
    Camera camera;
    float aspect = 16.0f / 9.0f;           // output width / height
    FogState fog;                          // the weather's medium at this hour
    vec3 lightDirection{0.0f, 0.0f, 1.0f}; // unit, towards the main light
    vec3 lightIrradiance{0.0f};            // main-light irradiance facing it
    std::array<vec3, 6> sky{};             // ambient cube +X, -X, +Y, -Y, +Z, -Z (irradiance)
    // The main light's cascaded shadow maps as ShadowPass::record leaves them (read-only, after
    // their depth writes); null: the fog is lit without shadows.
    const ShadowPass* shadows = nullptr;
    const Cascades* cascades = nullptr;
    std::span<const Light> lights; // the scene's point and spot lights (World::lights)
    float nightLights = 0.0f;      // 0..1: how much lights marked nightOnly shine (1 at night)
    double time = 0.0;             // seconds; the wind carries the noise by wind * time
    // The physically based sky's atmosphere (render/atmosphere.h; its camera altitude is used):
    // its air joins the fog's medium (aerial perspective, docs/fog.md "Air"). Unset: no air.
    std::optional<shared::AtmosphereConstants> atmosphere;
    // The sky pass after this frame's update and clouds (render/sky_pass.h): the air's
    // multiply-scattered light from its multiple-scattering LUT, for the sun and the night light
    // (docs/fog.md "Air"). Null: the air takes the sky's mean radiance instead (the fog alone).
    const SkyPass* skyPass = nullptr;
};

enum class FogVolume { Density, Lighting, Integrated };

struct FogPass {
    FogSettings settings;
    gfx::Shader densityCs, lightingCs, accumulateCs, applyCs;
    gfx::Pipeline density, lighting, accumulate, apply;
    gfx::Image densityVolume;               // R16F: density (x the sea-level medium)
    std::array<gfx::Image, 2> lightVolumes; // RGBA16F: rgb sigma_s L_in, a density; ping-pong
    gfx::Image integrated;                  // RGBA16F: rgb in-scattering, a transmittance
    UnshadowedMap noShadow;                 // bound when no shadow map is given
    gfx::Image noMultiScatter;              // 1 x 1, bound when no sky pass is given
    gfx::Buffer constantsUbo;               // FogConstants, Upload memory
    gfx::Buffer lightsSsbo;                 // FogLight[maxLights], Upload memory
    gfx::Buffer boxesSsbo;                  // FogBox[boxes], Upload memory
    VkSampler linearSampler = VK_NULL_HANDLE;
    shared::FogConstants constants{}; // of the last recorded frame
    uint32_t frameIndex = 0;
    uint32_t current = 0;      // the light volume the last frame wrote
    bool historyValid = false; // the other light volume holds a previous frame
    uint32_t lightCount = 0;   // lights in the last frame
    double lastTime = 0.0;     // FogInputs::time of the last frame
};

// Builds the pipelines and volumes (the integrated volume starts as "no fog"). Throws Error for
// invalid settings.
FogPass createFogPass(gfx::Context& ctx, const FogSettings& settings = {});
// The froxel grid is set by the settings, not by the output extent: nothing to do (the pass
// contract's resize, render/pass.h).
void resize(gfx::Context& ctx, FogPass& pass, VkExtent2D extent);
// Creates the pipeline of recordApply (the frame never dispatches it: compose applies the fog
// itself, so createFogPass does not make it). Idempotent.
void enableFogApply(gfx::Context& ctx, FogPass& pass);
// Changes the settings; rebuilds the volumes when the grid changes and forgets the history. The
// pass's last submitted frame must have finished (it does not wait: the frame waits once).
void configure(gfx::Context& ctx, FogPass& pass, const FogSettings& settings);
// The frame's constants (the history fields say "no history"; record() fills them).
shared::FogConstants makeFogConstants(const FogSettings& settings, const FogInputs& in,
                                      uint32_t frameIndex);
// Writes the constants and lights (the previous frame must have finished) and records the three
// passes, with a timer scope each ("fog density", "fog lighting", "fog accumulate") when a timer
// is given. Writes `integrated`; its readers declare their use (gfx/sync.h).
// When the fog is disabled only the constants are written (the readers' volume coordinate
// stays defined) and nothing is recorded.
void record(VkCommandBuffer cmd, FogPass& pass, const FogInputs& in,
            gfx::GpuTimer* timer = nullptr);
// Fog applied to an image of surfaces with the shared apply function (fog_apply.comp.glsl):
// `positions` RGBA32F (xyz world, w > 0 for a surface, else sky), `colours` RGBA32F, both read
// as storage images; writes `result` (fogged colour) and `fogOut` (the fetched froxel: rgb
// in-scattering, a transmittance), RGBA32F storage images of the same size. Every use is declared
// (gfx/sync.h), so they may come from any earlier use. Call after record() in the same or a later
// submission. Needs enableFogApply first.
void recordApply(VkCommandBuffer cmd, const FogPass& pass, const gfx::Image& positions,
                 const gfx::Image& colours, const gfx::Image& result, const gfx::Image& fogOut);
// Forgets the temporal history: the next frame is computed from scratch (slice centres).
void resetHistory(FogPass& pass);
// Read-back of a volume after the frame finished: packed z, y, x; 1 float per texel for Density,
// 4 for the others.
std::vector<float> readFogVolume(gfx::Context& ctx, const FogPass& pass, FogVolume volume);
// One depth slice of a volume, for debug views (the viewer's "froxel slice", docs/viewer.md):
// copies slice `slice` (0 = nearest the camera; clamped to the grid) of `volume` into a small
// read-back buffer (width x height froxels, not the whole volume), waits, and returns it as
// float RGBA rows (top row = the volume's y 0, the top of the view; density: r only, gba 0, 1).
// Call after the frame that wrote the volume has finished.
ImageF readFogSlice(gfx::Context& ctx, const FogPass& pass, FogVolume volume, uint32_t slice);
void destroy(gfx::Context& ctx, FogPass& pass);

} // namespace meridian::render
