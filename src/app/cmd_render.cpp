// `meridian render`: one frame of a baked world at an hour and weather, with its layers and
// timings (docs/renderer.md).
#include "app/cli_checks.h"
#include "app/command.h"
#include "core/error.h"
#include "core/file.h"
#include "core/image.h"
#include "core/log.h"
#include "core/weather.h"
#include "gfx/gfx.h"
#include "gfx/renderdoc.h"
#include "probes/bakefile.h"
#include "render/frame_memory.h"
#include "render/probe_gi.h"
#include "runtime/output.h"
#include "runtime/renderer.h"
#include "tools/bake_world.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>

namespace meridian::app {

namespace {

struct RenderOptions {
    std::string bake;
    double hour = 12.0;
    std::string weather = "clear";
    std::string camera;
    std::string resolution = "1280x720";
    std::string out;
    std::string exr;
    std::string layers;
    std::string stats;
    std::string scene;
    float size = 200.0f;
    uint32_t seed = 1;
    bool gi = true;
    int skyTerm = render::ProbeGiSettings::kDefaultProbeSky; // shared::kProbeSky*
    float exposure = 1.0f;
    uint32_t shadowMapSize = 1024;
    render::WorldAoSettings worldAo;
    uint32_t frames = 1;
    std::string ssao = "full";
    bool ssr = true;
    bool fog = true;
    std::string fogFroxels = "160x90x64";
    float fogRange = 100.0f;
    std::optional<float> fogAnisotropy;
    bool rain = true;
    std::string rainPath; // "" = the default (docs/rain.md)
    bool validation = false;
    std::string memoryLimit; // "" = half the physical memory
    std::string renderdoc;   // --renderdoc-capture FILE.rdc
};

VkExtent2D parseResolution(const std::string& text) {
    const auto [w, h] = parseExtent2(text, "--resolution", 8192);
    return {w, h};
}

// --renderdoc-capture FILE.rdc: checked as an output, then RenderDoc is loaded; it hooks Vulkan
// through its layer, so this comes before the instance exists (gfx/renderdoc.h). Null when not
// asked for.
std::unique_ptr<gfx::RenderDocCapture> loadCapture(const std::string& file) {
    if (file.empty()) return nullptr;
    checkOutputFile(file, "--renderdoc-capture");
    if (std::filesystem::path(file).extension() != ".rdc")
        throw CLI::ValidationError("--renderdoc-capture",
                                   fmt::format("'{}' must end in .rdc", file));
    return gfx::RenderDocCapture::load();
}

int runRender(const RenderOptions& o, bool sceneGiven) {
    // Every usage error before any work: the values, then the places the outputs go.
    const VkExtent2D extent = parseResolution(o.resolution);
    if (!std::isfinite(o.hour)) throw CLI::ValidationError("--time", "must be a finite hour");
    render::Camera camera;
    try {
        if (!o.camera.empty()) camera = render::parseCamera(o.camera);
    } catch (const Error& e) {
        throw CLI::ValidationError(e.what()); // the message names --camera
    }
    unsigned fx = 0, fy = 0, fz = 0;
    parseExtent3(o.fogFroxels, "--fog-froxels", 512, fx, fy, fz);
    checkOutputFile(o.out, "--out");
    checkOutputFile(o.exr, "--exr");
    checkOutputFile(o.stats, "--stats");
    checkOutputFolder(o.layers, "--layers");
    const double limit = memoryLimitBytes(o.memoryLimit);
    const std::unique_ptr<gfx::RenderDocCapture> capture = loadCapture(o.renderdoc);

    runtime::RendererSettings settings;
    settings.frame.cascades.mapSize = o.shadowMapSize;
    settings.frame.worldAo = o.worldAo;
    settings.frame.ssao.enabled = o.ssao != "off";
    settings.frame.ssao.halfResolution = o.ssao == "half";
    settings.frame.ssr.enabled = o.ssr;
    settings.frame.fog.enabled = o.fog;
    settings.frame.fog.width = fx;
    settings.frame.fog.height = fy;
    settings.frame.fog.slices = fz;
    settings.frame.fog.range = o.fogRange;
    settings.frame.fog.anisotropy = o.fogAnisotropy;
    render::validate(settings.frame.fog); // names the field and its range
    settings.frame.rain.enabled = o.rain;
    if (!o.rainPath.empty()) settings.frame.rain.path = render::parseRainRenderPath(o.rainPath);
    settings.probes.enabled = o.gi;
    settings.probes.sky = o.skyTerm;
    // Bounded memory: a resolution, froxel volume or shadow map size over the budget is refused
    // before any work (docs/renderer.md "Memory budget").
    render::checkFrameMemory(settings.frame, extent, limit, "render");

    // Every sector is checked before anything is rendered, not only those the camera streams: a
    // damaged file is refused whole (one sector in memory at a time, mbake.h).
    probes::BakeReader(o.bake).verifySectors();
    // The bake names its world; --scene, when given, must be that world.
    auto source = std::make_unique<runtime::FileSectorSource>(o.bake);
    std::optional<scene::SceneSpec> requested;
    if (sceneGiven) requested = scene::SceneSpec{o.scene, o.size, o.seed};
    auto world = std::make_shared<World>(tools::loadBakeWorld(source->world(), o.bake, requested));
    const WeatherPreset preset = loadWeather(o.weather);

    gfx::ContextDesc desc{.validation = o.validation};
    // The capture reads pass by pass: every timer scope is a debug label (gfx/timer.h).
    if (capture) desc.instanceExtensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    gfx::ContextPtr ctx;
    try {
        ctx = gfx::createContext(desc);
    } catch (const Error& e) {
        if (!capture) throw;
        // RenderDoc's layer sits between the program and the driver and may offer less than the
        // driver does (RenderDoc 1.24 reports lavapipe as Vulkan 1.2: docs/renderer.md).
        fail("renderdoc: with RenderDoc's capture layer active, {}", e.what());
    }
    auto renderer = runtime::Renderer::create(*ctx, world, std::move(source), settings);

    runtime::FrameRequest request;
    request.camera = o.camera.empty() ? runtime::defaultCamera(*world) : camera;
    request.hour = o.hour;
    // A version-2 preset follows the sun's elevation at the bake's place and date; a version-1
    // (clock-keyed) one used far from where it was tuned gets a warning (docs/sun-and-weather.md).
    const GeoLocation& where = renderer->source().location();
    if (const std::string warning = clockKeyedWarning(preset, where); !warning.empty())
        logWarn("{}", warning);
    request.weather = evaluate(preset, o.hour, where);
    runtime::FrameOptions options;
    options.width = extent.width;
    options.height = extent.height;
    options.layers = !o.layers.empty();
    options.readHdr = !o.exr.empty() || options.layers;
    options.exposureScale = o.exposure;
    // --frames N: the same view N times, so that the SSAO kernel rotation (0, 120, 240 degrees)
    // and the SSAO / SSR jitter advance and SSAO accumulates, and the rain (docs/rain.md) falls,
    // splashes and moves on N steps; only the last frame is read back and written.
    runtime::FrameOptions warmUp = options;
    warmUp.layers = false;
    warmUp.readHdr = false;
    for (uint32_t f = 1; f < o.frames; ++f) renderer->renderFrame(request, warmUp);
    if (capture) capture->start(ctx->instance);
    const runtime::FrameOutput frame = renderer->renderFrame(request, options);
    if (capture) capture->end(ctx->instance, o.renderdoc);
    if (o.validation && gfx::validationMessageCount(*ctx) != 0)
        fail("render: the validation layer reported {} message(s)",
             gfx::validationMessageCount(*ctx));

    writePng(o.out, frame.final);
    if (!o.exr.empty()) writeExr(o.exr, frame.combined);
    if (frame.layers) runtime::writeLayers(o.layers, *frame.layers, frame.stats.exposure);
    if (!o.stats.empty()) {
        nlohmann::json j = runtime::statsJson(frame.stats);
        j["bake"] = o.bake;
        j["hour"] = o.hour;
        j["weather"] = preset.name;
        j["frames"] = o.frames;
        j["ssao"] = o.ssao;
        j["ssr"] = o.ssr;
        j["fog"] = {{"enabled", o.fog}, {"froxels", o.fogFroxels}, {"range_m", o.fogRange}};
        j["rain_enabled"] = o.rain;
        j["camera"] = {
            {"position",
             {request.camera.position.x, request.camera.position.y, request.camera.position.z}},
            {"target",
             {request.camera.target.x, request.camera.target.y, request.camera.target.z}}};
        writeFileAtomic(o.stats, j.dump(2) + "\n");
    }
    logInfo("render: {}x{} at {:.2f} h ({}), {:.1f} ms GPU, {} sectors resident -> {}",
            extent.width, extent.height, o.hour, preset.name, frame.stats.gpuTotalMs,
            frame.stats.sectorsResident, o.out);
    return 0;
}

} // namespace

MERIDIAN_COMMAND(
    render, "Render one frame of a baked world (layers, EXR, GPU timings)", [](CLI::App& cmd) {
        auto o = std::make_shared<RenderOptions>();
        cmd.add_option("--bake", o->bake, "The .mbake file (it names its world)")->required();
        cmd.add_option("--time", o->hour, "Hour of the day, 0..24")
            ->required()
            ->check(CLI::Range(0.0, 24.0));
        cmd.add_option("--weather", o->weather, "Weather preset name or a preset .json file")
            ->capture_default_str();
        cmd.add_option("--camera", o->camera,
                       "X,Y,Z:TX,TY,TZ camera position and target in metres "
                       "(default: a view of the world's centre)");
        cmd.add_option("--resolution", o->resolution, "WIDTHxHEIGHT")->capture_default_str();
        cmd.add_option("--out", o->out, "Output PNG (8-bit sRGB)")->required();
        cmd.add_option("--exr", o->exr, "Also write the linear HDR image as EXR");
        cmd.add_option("--layers", o->layers,
                       "Folder for the layer decomposition and contact sheet");
        cmd.add_option("--stats", o->stats, "Write timings and counts as JSON");
        auto* scene =
            cmd.add_option("--scene", o->scene, "town or a .gltf/.glb: must be the bake's world");
        cmd.add_option("--size", o->size, "Town size in metres (with --scene town)")
            ->check(CLI::Range(40.0f, 5000.0f));
        cmd.add_option("--seed", o->seed, "Town seed (with --scene town)");
        cmd.add_option("--exposure", o->exposure, "Exposure multiplier on top of the weather's")
            ->check(CLI::Range(1e-4f, 1e4f));
        cmd.add_flag("!--no-gi", o->gi, "Probe GI off (the neutral colour instead)");
        cmd.add_option("--sky-term", o->skyTerm,
                       "The sky light: ao (world AO x ambient cube, the seed's), probe (the "
                       "probes' sky sets, world AO beyond them) or refined (probe x AO / AO at "
                       "the probes); docs/renderer.md, \"The sky in the probes\"")
            ->transform(CLI::CheckedTransformer(
                std::map<std::string, int>{{"ao", shared::kProbeSkyOff},
                                           {"probe", shared::kProbeSkyAlone},
                                           {"refined", shared::kProbeSkyRefined}},
                CLI::ignore_case))
            ->capture_default_str();
        cmd.add_option("--shadow-map-size", o->shadowMapSize,
                       "Texels per side of each of the 4 cascades")
            ->check(CLI::Range(64u, 8192u))
            ->capture_default_str();
        cmd.add_option("--worldao-offset", o->worldAo.normalOffset,
                       "World AO: lookup offset along the normal's XY (m)")
            ->check(CLI::Range(0.0f, 50.0f))
            ->capture_default_str();
        cmd.add_option("--worldao-bias", o->worldAo.bias,
                       "World AO: depth below the blurred height before occlusion (m)")
            ->check(CLI::Range(-50.0f, 50.0f))
            ->capture_default_str();
        cmd.add_option("--worldao-falloff", o->worldAo.falloff,
                       "World AO: depth of full occlusion (m)")
            ->check(CLI::Range(0.01f, 500.0f))
            ->capture_default_str();
        cmd.add_option("--worldao-strength", o->worldAo.strength,
                       "World AO: occlusion at full depth, 0..1")
            ->check(CLI::Range(0.0f, 1.0f))
            ->capture_default_str();
        cmd.add_option("--frames", o->frames,
                       "Render the view N times (SSAO accumulates, jitter advances, rain falls N "
                       "steps); write the last")
            ->check(CLI::Range(1u, 1024u))
            ->capture_default_str();
        cmd.add_option("--ssao", o->ssao, "SSAO resolution: full, half or off")
            ->check(CLI::IsMember({"full", "half", "off"}))
            ->capture_default_str();
        cmd.add_flag("!--no-ssr", o->ssr, "Screen-space reflections off");
        cmd.add_flag("!--no-fog", o->fog, "Volumetric fog off (docs/fog.md)");
        cmd.add_option("--fog-froxels", o->fogFroxels,
                       "Fog volume WIDTHxHEIGHTxSLICES (each 1..512)")
            ->capture_default_str();
        cmd.add_option("--fog-range", o->fogRange, "View depth the fog volume covers (m)")
            ->check(CLI::Range(1.0f, 5000.0f))
            ->capture_default_str();
        cmd.add_option("--fog-anisotropy", o->fogAnisotropy,
                       "Henyey-Greenstein g of the fog (default: the weather's)")
            ->check(CLI::Range(-0.99f, 0.99f));
        cmd.add_flag("!--no-rain", o->rain, "GPU rain off (docs/rain.md)");
        cmd.add_option(
               "--rain-path", o->rainPath,
               "Rain streaks by geometry shader or instancing (default: gs where supported)")
            ->check(CLI::IsMember({"gs", "instanced"}));
        cmd.add_option("--memory-limit", o->memoryLimit,
                       "Refuse a resolution, froxel volume or shadow map size whose estimated "
                       "memory is over this (BYTES or e.g. 8G; default: half the physical memory)");
        cmd.add_flag("--validation", o->validation,
                     "Enable the Vulkan validation layer; any message is an error");
        cmd.add_option("--renderdoc-capture", o->renderdoc,
                       "Capture the (last) frame with RenderDoc into FILE.rdc (needs RenderDoc's "
                       "library, Debian: librenderdoc)");
        return [o, scene] { return runRender(*o, scene->count() > 0); };
    });

} // namespace meridian::app
