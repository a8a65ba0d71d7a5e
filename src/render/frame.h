// The deferred frame: G-buffer -> shadow cascades -> lighting (sun shadow mask + probe GI + sky
// with world AO, one full-screen pass) -> SSAO -> SSR -> volumetric fog -> compose -> tone map.
// FrameRenderer owns the passes and the scene's GPU copy (uploaded once), and renders one frame
// from plain inputs: a camera, the main light and sky of the hour, and the probe GI constants of
// the runtime (runtime/ streams the sectors into atlas() and builds those constants).
// docs/renderer.md describes the frame.
#pragma once

#include "core/image.h"
#include "gfx/gfx.h"
#include "render/camera.h"
#include "render/cascades.h"
#include "render/compose_pass.h"
#include "render/fog_pass.h"
#include "render/gbuffer.h"
#include "render/lighting_pass.h"
#include "render/probe_atlas.h"
#include "render/rain_pass.h"
#include "render/scene_gpu.h"
#include "render/shadow_pass.h"
#include "render/sky_pass.h"
#include "render/ssao_pass.h"
#include "render/ssr_pass.h"
#include "render/tonemap_pass.h"
#include "render/world_ao.h"

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace meridian::render {

// What the hour and the weather give the frame, already evaluated.
struct FrameLighting {
    vec3 lightDirection{0.0f, 0.0f, 1.0f}; // unit, towards the main light
    vec3 lightIrradiance{1.0f};            // colour * intensity: irradiance facing the light
    std::array<vec3, 6> sky{};             // ambient cube +X, -X, +Y, -Y, +Z, -Z (irradiance)
    float exposure = 1.0f;                 // linear multiplier before the tone curve
    float wetness = 0.0f;                  // 0..1
    FogState fog;                          // the weather's medium (default: none, clear air)
    float nightLights = 0.0f; // 0..1: how much nightOnly lights shine in the fog (1 at night)
    double time = 0.0;        // seconds: the wind carries the fog's noise by wind * time
    float rain = 0.0f;        // 0..1: the weather's rain intensity (docs/rain.md)
    vec3 wind{0.0f};          // m/s: the wind that carries the rain
    // The physically based sky (docs/sky.md). When set, the frame updates the sky pass's LUTs
    // for `skyInputs` (only when they changed enough) and takes the ambient cube (replacing
    // `sky`) and the visible sky with the sun disc from them, under `clouds`; when not, `sky` is
    // the ambient cube and the background is E_sky(d) / pi.
    bool atmosphere = false;
    SkyInputs skyInputs;
    CloudState clouds;
};

// Renderer options (user-facing; defaults in docs/renderer.md).
struct FrameSettings {
    CascadeSettings cascades;
    WorldAoSettings worldAo;
    bool shadows = true;
    bool pcf = true;
    float normalOffsetTexels = 1.0f; // receiver offset along the normal, in cascade texels
    bool direct = true; // terms in the combined image (the layers are written regardless)
    bool sky = true;
    bool indirect = true;
    SsaoSettings ssao;      // docs/ssao.md; may change between frames (a change drops the history)
    SsrSettings ssr;        // docs/ssr.md; may change between frames
    FogSettings fog;        // docs/fog.md; may change between frames (a change drops the history)
    RainSettings rain;      // docs/rain.md; fixed at creation except `enabled`
    SkySettings atmosphere; // docs/sky.md; may change between frames
};

enum class Layer {
    Direct,
    Sky,
    Indirect,
    Combined,
    Albedo,
    Normal,
    Position,
    Ssao,         // r = SSAO (1: unoccluded)
    CombinedSsao, // direct + SSAO x (sky + indirect), before reflections
    Ssr,          // rgb reflected radiance, a reflectance
    Fog,          // what compose's fog apply fetched: rgb in-scattering, a transmittance
    Rain,         // the rain layer: rgb premultiplied (fogged) streak radiance, a coverage
};

struct PassTiming {
    std::string name;
    double ms = 0.0;
};

class FrameRenderer {
  public:
    // Uploads the scene and the bake's world maps (world AO, rain occlusion). `probesPerSide`,
    // `times` and `probeLayers` (the bake's height layers K) size the probe atlas for the bake
    // that will be streamed into it.
    FrameRenderer(gfx::Context& ctx, const World& world, const FlatScene& flat,
                  const probes::WorldMaps& maps, uint32_t probesPerSide, uint32_t times,
                  const FrameSettings& settings = {}, uint32_t probeLayers = 1);
    ~FrameRenderer();
    FrameRenderer(const FrameRenderer&) = delete;
    FrameRenderer& operator=(const FrameRenderer&) = delete;

    ProbeAtlas& atlas() { return atlas_; }
    const WorldAoTexture& worldAo() const { return worldAo_; }
    const FrameSettings& settings() const { return settings_; }
    // The viewer's toggles: every field may change between frames except cascades.mapSize
    // (the shadow maps are sized at creation).
    FrameSettings& settings() { return settings_; }
    gfx::Context& context() { return ctx_; }
    const Aabb& sceneBounds() const { return scene_.bounds; }

    // Records, submits and waits for one frame (one frame in flight: the next call may reuse
    // every buffer). Throws Error for an extent outside 1..8192. Successive calls advance the
    // SSAO kernel rotation and the SSAO/SSR jitter; SSAO accumulates over calls (reprojected).
    void render(const Camera& camera, VkExtent2D extent, const FrameLighting& lighting,
                const shared::ProbeGiConstants& probes);

    // After render(): GPU milliseconds per pass (timestamp queries), in frame order.
    const std::vector<PassTiming>& timings() const { return timings_; }
    const Cascades& cascades() const { return cascades_; }
    // The volumetric fog of the last frame (its integrated volume and constants: what transparent
    // surfaces and particles apply with shared/fog.h).
    const FogPass& fog() const { return fog_; }
    // GPU rain (docs/rain.md): its two passes and the counts of the last frame.
    const RainSimulatePass& rainSimulate() const { return rainSim_; }
    const RainDrawPass& rainDraw() const { return rainDraw_; }
    RainStats rainStats() const { return render::rainStats(rainSim_); }
    // The physically based sky's LUTs (docs/sky.md) and the ambient cube the last frame used.
    const SkyPass& skyPass() const { return sky_; }
    const std::array<vec3, 6>& ambientCube() const { return ambient_; }
    // Whether the last frame recomputed the sky's LUTs.
    bool skyUpdated() const { return skyUpdated_; }
    const shared::LightingConstants& lightingConstants() const { return lighting_; }
    VkExtent2D extent() const { return extent_; }
    uint32_t lastAtlasUploads() const { return atlas_.uploadsRecorded; }

    // Read-backs of the last frame. Layers are linear float RGBA (albedo decoded from sRGB;
    // normal xyz + roughness; position xyz + distance in metres, 0 where there is no geometry).
    ImageF readLayer(Layer layer);
    Image8 readFinal(); // the tone-mapped 8-bit sRGB image
    // The tone-mapped R8G8B8A8_SRGB image of the last frame (the viewer blits it to the
    // swapchain, declaring the read with gfx::use; no image until the first render()).
    const gfx::Image& finalImage() const { return tonemap_.final; }

  private:
    // The sky's LUTs for this frame (when the atmosphere is on) and the frame's ambient cube.
    void updateSky(const Camera& camera, const FrameLighting& light);
    // The fog's froxel volume and, with the atmosphere, the aerial-perspective volume.
    void recordFogAndAir(VkCommandBuffer cmd, const Camera& camera, float aspect,
                         const FrameLighting& light, vec3 toLight, const mat4& invViewProj);

    gfx::Context& ctx_;
    FrameSettings settings_;
    SceneGpu scene_;
    WorldAoTexture worldAo_;
    ProbeAtlas atlas_;
    GBufferPass gbuffer_;
    ShadowPass shadow_;
    LightingPass lightingPass_;
    SsaoPass ssao_;
    SsrPass ssr_;
    FogPass fog_;
    RainSimulatePass rainSim_;
    RainDrawPass rainDraw_;
    SkyPass sky_;
    std::array<vec3, 6> ambient_{};
    bool skyUpdated_ = false;
    std::vector<Light> lights_; // the world's point and spot lights, for the fog
    ComposePass compose_;
    ToneMapPass tonemap_;
    gfx::Frame frame_;
    gfx::GpuTimer timer_;
    Cascades cascades_{};
    shared::LightingConstants lighting_{};
    std::vector<PassTiming> timings_;
    VkExtent2D extent_{0, 0};
};

} // namespace meridian::render
