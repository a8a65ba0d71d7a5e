#include "runtime/renderer.h"

#include "core/error.h"
#include "probes/lights.h"
#include "render/frame_lighting.h"
#include "shaders/shared/tonemap.h"

namespace meridian::runtime {

// Forwards the streamer's uploads to the GPU probe atlas.
class Renderer::AtlasSink final : public SectorSink {
  public:
    explicit AtlasSink(render::ProbeAtlas& atlas) : atlas_(atlas) {}
    void uploadSector(int slot, const probes::Sector& sector) override {
        render::uploadSector(atlas_, slot, sector);
    }
    void clearSlot(int slot) override { render::clearSlot(atlas_, slot); }

  private:
    render::ProbeAtlas& atlas_;
};

std::unique_ptr<Renderer> Renderer::create(gfx::Context& ctx, std::shared_ptr<const World> world,
                                           std::unique_ptr<SectorSource> source,
                                           const RendererSettings& settings) {
    if (!world) fail("renderer: no world");
    if (!source) fail("renderer: no bake to stream probes from");
    std::unique_ptr<Renderer> r(new Renderer());
    r->ctx_ = &ctx;
    r->world_ = std::move(world);
    r->source_ = std::move(source);
    const FlatScene flat = flatten(*r->world_);
    const auto& bs = r->source_->settings();
    r->frame_ = std::make_unique<render::FrameRenderer>(ctx, *r->world_, flat, r->source_->maps(),
                                                        bs.sectorProbes, uint32_t(bs.times.size()),
                                                        settings.frame, bs.layers);
    r->sink_ = std::make_unique<AtlasSink>(r->frame_->atlas());
    r->runtime_ = std::make_unique<WorldRuntime>(*r->source_, *r->sink_, settings.probes);
    return r;
}

Renderer::~Renderer() = default;

render::FrameLighting Renderer::lightingFor(double hour, const WeatherState& weather,
                                            float exposureScale) const {
    // The bake's own light when it was art-directed (probes/lights.h), else the sky model's.
    const MainLight light = probes::lightAtHour(source_->lights(), source_->settings().times,
                                                source_->location(), hour);
    return render::frameLighting(light, hour, weather, exposureScale);
}

FrameOutput Renderer::renderFrame(const FrameRequest& request, const FrameOptions& options) {
    if (!std::isfinite(request.hour)) fail("render: hour {} is not a number", request.hour);
    if (!(options.exposureScale > 0.0f))
        fail("render: exposure scale {} must be > 0", options.exposureScale);
    const render::FrameLighting lighting =
        lightingFor(request.hour, request.weather, options.exposureScale);
    runtime_->update(request.camera.position, request.hour, lighting.lightIrradiance);
    frame_->render(request.camera, {options.width, options.height}, lighting,
                   runtime_->constants());

    FrameOutput out;
    out.final = frame_->readFinal();
    const bool needHdr = options.readHdr || options.layers;
    if (needHdr) out.combined = frame_->readLayer(render::Layer::Combined);
    if (options.layers) {
        FrameLayers layers;
        layers.direct = frame_->readLayer(render::Layer::Direct);
        layers.sky = frame_->readLayer(render::Layer::Sky);
        layers.indirect = frame_->readLayer(render::Layer::Indirect);
        layers.combined = out.combined;
        layers.final = out.combined;
        for (size_t i = 0; i < layers.final.rgba.size(); i += 4) {
            vec3 c = shared::toneMap(
                vec3(out.combined.rgba[i], out.combined.rgba[i + 1], out.combined.rgba[i + 2]),
                lighting.exposure);
            layers.final.rgba[i] = c.x;
            layers.final.rgba[i + 1] = c.y;
            layers.final.rgba[i + 2] = c.z;
            layers.final.rgba[i + 3] = 1.0f;
        }
        // Alpha channels of the lighting layers hold masks; the images carry opaque alpha.
        for (ImageF* img : {&layers.direct, &layers.sky, &layers.indirect})
            for (size_t i = 3; i < img->rgba.size(); i += 4) img->rgba[i] = 1.0f;
        layers.combinedSsao = frame_->readLayer(render::Layer::CombinedSsao);
        layers.ssao = frame_->readLayer(render::Layer::Ssao);
        for (size_t i = 0; i < layers.ssao.rgba.size(); i += 4) {
            layers.ssao.rgba[i + 1] = layers.ssao.rgba[i + 2] = layers.ssao.rgba[i];
            layers.ssao.rgba[i + 3] = 1.0f;
        }
        // The SSR target holds the reflected radiance and the reflectance a; compose blends
        // combined = (1 - a) lit + a rgb, so the layer shows what is reflected, a * rgb.
        layers.ssr = frame_->readLayer(render::Layer::Ssr);
        for (size_t i = 0; i < layers.ssr.rgba.size(); i += 4)
            for (int c = 0; c < 3; ++c) layers.ssr.rgba[i + size_t(c)] *= layers.ssr.rgba[i + 3];
        layers.albedo = frame_->readLayer(render::Layer::Albedo);
        layers.normal = frame_->readLayer(render::Layer::Normal);
        const ImageF position = frame_->readLayer(render::Layer::Position);
        layers.distance = position;
        for (size_t i = 0; i < position.rgba.size(); i += 4) {
            float d = position.rgba[i + 3];
            layers.distance.rgba[i] = layers.distance.rgba[i + 1] = layers.distance.rgba[i + 2] = d;
            layers.distance.rgba[i + 3] = 1.0f;
        }
        for (size_t i = 3; i < layers.albedo.rgba.size(); i += 4) layers.albedo.rgba[i] = 1.0f;
        const ImageF fog = frame_->readLayer(render::Layer::Fog);
        layers.fogTransmittance = fog;
        layers.fogInscatter = fog;
        for (size_t i = 0; i < fog.rgba.size(); i += 4) {
            float* t = &layers.fogTransmittance.rgba[i];
            t[0] = t[1] = t[2] = fog.rgba[i + 3];
            t[3] = layers.fogInscatter.rgba[i + 3] = 1.0f;
        }
        layers.rain = frame_->readLayer(render::Layer::Rain);
        out.layers = std::move(layers);
    }

    FrameStats& s = out.stats;
    s.width = options.width;
    s.height = options.height;
    s.device = gfx::describeDevice(ctx_->info);
    s.gpuMs = frame_->timings();
    for (const auto& t : s.gpuMs) s.gpuTotalMs += t.ms;
    const RuntimeStats& rs = runtime_->stats();
    s.sectorsResident = rs.streamer.resident;
    s.sectorsUploaded = rs.streamer.uploadedThisFrame;
    s.sectorReadsTotal = rs.streamer.totalReads;
    s.runtimeUpdateMs = rs.updateMs;
    s.timeBlend = runtime_->timeBlend();
    s.exposure = lighting.exposure;
    s.lightDirection = lighting.lightDirection;
    s.lightIrradiance = lighting.lightIrradiance;
    s.rain = frame_->rainStats();
    s.rainPath = render::rainRenderPathName(frame_->rainDraw().path);
    return out;
}

render::Camera defaultCamera(const World& world) {
    const Aabb b = world.bounds();
    render::Camera cam;
    if (!b.valid()) return cam;
    const vec3 c = b.center();
    const float side = std::max(b.extent().x, b.extent().y);
    // About 40 m from the target (within the streamed 5 x 5 sectors for the default 32 m
    // sectors), up at 3/4 view height so streets and roofs both show; smaller worlds scale down.
    const float dist = std::min(40.0f, 0.45f * side);
    const float ground = b.min.z + 0.1f * b.extent().z;
    cam.target = vec3(c.x, c.y, ground + 2.0f);
    cam.position = cam.target + vec3(-0.6f * dist, -0.8f * dist, 0.45f * dist);
    // Above everything in the world, so that the eye never lands inside or against a building
    // (the view then looks down over the roofs into the streets around the target).
    cam.position.z = std::max(cam.position.z, b.max.z + 3.0f);
    cam.farZ = std::max(1500.0f, 3.0f * side);
    return cam;
}

} // namespace meridian::runtime
