// The runtime renderer: the public C++ API that `meridian render`, `meridian demo` and the
// benchmarks use (docs/renderer.md, "API"). One Renderer per world and bake:
//
//   auto ctx = gfx::createContext({});
//   auto renderer = runtime::Renderer::create(*ctx, world, std::make_unique<FileSectorSource>(p));
//   runtime::FrameRequest request{.camera = cam, .hour = 10.5, .weather = evaluate(preset, 10.5)};
//   runtime::FrameOutput out = renderer->renderFrame(request, {.width = 1280, .height = 720});
//   writePng("frame.png", out.final);
//
// Each renderFrame() runs the per-frame runtime update on the CPU (sector streaming, time
// blending, probe constants: runtime/world_runtime.h), then the GPU frame (render/frame.h), and
// reads back what the options ask for.
#pragma once

#include "core/image.h"
#include "core/sun.h"
#include "core/weather.h"
#include "render/frame.h"
#include "runtime/world_runtime.h"

#include <memory>
#include <optional>

namespace meridian::runtime {

struct RendererSettings {
    render::FrameSettings frame;
    render::ProbeGiSettings probes;
};

struct FrameRequest {
    render::Camera camera;
    double hour = 12.0;
    WeatherState weather; // evaluate(preset, hour) for the usual case
};

struct FrameOptions {
    uint32_t width = 1280;
    uint32_t height = 720;
    bool layers = false;        // read back every layer (FrameOutput::layers)
    bool readHdr = true;        // read back the combined HDR image (FrameOutput::combined)
    float exposureScale = 1.0f; // on top of the weather's exposure
};

// The image decomposition (docs/renderer.md, "meridian render"); linear float RGBA each.
struct FrameLayers {
    ImageF direct;       // sun/moon light with its shadow
    ImageF sky;          // sky light times world AO ("sky_worldao")
    ImageF indirect;     // probe GI
    ImageF combined;     // the composed HDR image that is tone mapped (reflections blended in)
    ImageF combinedSsao; // direct + SSAO x (sky + indirect), before reflections ("combined_ssao")
    ImageF ssao;         // r = g = b = SSAO (1: unoccluded)
    ImageF ssr;          // reflected radiance x reflectance (what SSR adds); a = reflectance
    ImageF final;        // display-linear: tone-mapped, before the sRGB curve
    ImageF albedo;
    ImageF normal;   // xyz world normal (a = roughness)
    ImageF distance; // metres from the camera in rgb (0 where there is no geometry)
    // What compose's fog apply used at each pixel (docs/fog.md): the transmittance from the
    // camera to the surface (grey rgb) and the in-scattered radiance added (rgb).
    ImageF fogTransmittance;
    ImageF fogInscatter;
    // The rain layer (docs/rain.md): the streaks' premultiplied, fogged radiance; a coverage.
    ImageF rain;
};

struct FrameStats {
    uint32_t width = 0, height = 0;
    std::string device;
    std::vector<render::PassTiming> gpuMs; // per pass, timestamp queries
    double gpuTotalMs = 0.0;
    int sectorsResident = 0;
    int sectorsUploaded = 0; // this frame
    uint64_t sectorReadsTotal = 0;
    double runtimeUpdateMs = 0.0; // CPU time of the per-frame runtime update
    shared::TimeBlend timeBlend{0, 0, 0.0f};
    float exposure = 1.0f;
    vec3 lightDirection{0.0f};
    vec3 lightIrradiance{0.0f};
    render::RainStats rain; // drops simulated and drawn (docs/rain.md)
    std::string rainPath;   // the streak path: "gs" or "instanced"
};

struct FrameOutput {
    Image8 final;    // 8-bit sRGB, what the screen shows
    ImageF combined; // linear HDR (when FrameOptions::readHdr)
    std::optional<FrameLayers> layers;
    FrameStats stats;
};

class Renderer {
  public:
    // `world` must be the world the bake belongs to (the caller checks identity; the command line
    // does). The source supplies the sectors; the renderer keeps both.
    static std::unique_ptr<Renderer> create(gfx::Context& ctx, std::shared_ptr<const World> world,
                                            std::unique_ptr<SectorSource> source,
                                            const RendererSettings& settings = {});
    ~Renderer();

    FrameOutput renderFrame(const FrameRequest& request, const FrameOptions& options = {});

    // The lighting the frame uses for an hour and weather (main light from the bake's place and
    // date: core/sun.h mainLight; colours from the weather).
    render::FrameLighting lightingFor(double hour, const WeatherState& weather,
                                      float exposureScale = 1.0f) const;

    render::FrameRenderer& frame() { return *frame_; }
    WorldRuntime& runtime() { return *runtime_; }
    SectorSource& source() { return *source_; }
    const World& world() const { return *world_; }

  private:
    Renderer() = default;
    class AtlasSink;
    gfx::Context* ctx_ = nullptr;
    std::shared_ptr<const World> world_;
    std::unique_ptr<SectorSource> source_;
    std::unique_ptr<render::FrameRenderer> frame_;
    std::unique_ptr<SectorSink> sink_;
    std::unique_ptr<WorldRuntime> runtime_;
};

// A good default view of a world: from the south-west, a little above the roofs, looking at the
// centre of the world from close enough that the probes around it are streamed in.
render::Camera defaultCamera(const World& world);

} // namespace meridian::runtime
