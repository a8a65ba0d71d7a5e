#include "render/frame.h"

#include "core/colour.h"
#include "core/error.h"
#include "render/pass.h"

namespace meridian::render {

// Every pass keeps the one contract (render/pass.h).
static_assert(FramePass<GBufferPass> && FramePass<ShadowPass> && FramePass<LightingPass> &&
              FramePass<ComposePass> && FramePass<ToneMapPass>);
static_assert(ConfigurablePass<SsaoPass, SsaoSettings> && ConfigurablePass<SsrPass, SsrSettings> &&
              ConfigurablePass<FogPass, FogSettings> &&
              ConfigurablePass<RainSimulatePass, RainSettings> &&
              ConfigurablePass<RainDrawPass, RainSettings> &&
              ConfigurablePass<SkyPass, SkySettings>);

FrameRenderer::FrameRenderer(gfx::Context& ctx, const World& world, const FlatScene& flat,
                             const probes::WorldMaps& maps, uint32_t probesPerSide, uint32_t times,
                             const FrameSettings& settings, uint32_t probeLayers)
    : ctx_(ctx), settings_(settings) {
    validate(settings.worldAo);
    scene_ = createSceneGpu(ctx, world, flat);
    worldAo_ = createWorldAo(ctx, maps, settings.worldAo);
    atlas_ = createProbeAtlas(ctx, probesPerSide, times, probeLayers);
    gbuffer_ = createGBufferPass(ctx);
    shadow_ = createShadowPass(ctx, settings.cascades.mapSize);
    lightingPass_ = createLightingPass(ctx);
    ssao_ = createSsaoPass(ctx, settings.ssao);
    ssr_ = createSsrPass(ctx, settings.ssr);
    fog_ = createFogPass(ctx, settings.fog);
    // The bake's rain map; without one, rain is occluded by nothing.
    rainSim_ = createRainSimulatePass(ctx, settings.rain,
                                      maps.rain.heights.empty() ? nullptr : &maps.rain);
    rainDraw_ = createRainDrawPass(ctx, settings.rain);
    sky_ = createSkyPass(ctx, settings.atmosphere);
    lights_ = world.lights;
    compose_ = createComposePass(ctx);
    tonemap_ = createToneMapPass(ctx);
    frame_ = gfx::createFrame(ctx);
    timer_ = gfx::createGpuTimer(ctx, 32);
}

FrameRenderer::~FrameRenderer() {
    gfx::destroyFrame(ctx_, frame_); // waits for the last frame
    gfx::destroyGpuTimer(ctx_, timer_);
    destroy(ctx_, tonemap_);
    destroy(ctx_, compose_);
    destroy(ctx_, rainDraw_);
    destroy(ctx_, rainSim_);
    destroy(ctx_, sky_);
    destroy(ctx_, fog_);
    destroy(ctx_, ssr_);
    destroy(ctx_, ssao_);
    destroy(ctx_, lightingPass_);
    destroy(ctx_, shadow_);
    destroy(ctx_, gbuffer_);
    destroy(ctx_, atlas_);
    destroy(ctx_, worldAo_);
    destroy(ctx_, scene_);
}

// The physically based sky (docs/sky.md): its LUTs and ambient cubes, recomputed in their own
// submission only when the sun, the night light, the atmosphere or the camera's altitude changed
// enough; the moon's disc, the clouds and the night-sky floor are applied here, every frame.
void FrameRenderer::updateSky(const Camera& camera, const FrameLighting& light) {
    configure(ctx_, sky_, settings_.atmosphere);
    ambient_ = light.sky;
    skyUpdated_ = false;
    if (!light.atmosphere) return;
    SkyInputs in = light.skyInputs;
    in.camera = camera.position;
    skyUpdated_ = update(ctx_, sky_, in);
    setMoonDisc(sky_, in);
    ambient_ = applyClouds(sky_, light.clouds);
}

// Volumetric fog (docs/fog.md): the froxel volume of this view, lit by the main light through
// the cascades just rendered, the sky and the world's lights; its own timer scopes ("fog
// density", "fog lighting", "fog accumulate"). Compose applies it; rain reads it. With the
// physically based sky, the air joins the fog's medium within its range (docs/fog.md "Air") and
// the aerial-perspective volume holds the air beyond it (docs/sky.md, scope "sky aerial").
void FrameRenderer::recordFogAndAir(VkCommandBuffer cmd, const Camera& camera, float aspect,
                                    const FrameLighting& light, vec3 toLight,
                                    const mat4& invViewProj) {
    FogInputs fogIn;
    fogIn.camera = camera;
    fogIn.aspect = aspect;
    fogIn.fog = light.fog;
    fogIn.lightDirection = toLight;
    fogIn.lightIrradiance = light.lightIrradiance;
    fogIn.sky = ambient_;
    fogIn.shadows = settings_.shadows ? &shadow_ : nullptr;
    fogIn.cascades = settings_.shadows ? &cascades_ : nullptr;
    fogIn.lights = lights_;
    fogIn.nightLights = light.nightLights;
    fogIn.time = light.time;
    if (light.atmosphere) {
        fogIn.atmosphere = sky_.constants[0]; // its air (docs/fog.md "Air")
        fogIn.skyPass = &sky_;                // and the air's multiple scattering
    }
    record(cmd, fog_, fogIn, &timer_);
    if (!light.atmosphere) return;
    // The volume starts where the froxel fog's air ends (no double count); with the fog or its
    // air off, at the camera.
    const bool fogAir = fog_.constants.airRayleigh.w > 0.0f;
    setAerialView(sky_, AerialView{invViewProj, camera.position, camera.forward(),
                                   fogAir ? fog_.constants.camera.w : 0.0f});
    recordAerial(cmd, sky_, &timer_);
}

void FrameRenderer::render(const Camera& camera, VkExtent2D extent, const FrameLighting& light,
                           const shared::ProbeGiConstants& probes) {
    if (extent.width < 1 || extent.height < 1 || extent.width > 8192 || extent.height > 8192)
        fail("render: resolution {}x{} is outside 1..8192 a side", extent.width, extent.height);
    // The frame waits once, here: the previous frame must be done before its targets and uniform
    // buffers are reused and before any pass is reconfigured or resized (no pass waits itself).
    gfx::waitFrame(ctx_, frame_);
    // Settings may change between frames (the viewer's toggles); each pass validates its own.
    configure(ctx_, ssao_, settings_.ssao);
    configure(ctx_, ssr_, settings_.ssr);
    if (!(fog_.settings == settings_.fog)) configure(ctx_, fog_, settings_.fog);
    configure(ctx_, rainSim_, settings_.rain);
    configure(ctx_, rainDraw_, settings_.rain);
    resize(ctx_, gbuffer_, extent);
    resize(ctx_, shadow_, extent);
    resize(ctx_, lightingPass_, extent);
    resize(ctx_, ssao_, extent);
    resize(ctx_, ssr_, extent);
    resize(ctx_, fog_, extent);
    resize(ctx_, rainSim_, extent);
    resize(ctx_, rainDraw_, extent);
    resize(ctx_, sky_, extent);
    resize(ctx_, compose_, extent);
    resize(ctx_, tonemap_, extent);
    extent_ = extent;

    updateSky(camera, light);

    const float aspect = float(extent.width) / float(extent.height);
    const mat4 viewProj = camera.projection(aspect) * camera.view();
    const vec3 toLight = glm::normalize(light.lightDirection);
    cascades_ = fitCascades(camera, aspect, toLight, scene_.bounds, settings_.cascades);

    shared::LightingConstants& L = lighting_;
    L = {};
    L.invViewProj = glm::inverse(viewProj);
    L.camera = vec4(camera.position, 0.0f);
    L.lightDirection = vec4(toLight, settings_.shadows ? 1.0f : 0.0f);
    L.lightIrradiance = vec4(light.lightIrradiance, 0.0f);
    for (int i = 0; i < 6; ++i) L.sky[i] = vec4(ambient_[size_t(i)], 0.0f);
    L.shadow =
        vec4(float(shadow_.size), settings_.normalOffsetTexels, settings_.pcf ? 1.0f : 0.0f, 0.0f);
    for (int i = 0; i < 4; ++i) {
        L.cascade[i] = cascades_[size_t(i)].worldToShadow;
        L.cascadeTexel[i] = cascades_[size_t(i)].texelWorldSize;
        L.cascadeFar[i] = cascades_[size_t(i)].splitFar;
    }
    const shared::WorldAoConstants ao = makeWorldAoConstants(worldAo_, settings_.worldAo);
    L.worldAoField = ao.field;
    L.worldAoParams = ao.params;
    L.worldAoSize = glm::ivec4(int(worldAo_.blurred.width), int(worldAo_.blurred.height),
                               settings_.worldAo.enabled ? 1 : 0, 0);
    L.terms = vec4(settings_.direct ? 1.0f : 0.0f, settings_.sky ? 1.0f : 0.0f,
                   settings_.indirect ? 1.0f : 0.0f, light.atmosphere ? 1.0f : 0.0f);

    // Every pass opens its own timer scope(s) and declares its uses (render/pass.h).
    VkCommandBuffer cmd = gfx::beginFrame(ctx_, frame_);
    gfx::timerReset(cmd, timer_);
    recordUploads(cmd, atlas_, &timer_);
    {
        // Wetness masked by rain exposure from the world-AO texture (docs/ssr.md "Wetness").
        shared::GBufferPush push{viewProj,
                                 vec4(camera.position, glm::clamp(light.wetness, 0.0f, 1.0f))};
        setRainExposure(push, worldAo_, settings_.worldAo);
        record(cmd, gbuffer_, scene_, push, &worldAo_.height, &timer_);
    }
    record(cmd, shadow_, scene_, cascades_, &timer_);
    record(cmd, lightingPass_, gbuffer_, shadow_, atlas_, worldAo_, L, probes, &timer_);
    record(cmd, ssao_, gbuffer_, SsaoCamera{viewProj, camera.position}, &timer_);
    record(cmd, ssr_, gbuffer_,
           SsrInputs{&lightingPass_.direct, &lightingPass_.sky, &lightingPass_.indirect, &ssao_.ao},
           SsrView{viewProj, camera.position, ambient_}, &timer_);
    recordFogAndAir(cmd, camera, aspect, light, toLight, L.invViewProj);
    // Rain (docs/rain.md), two passes: one simulation step against this frame's G-buffer, then the
    // streaks into the rain layer, lit by the main light (through its shadow cascades) and sky
    // and fogged by the volume just built; compose lays the layer over the fogged frame. Scopes
    // "rain simulate" and "rain draw".
    RainInputs rainIn;
    rainIn.camera = camera;
    rainIn.aspect = aspect;
    rainIn.intensity = light.rain;
    rainIn.wind = light.wind;
    rainIn.lightDirection = toLight;
    rainIn.lightIrradiance = light.lightIrradiance;
    rainIn.sky = ambient_;
    rainIn.fog = &fog_;
    // The drops' main light through the cascades rendered above (the draw pass declares their
    // read by the streaks' vertex / geometry stage).
    rainIn.shadows = settings_.shadows ? &shadow_ : nullptr;
    rainIn.cascades = settings_.shadows ? &cascades_ : nullptr;
    record(cmd, rainSim_, rainIn, gbuffer_.position, &timer_);
    record(cmd, rainDraw_, rainSim_, gbuffer_.depth, &timer_);
    record(cmd, compose_, gbuffer_, lightingPass_, ssao_.ao, ssr_.ssr, fog_, rainDraw_.target, sky_,
           &timer_);
    record(cmd, tonemap_, compose_, light.exposure, &timer_);
    gfx::submitFrame(ctx_, frame_);
    gfx::waitFrame(ctx_, frame_);

    timings_.clear();
    // The sky's LUT passes ran in their own submission before the frame, when they ran at all.
    if (skyUpdated_)
        for (auto& [name, ms] : sky_.timings) timings_.push_back({name, ms});
    for (auto& [name, ms] : gfx::timerResults(ctx_, timer_)) timings_.push_back({name, ms});
}

ImageF FrameRenderer::readLayer(Layer layer) {
    const gfx::Image* image = nullptr;
    switch (layer) {
    case Layer::Direct:
        image = &lightingPass_.direct;
        break;
    case Layer::Sky:
        image = &lightingPass_.sky;
        break;
    case Layer::Indirect:
        image = &lightingPass_.indirect;
        break;
    case Layer::Combined:
        image = &compose_.combined;
        break;
    case Layer::Albedo:
        image = &gbuffer_.albedo;
        break;
    case Layer::Normal:
        image = &gbuffer_.normal;
        break;
    case Layer::Position:
        image = &gbuffer_.position;
        break;
    case Layer::Ssao:
        image = &ssao_.ao;
        break;
    case Layer::CombinedSsao:
        image = &compose_.lit;
        break;
    case Layer::Ssr:
        image = &ssr_.ssr;
        break;
    case Layer::Fog:
        image = &compose_.fog;
        break;
    case Layer::Rain:
        image = &rainDraw_.target;
        break;
    }
    if (!image || !image->image) fail("render: no frame has been rendered yet");
    std::vector<float> values = gfx::readImageFloat(ctx_, *image);
    ImageF out;
    out.width = image->extent.width;
    out.height = image->extent.height;
    out.rgba = std::move(values);
    if (layer == Layer::Albedo)
        for (size_t i = 0; i < out.rgba.size(); ++i)
            if (i % 4 != 3) out.rgba[i] = srgbToLinear(out.rgba[i]);
    return out;
}

Image8 FrameRenderer::readFinal() {
    if (!tonemap_.final.image) fail("render: no frame has been rendered yet");
    Image8 out;
    out.width = tonemap_.final.extent.width;
    out.height = tonemap_.final.extent.height;
    out.rgba = gfx::readImage(ctx_, tonemap_.final);
    return out;
}

} // namespace meridian::render
