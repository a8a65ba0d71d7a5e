// `meridian demo`: the main job of `make demo` (docs/demo.md). Bakes the default town (or reuses
// the cached bake), renders it from several cameras over the day and under several weathers, the
// layer decomposition, GI on/off pairs and a time-lapse strip, draws the probe placement map and
// writes everything with one self-contained HTML report, DIR/index.html.
#include "app/command.h"
#include "app/demo_bake.h"
#include "app/demo_cameras.h"
#include "app/demo_images.h"
#include "app/demo_placement.h"
#include "app/demo_report.h"
#include "core/error.h"
#include "core/file.h"
#include "core/log.h"
#include "core/progress.h"
#include "core/weather.h"
#include "gfx/context.h"
#include "runtime/renderer.h"
#include "shaders/shared/tonemap.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace meridian::app {

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct DemoOptions {
    std::string out = "demo-out";
    std::string resolution; // "" = the plan's default
    bool quick = false;
    bool validation = false;
    std::vector<std::string> weathers;
};

struct Extent {
    uint32_t width = 0, height = 0;
};

// "WxH" with both sides in 16..8192 (CLI11 check: "" when good, else the message).
std::string resolutionProblem(const std::string& text) {
    unsigned w = 0, h = 0;
    char x = 0, extra = 0;
    if (std::sscanf(text.c_str(), "%u%c%u%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X'))
        return fmt::format("'{}' is not WIDTHxHEIGHT (e.g. 480x270)", text);
    if (w < 16 || h < 16 || w > 8192 || h > 8192)
        return fmt::format("resolution {}x{}: each side must be between 16 and 8192", w, h);
    return {};
}

Extent parseResolution(const std::string& text) {
    Extent e;
    char x = 0;
    std::sscanf(text.c_str(), "%u%c%u", &e.width, &x, &e.height);
    return e;
}

// Everything the run renders. The full plan fits the 10-minute budget of `make demo` on a
// 2-core machine with lavapipe (docs/demo.md gives the measured times); --quick is the same
// pipeline on a small town at thumbnail size, for tests.
struct Plan {
    bool quick = false;
    TownParams town;
    Extent view;  // the grid of views
    Extent hero;  // the decomposition and its final image
    Extent pair;  // GI on/off pairs
    Extent strip; // time-lapse frames
    std::vector<double> hours;
    std::vector<std::string> weathers;
    std::vector<double> stripHours;
    std::vector<std::pair<std::string, double>> giViews; // camera name, hour (clear weather)
    std::string heroCamera;
    double heroHour = 16.5;
    std::string stripCamera;
    // Frames rendered per picture, the last one written: SSAO accumulates its three kernel
    // rotations (docs/ssao.md), the fog's temporal filter settles and the rain falls.
    int framesPerPicture = 3;
};

Plan makePlan(const DemoOptions& o) {
    Plan p;
    p.quick = o.quick;
    if (o.quick) {
        p.framesPerPicture = 1;
        p.town = {1, 120.0f};
        p.view = {160, 90};
        p.hero = {320, 180};
        p.pair = {160, 90};
        p.strip = {128, 72};
        p.hours = {6.0, 12.0, 19.5};
        p.weathers = {"clear", "overcast"};
        p.stripHours = {6.0, 9.0, 12.0, 18.0, 19.5, 21.0};
        p.giViews = {{"street", 12.0}};
    } else {
        p.town = {1, 200.0f};
        p.view = {480, 270};
        p.hero = {960, 540};
        p.pair = {640, 360};
        p.strip = {240, 135};
        // The 8 baked hours and two between them (dawn and dusk, where the time blend works
        // hardest).
        p.hours = {0.0, 3.0, 6.0, 7.5, 9.0, 12.0, 15.0, 18.0, 19.5, 21.0};
        p.weathers = {"clear", "overcast", "rain", "fog"};
        p.stripHours = {0.0, 4.5, 5.5, 6.5, 8.0, 10.0, 12.0, 14.0, 16.0, 17.5, 18.5, 19.5, 21.0};
        p.giViews = {{"street", 10.5}, {"plaza", 16.5}, {"harbour", 8.0}, {"street", 17.5}};
    }
    if (!o.resolution.empty()) p.view = parseResolution(o.resolution);
    if (!o.weathers.empty()) p.weathers = o.weathers;
    p.heroCamera = "plaza";
    p.stripCamera = "harbour";
    return p;
}

std::string hourLabel(double hour) {
    const int minutes = int(std::lround(hour * 60.0)) % (24 * 60);
    return fmt::format("{:02}:{:02}", minutes / 60, minutes % 60);
}
std::string hourFile(double hour) {
    const int minutes = int(std::lround(hour * 60.0)) % (24 * 60);
    return fmt::format("{:02}{:02}", minutes / 60, minutes % 60);
}

std::string bytesText(uint64_t bytes) {
    if (bytes >= (uint64_t(1) << 20)) return fmt::format("{:.2f} MiB", double(bytes) / (1 << 20));
    if (bytes >= 1024) return fmt::format("{:.1f} KiB", double(bytes) / 1024);
    return fmt::format("{} B", bytes);
}

// Per-frame figures summed over the run.
struct FrameTotals {
    int frames = 0;
    double wallMs = 0.0; // renderFrame() wall time, read-backs included
    double gpuMs = 0.0;  // sum of the timestamped passes
    double runtimeMaxMs = 0.0;
    double runtimeSumMs = 0.0;
    uint64_t pixels = 0;
    std::vector<std::string> passOrder;
    std::map<std::string, double> passMs;

    void add(const runtime::FrameStats& s, double wall) {
        ++frames;
        wallMs += wall;
        gpuMs += s.gpuTotalMs;
        runtimeMaxMs = std::max(runtimeMaxMs, s.runtimeUpdateMs);
        runtimeSumMs += s.runtimeUpdateMs;
        pixels += uint64_t(s.width) * s.height;
        for (const render::PassTiming& t : s.gpuMs) {
            if (!passMs.count(t.name)) passOrder.push_back(t.name);
            passMs[t.name] += t.ms;
        }
    }
};

// Linear radiance -> 8-bit sRGB through the frame's own tone curve and exposure, so a layer
// shows what it contributes to the final image.
Image8 toneMapped(const ImageF& layer, float exposure) {
    ImageF t = layer;
    for (size_t i = 0; i < t.rgba.size(); i += 4) {
        const vec3 c = shared::toneMap(vec3(t.rgba[i], t.rgba[i + 1], t.rgba[i + 2]), exposure);
        t.rgba[i] = c.x;
        t.rgba[i + 1] = c.y;
        t.rgba[i + 2] = c.z;
        t.rgba[i + 3] = 1.0f;
    }
    return toSrgb8(t);
}

// Data layers are shown as values, not as light: no tone curve, no sRGB transfer.
template <typename Map>
Image8 rawImage(const ImageF& layer, Map map) {
    Image8 out = makeImage8(layer.width, layer.height);
    for (size_t i = 0, n = size_t(layer.width) * layer.height; i < n; ++i)
        for (int c = 0; c < 3; ++c)
            out.rgba[i * 4 + c] =
                uint8_t(std::lround(std::clamp(map(layer.rgba[i * 4 + c]), 0.0f, 1.0f) * 255.0f));
    return out;
}

class Demo {
  public:
    Demo(DemoOptions o) : opts_(std::move(o)), plan_(makePlan(opts_)), dir_(opts_.out) {}
    int run();

  private:
    void phase(const std::string& name, double seconds) { phases_.push_back({name, seconds, ""}); }
    void writeImage(const std::string& relative, const Image8& image) {
        writePng(dir_ / relative, image);
        ++imagesWritten_;
    }
    runtime::FrameOutput render(const render::Camera& camera, double hour,
                                const std::string& weather, Extent size, bool layers);
    const DemoCamera& camera(const std::string& name) const;
    const WeatherPreset& weather(const std::string& name);

    void renderViews();
    void renderHero();
    void renderGiPairs();
    void renderStrip();
    void writeReport(const PlacementMap& map);

    DemoOptions opts_;
    Plan plan_;
    std::filesystem::path dir_;
    Clock::time_point start_ = Clock::now();
    std::vector<Bar> phases_;
    int imagesWritten_ = 0;

    DemoWorld world_;
    DemoBake bake_;
    std::vector<DemoCamera> cameras_;
    std::map<std::string, WeatherPreset> presets_;
    gfx::ContextPtr ctx_;
    std::unique_ptr<runtime::Renderer> renderer_;
    FrameTotals totals_;
    std::string device_;

    // What the report shows, by section.
    std::map<std::string, std::map<std::string, std::vector<std::pair<double, std::string>>>>
        views_; // weather -> camera -> (hour, file)
    std::string heroFile_, sheetFile_, hdrFile_;
    std::vector<std::pair<std::string, std::string>> layerFiles_; // label, file
    struct GiPair {
        std::string camera;
        double hour;
        std::string off, on, indirect;
        double indirectShare = 0.0; // probe GI / combined light, luminance over the geometry
        double meanDiff = 0.0;      // mean |on - off| of the 8-bit images, all channels
    };
    std::vector<GiPair> giPairs_;
    std::string stripFile_;
    render::Camera heroCam_;
};

const DemoCamera& Demo::camera(const std::string& name) const {
    for (const DemoCamera& c : cameras_)
        if (c.name == name) return c;
    return cameras_.front();
}

const WeatherPreset& Demo::weather(const std::string& name) {
    auto it = presets_.find(name);
    if (it == presets_.end()) it = presets_.emplace(name, loadWeather(name)).first;
    return it->second;
}

runtime::FrameOutput Demo::render(const render::Camera& camera, double hour,
                                  const std::string& weatherName, Extent size, bool layers) {
    runtime::FrameRequest request;
    request.camera = camera;
    request.hour = hour;
    request.weather = evaluate(weather(weatherName), hour, renderer_->source().location());
    runtime::FrameOptions options;
    options.width = size.width;
    options.height = size.height;
    options.layers = layers;
    options.readHdr = layers;
    runtime::FrameOptions warmUp = options;
    warmUp.layers = false;
    warmUp.readHdr = false;
    for (int f = 1; f < plan_.framesPerPicture; ++f) {
        const auto t0 = Clock::now();
        runtime::FrameOutput w = renderer_->renderFrame(request, warmUp);
        totals_.add(w.stats, secondsSince(t0) * 1000.0);
    }
    const auto t0 = Clock::now();
    runtime::FrameOutput out = renderer_->renderFrame(request, options);
    totals_.add(out.stats, secondsSince(t0) * 1000.0);
    return out;
}

void Demo::renderViews() {
    const auto t0 = Clock::now();
    std::filesystem::create_directories(dir_ / "views");
    for (const std::string& w : plan_.weathers) {
        for (const DemoCamera& cam : cameras_) {
            const auto tg = Clock::now();
            for (double hour : plan_.hours) {
                const std::string file =
                    fmt::format("views/{}_{}_{}.png", cam.name, w, hourFile(hour));
                writeImage(file, render(cam.camera, hour, w, plan_.view, false).final);
                views_[w][cam.name].push_back({hour, file});
            }
            const double s = secondsSince(tg);
            logInfo("demo: views {} / {}: {} pictures at {}x{} in {:.1f} s ({:.0f} ms per picture)",
                    cam.name, w, plan_.hours.size(), plan_.view.width, plan_.view.height, s,
                    1000.0 * s / double(plan_.hours.size()));
        }
    }
    phase(fmt::format("views ({} pictures, {} frames each)",
                      plan_.hours.size() * cameras_.size() * plan_.weathers.size(),
                      plan_.framesPerPicture),
          secondsSince(t0));
}

void Demo::renderHero() {
    const auto t0 = Clock::now();
    std::filesystem::create_directories(dir_ / "layers");
    heroCam_ = camera(plan_.heroCamera).camera;
    const runtime::FrameOutput out =
        render(heroCam_, plan_.heroHour, "clear", plan_.hero, /*layers=*/true);
    const runtime::FrameLayers& L = *out.layers;
    const float exposure = out.stats.exposure;
    float maxDistance = 1.0f;
    for (size_t i = 0; i < L.distance.rgba.size(); i += 4)
        maxDistance = std::max(maxDistance, L.distance.rgba[i]);
    const float farLog = std::log1p(maxDistance);

    std::vector<LabelledImage> cells;
    auto add = [&](const std::string& label, const std::string& name, Image8 img) {
        const std::string file = "layers/" + name + ".png";
        writeImage(file, img);
        layerFiles_.push_back({label, file});
        cells.push_back({std::move(img), label});
    };
    add("direct (sun/moon + shadow)", "direct", toneMapped(L.direct, exposure));
    add("sky x world AO", "sky_worldao", toneMapped(L.sky, exposure));
    add("indirect (probe GI)", "indirect", toneMapped(L.indirect, exposure));
    add("combined", "combined", toneMapped(L.combined, exposure));
    if (!L.ssao.rgba.empty()) {
        add("ssao", "ssao", rawImage(L.ssao, [](float v) { return v; }));
        add("combined x ssao", "combined_ssao", toneMapped(L.combinedSsao, exposure));
    }
    if (!L.ssr.rgba.empty()) add("ssr (reflected x F)", "ssr", toneMapped(L.ssr, exposure));
    if (!L.fogInscatter.rgba.empty())
        add("fog in-scattering", "fog_inscatter", toneMapped(L.fogInscatter, exposure));
    add("final (tone mapped)", "final", out.final);
    add("albedo", "albedo", toSrgb8(L.albedo));
    add("normal", "normal", rawImage(L.normal, [](float v) { return 0.5f * v + 0.5f; }));
    // Distance on a log scale, near = white, so the street and the far hills both read.
    add("distance (log)", "distance", rawImage(L.distance, [farLog](float d) {
            return d > 0.0f ? 1.0f - std::log1p(d) / farLog : 0.0f;
        }));

    heroFile_ = "hero.png";
    writeImage(heroFile_, out.final);
    hdrFile_ = "hero.exr";
    writeExr(dir_ / hdrFile_, out.combined, ExrPixel::Half);
    // The sheet at half size per cell keeps it about as wide as the hero image times two.
    for (LabelledImage& c : cells)
        c.image = resizeImage(c.image, plan_.hero.width / 2, plan_.hero.height / 2);
    sheetFile_ = "decomposition.png";
    writeImage(sheetFile_, composeSheet(cells, 4,
                                        fmt::format("{} view, {} clear: the terms of the frame",
                                                    plan_.heroCamera, hourLabel(plan_.heroHour)),
                                        4));
    phase("layers + decomposition sheet", secondsSince(t0));
    logInfo("demo: decomposition ({}x{}, {} layers) in {:.1f} s", plan_.hero.width,
            plan_.hero.height, cells.size(), secondsSince(t0));
}

void Demo::renderGiPairs() {
    const auto t0 = Clock::now();
    std::filesystem::create_directories(dir_ / "gi");
    render::ProbeGiSettings& gi = renderer_->runtime().settings();
    for (const auto& [name, hour] : plan_.giViews) {
        const DemoCamera& cam = camera(name);
        GiPair p{cam.name, hour, "", "", ""};
        const std::string stem = fmt::format("gi/{}_{}", cam.name, hourFile(hour));
        gi.enabled = true;
        const runtime::FrameOutput on = render(cam.camera, hour, "clear", plan_.pair, true);
        gi.enabled = false;
        const runtime::FrameOutput off = render(cam.camera, hour, "clear", plan_.pair, false);
        gi.enabled = true;
        const runtime::FrameLayers& L = *on.layers;
        double ind = 0.0, all = 0.0;
        for (size_t i = 0; i < L.indirect.rgba.size(); i += 4) {
            if (!(L.distance.rgba[i] > 0.0f)) continue; // sky
            ind +=
                luminance(vec3(L.indirect.rgba[i], L.indirect.rgba[i + 1], L.indirect.rgba[i + 2]));
            all +=
                luminance(vec3(L.combined.rgba[i], L.combined.rgba[i + 1], L.combined.rgba[i + 2]));
        }
        p.indirectShare = all > 0.0 ? ind / all : 0.0;
        double diff = 0.0;
        for (size_t i = 0; i < on.final.rgba.size(); ++i)
            if (i % 4 != 3) diff += std::abs(int(on.final.rgba[i]) - int(off.final.rgba[i]));
        p.meanDiff = diff / (3.0 * double(on.final.width) * on.final.height);
        Image8 onImg = on.final, offImg = off.final;
        drawLabel(onImg, "GI on", 2);
        drawLabel(offImg, "GI off", 2);
        // The probe term alone at 4x exposure, so its shape is visible next to the pair.
        Image8 indImg = toneMapped(L.indirect, on.stats.exposure * 4.0f);
        drawLabel(indImg, "probe GI x4", 2);
        p.on = stem + "_on.png";
        p.off = stem + "_off.png";
        p.indirect = stem + "_indirect.png";
        writeImage(p.on, onImg);
        writeImage(p.off, offImg);
        writeImage(p.indirect, indImg);
        logInfo("demo: GI pair {} {}: probe GI is {:.1f} % of the light on the geometry; "
                "mean |on - off| {:.2f} / 255",
                cam.name, hourLabel(hour), 100.0 * p.indirectShare, p.meanDiff);
        giPairs_.push_back(p);
    }
    phase(fmt::format("GI on/off pairs ({})", plan_.giViews.size()), secondsSince(t0));
    logInfo("demo: {} GI on/off pairs in {:.1f} s", plan_.giViews.size(), secondsSince(t0));
}

void Demo::renderStrip() {
    const auto t0 = Clock::now();
    const DemoCamera& cam = camera(plan_.stripCamera);
    std::vector<LabelledImage> frames;
    for (double hour : plan_.stripHours)
        frames.push_back(
            {render(cam.camera, hour, "clear", plan_.strip, false).final, hourLabel(hour)});
    stripFile_ = "timelapse.png";
    writeImage(stripFile_,
               composeStrip(frames, 2, {24, 24, 24, 255}, plan_.strip.width >= 200 ? 2 : 1));
    phase(fmt::format("time-lapse strip ({} frames)", frames.size()), secondsSince(t0));
    logInfo("demo: time-lapse strip of {} frames in {:.1f} s", frames.size(), secondsSince(t0));
}

int Demo::run() {
    std::filesystem::create_directories(dir_);
    logInfo("demo: writing to {}", dir_.string());

    world_ = makeDemoWorld(plan_.town);
    logInfo("demo: town {} m, seed {}: {} triangles, generated in {:.2f} s", plan_.town.size,
            plan_.town.seed, world_.town.world.triangleCount(), world_.generateSeconds);
    phase("generate town", world_.generateSeconds);
    phase("flatten + ray scene", world_.flattenSeconds);

    const auto tb = Clock::now();
    bake_ = ensureBake(world_, bake::BakeSettings{}, dir_, false);
    phase(bake_.reused ? "bake (reused: read the file)" : "bake (navmesh + bake + write)",
          secondsSince(tb));

    auto t0 = Clock::now();
    const PlacementMap map = drawPlacementMap(world_, *bake_.bake, plan_.quick ? 320 : 760);
    writeImage("placement.png", map.image);
    phase("placement map", secondsSince(t0));

    t0 = Clock::now();
    cameras_ = chooseCameras(world_);
    phase("choose cameras", secondsSince(t0));
    for (const DemoCamera& c : cameras_)
        logInfo("demo: camera {}: ({:.1f}, {:.1f}, {:.1f}) -> ({:.1f}, {:.1f}, {:.1f}): {}", c.name,
                c.camera.position.x, c.camera.position.y, c.camera.position.z, c.camera.target.x,
                c.camera.target.y, c.camera.target.z, c.description);

    t0 = Clock::now();
    ctx_ = gfx::createContext({.validation = opts_.validation});
    device_ = gfx::describeDevice(ctx_->info);
    auto worldPtr = std::make_shared<const World>(world_.town.world);
    renderer_ = runtime::Renderer::create(
        *ctx_, worldPtr, std::make_unique<runtime::MemorySectorSource>(bake_.bake));
    phase("GPU device + scene upload", secondsSince(t0));
    logInfo("demo: device {} ready in {:.2f} s", device_, secondsSince(t0));

    renderViews();
    renderHero();
    renderGiPairs();
    renderStrip();

    if (opts_.validation)
        logInfo("demo: validation messages: {}", gfx::validationMessageCount(*ctx_));
    t0 = Clock::now();
    writeReport(map);
    logInfo("demo: report written in {:.2f} s", secondsSince(t0));
    fmt::print("demo: {} ({} images, bake {}) in {}\n", (dir_ / "index.html").string(),
               imagesWritten_, bake_.reused ? "reused" : "baked",
               formatDuration(secondsSince(start_)));
    return 0;
}

void Demo::writeReport(const PlacementMap& map) {
    const auto t0 = Clock::now();
    const bake::Bake& b = *bake_.bake;
    const nlohmann::json& st = bake_.stats;
    HtmlReport r(dir_, "Meridian demo");

    // ---- Head ----
    char date[64] = {};
    const std::time_t now = std::time(nullptr);
    std::strftime(date, sizeof date, "%Y-%m-%d %H:%M", std::localtime(&now));
    r.raw("<h1>Meridian demo: the harbour town over a day</h1>\n");
    r.raw(fmt::format(
        "<p class=\"lead\">Town {} m, seed {} &middot; {} triangles &middot; {} probes in {} "
        "sectors &middot; bake {} &middot; rendered on {} &middot; {}{}</p>\n",
        plan_.town.size, plan_.town.seed, world_.town.world.triangleCount(),
        st.is_object() && st.contains("probes") ? st["probes"].value("placed", uint64_t(0)) : 0,
        b.sectors.size(), bake_.reused ? "<b>reused</b> from town.mbake" : "<b>baked</b> this run",
        htmlEscape(device_), date, plan_.quick ? " &middot; <b>quick mode</b>" : ""));
    r.raw("<p>Deferred normalized irradiance probes: the baker placed probes on the walkable "
          "navmesh, captured each once, relit it for 8 times of day with a white sun and stored "
          "one bounce in 4 basis directions; the renderer streams the 5&times;5 sectors around the "
          "camera, blends the two baked times around the hour and scales the result by the "
          "weather's sun colour and strength. Click any picture for its full-size PNG.</p>\n");
    r.contents();

    // ---- Hero and decomposition ----
    r.heading("The frame and its terms");
    r.raw("<div class=\"pair\">" +
          r.figure(heroFile_, fmt::format("{} view at {}, clear ({}x{}); HDR: {}", plan_.heroCamera,
                                          hourLabel(plan_.heroHour), plan_.hero.width,
                                          plan_.hero.height, hdrFile_)) +
          "</div>\n");
    r.raw("<div>" +
          r.figure(sheetFile_, "Decomposition: direct + sky x world AO + indirect = combined; "
                               "SSAO darkens the ambient terms (combined x ssao), SSR adds "
                               "reflections, the fog volume scatters in; tone mapped = final. "
                               "Lighting layers are shown through the frame's own exposure and "
                               "tone curve.") +
          "</div>\n");
    {
        std::string cells;
        for (const auto& [label, file] : layerFiles_) cells += r.figure(file, label);
        r.raw("<details><summary>Each layer at full size</summary><div class=\"grid\" "
              "style=\"grid-template-columns: repeat(2, 1fr)\">" +
              cells + "</div></details>\n");
    }

    // ---- Views ----
    for (const std::string& w : plan_.weathers) {
        r.heading(fmt::format("Views over the day: {}", w));
        const WeatherPreset& preset = weather(w);
        if (!preset.description.empty()) r.paragraph(htmlEscape(preset.description));
        for (const DemoCamera& cam : cameras_) {
            r.raw(fmt::format("<h3>{}</h3>\n", htmlEscape(cam.description)));
            const auto& list = views_[w][cam.name];
            const int cols = int(std::min<size_t>(5, list.size()));
            std::string cells;
            for (const auto& [hour, file] : list)
                cells += r.figure(file, fmt::format("{} {}", hourLabel(hour), w));
            r.raw(fmt::format("<div class=\"grid\" style=\"grid-template-columns: repeat({}, "
                              "1fr)\">{}</div>\n",
                              cols, cells));
        }
    }
    if (plan_.weathers.size() > 1) {
        r.heading("Weather side by side");
        r.paragraph("The same view and hour under each weather: the sun's path is the same, the "
                    "weather scales and tints the light, the sky and the probes' bounce.");
        for (const DemoCamera& cam : cameras_) {
            // The hour nearest mid-morning, where every weather differs most.
            const auto& list = views_[plan_.weathers.front()][cam.name];
            size_t pick = 0;
            for (size_t i = 0; i < list.size(); ++i)
                if (std::abs(list[i].first - 9.0) < std::abs(list[pick].first - 9.0)) pick = i;
            std::string cells;
            for (const std::string& w : plan_.weathers)
                cells +=
                    r.figure(views_[w][cam.name][pick].second,
                             fmt::format("{} {} {}", cam.name, hourLabel(list[pick].first), w));
            r.raw(fmt::format("<div class=\"grid\" style=\"grid-template-columns: repeat({}, "
                              "1fr)\">{}</div>\n",
                              plan_.weathers.size(), cells));
        }
    }

    // ---- GI on/off ----
    r.heading("Probe GI on and off");
    r.paragraph("Each pair is the same frame with the probe term switched off (the neutral "
                "constant everywhere) and on; the third picture is the probe term alone at four "
                "times the exposure.");
    for (const GiPair& p : giPairs_) {
        r.raw("<div class=\"grid\" style=\"grid-template-columns: repeat(3, 1fr)\">" +
              r.figure(p.off, fmt::format("{} {} clear, GI off", p.camera, hourLabel(p.hour))) +
              r.figure(p.on, fmt::format("{} {} clear, GI on", p.camera, hourLabel(p.hour))) +
              r.figure(p.indirect,
                       fmt::format("probe GI alone, x4: {:.1f} % of the light on the geometry; "
                                   "mean |on - off| = {:.2f} / 255",
                                   100.0 * p.indirectShare, p.meanDiff)) +
              "</div>\n");
    }

    // ---- Time-lapse ----
    r.heading("Time-lapse");
    r.paragraph(fmt::format("The {} view through the day under clear weather, {} frames.",
                            plan_.stripCamera, plan_.stripHours.size()));
    r.raw("<div class=\"scroll\">" + r.figure(stripFile_, "") + "</div>\n");

    // ---- Placement ----
    const PlacementCounts& c = map.counts;
    r.heading("Probe placement");
    r.paragraph(fmt::format(
        "Probe columns every {} m; a probe stands {} m above the highest free surface of its "
        "column. Grid placement keeps every column with a surface; navmesh placement keeps only "
        "those over the reachable navmesh and replaces probes that ended up inside geometry by a "
        "connected neighbour (the yellow dots, with a line to the neighbour).",
        b.settings.spacing, b.settings.probeHeight));
    r.raw("<div>" + r.figure("placement.png", "grid versus navmesh placement") + "</div>\n");
    auto pct = [&](uint64_t v) {
        return c.grid ? fmt::format("{:.1f} %", 100.0 * double(v) / double(c.grid)) : "-";
    };
    r.table({{"probes", "count", "of grid"},
             {"grid placement", fmt::format("{}", c.grid), "100 %"},
             {"navmesh: kept", fmt::format("{}", c.kept), pct(c.kept)},
             {"navmesh: trimmed", fmt::format("{}", c.trimmed), pct(c.trimmed)},
             {"navmesh: replaced (collided)", fmt::format("{}", c.replaced), pct(c.replaced)},
             {"navmesh: collided, no neighbour (left empty)",
              st.is_object() && st.contains("probes")
                  ? fmt::format("{}", st["probes"].value("unresolved", uint64_t(0)))
                  : "unknown",
              ""}});

    // ---- Bake ----
    r.heading("Bake");
    if (bake_.reused)
        r.paragraph(fmt::format(
            "The bake was <b>reused</b>: <code>town.mbake</code> names this world (content hash "
            "<code>{:016x}</code>) and the same settings, and every sector's CRC checked out; "
            "reading it took {:.2f} s. The stage times below are those of the run that made it.",
            b.world.contentHash, bake_.seconds));
    else
        r.paragraph(fmt::format("The bake was made this run ({}), in {:.1f} s including the "
                                "navmesh and writing the file.",
                                htmlEscape(bake_.reason), bake_.seconds));
    if (bake_.statsKnown) {
        const nlohmann::json& s = st["seconds"];
        std::vector<Bar> stages;
        if (bake_.navmeshSeconds > 0) stages.push_back({"navmesh", bake_.navmeshSeconds, ""});
        for (const char* k :
             {"placement", "capture", "shadows", "relight", "projection", "pack", "write"})
            stages.push_back({k, s.value(k, 0.0), ""});
        r.raw("<h3>Time per stage</h3>\n" + barChartSvg(stages, "s"));
        const nlohmann::json& rays = st["rays"];
        r.table({{"figure", "value"},
                 {"bake total (baker stages)", fmt::format("{:.2f} s", s.value("total", 0.0))},
                 {"threads", fmt::format("{}", st.value("threads", 0))},
                 {"rays: placement", fmt::format("{}", rays.value("placement", uint64_t(0)))},
                 {"rays: capture", fmt::format("{}", rays.value("capture", uint64_t(0)))},
                 {"rays: shadow maps", fmt::format("{}", rays.value("shadows", uint64_t(0)))},
                 {"shadow maps", fmt::format("{}", st.value("shadow_maps", uint64_t(0)))}});
    } else {
        r.paragraph("The statistics of the run that made the cached file were not found "
                    "(<code>town.bake.json</code> is missing or belongs to another file).");
    }
    {
        std::vector<std::vector<std::string>> rows = {{"bake setting", "value"}};
        rows.push_back(
            {"placement", b.settings.placement == bake::Placement::Navmesh ? "navmesh" : "grid"});
        rows.push_back({"spacing", fmt::format("{} m", b.settings.spacing)});
        rows.push_back({"sector", fmt::format("{0} x {0} probes ({1} m)", b.settings.sectorProbes,
                                              b.sectorSize())});
        rows.push_back(
            {"cube capture", fmt::format("{0} x {0} texels per face, {1} m range",
                                         b.settings.faceResolution, b.settings.captureDistance)});
        rows.push_back({"baked hours", fmt::format("{}", fmt::join(b.settings.times, ", "))});
        rows.push_back(
            {"place and date",
             fmt::format("{:.2f}°, {:.2f}°, {}-{:02}-{:02}, UTC{:+g}", b.location.latitudeDeg,
                         b.location.longitudeDeg, b.location.year, b.location.month, b.location.day,
                         b.location.timezoneHours)});
        r.table(rows);
    }

    // ---- Memory ----
    r.heading("Memory");
    const uint32_t n = b.settings.sectorProbes, times = b.timeCount();
    const uint64_t texBytes = bake::sectorTextureBytes(n, times);
    const render::ProbeAtlas& atlas = renderer_->frame().atlas();
    const uint64_t atlasTex =
        uint64_t(atlas.irradiance.extent.width) * atlas.irradiance.extent.height * 4;
    const uint64_t atlasInfo = uint64_t(atlas.info.extent.width) * atlas.info.extent.height * 8;
    const uint64_t probes =
        st.is_object() && st.contains("probes") ? st["probes"].value("placed", uint64_t(0)) : 0;
    uint64_t stored = 0;
    for (const bake::Sector& s : b.sectors)
        for (const bake::ProbeInfo& p : s.probes) stored += p.state != bake::ProbeState::Empty;
    r.table(
        {{"figure", "bytes", ""},
         {"bake file (town.mbake)", fmt::format("{}", bake_.fileBytes), bytesText(bake_.fileBytes)},
         {"per stored sector (file)",
          fmt::format("{}", bake_.fileBytes / std::max<size_t>(1, b.sectors.size())),
          fmt::format("{} sectors stored of {} x {}", b.sectors.size(), b.grid.sectorsX,
                      b.grid.sectorsY)},
         {"sector texture", fmt::format("{}", texBytes),
          fmt::format("{} x {} RGBA8", bake::sectorTextureWidth(n),
                      bake::sectorTextureHeight(n, times))},
         {"GPU: 5 x 5 resident sector textures", fmt::format("{}", atlasTex),
          fmt::format("{} x {} RGBA8 ({})", atlas.irradiance.extent.width,
                      atlas.irradiance.extent.height, bytesText(atlasTex))},
         {"GPU: 5 x 5 probe records", fmt::format("{}", atlasInfo),
          fmt::format("{} x {} RG32F ({})", atlas.info.extent.width, atlas.info.extent.height,
                      bytesText(atlasInfo))},
         {"probes stored in the bake", fmt::format("{}", stored),
          probes ? fmt::format("{} placed by the baker", probes) : ""}});

    // ---- Timings ----
    r.heading("Timings of this run");
    phase("report (HTML + images)", secondsSince(t0));
    const double total = secondsSince(start_);
    r.paragraph(fmt::format("Whole demo: <b>{}</b> on {} ({} frames, {} images written).",
                            formatDuration(total), htmlEscape(device_), totals_.frames,
                            imagesWritten_));
    r.raw(barChartSvg(phases_, "s", 720));
    if (totals_.frames > 0) {
        std::vector<Bar> passes;
        for (const std::string& name : totals_.passOrder)
            passes.push_back({name, totals_.passMs[name] / totals_.frames, ""});
        r.raw("<h3>GPU time per pass (mean over all frames, timestamp queries)</h3>\n" +
              barChartSvg(passes, "ms"));
        r.table(
            {{"per frame", "mean"},
             {"renderFrame wall time (with read-back)",
              fmt::format("{:.1f} ms", totals_.wallMs / totals_.frames)},
             {"GPU time (sum of passes)", fmt::format("{:.2f} ms", totals_.gpuMs / totals_.frames)},
             {"runtime update (CPU)",
              fmt::format("{:.4f} ms (max {:.4f} ms)", totals_.runtimeSumMs / totals_.frames,
                          totals_.runtimeMaxMs)},
             {"pixels", fmt::format("{:.0f}", double(totals_.pixels) / totals_.frames)}});
    }
    r.raw(fmt::format("<p class=\"note\">Device: {}. Cameras: {}. Generated by <code>meridian "
                      "demo</code> {}.</p>\n",
                      htmlEscape(device_), cameras_.size(), MERIDIAN_VERSION));

    writeFileAtomic(dir_ / "index.html", r.html());

    // A machine-readable summary beside the page (tests and scripts read it).
    nlohmann::ordered_json j;
    j["bake"] = {{"file", "town.mbake"},
                 {"reused", bake_.reused},
                 {"reason", bake_.reason},
                 {"file_bytes", bake_.fileBytes},
                 {"sectors", b.sectors.size()},
                 {"stats", bake_.statsKnown ? bake_.stats : nlohmann::json()}};
    j["placement"] = {
        {"grid", c.grid}, {"kept", c.kept}, {"trimmed", c.trimmed}, {"replaced", c.replaced}};
    j["memory"] = {{"bake_file_bytes", bake_.fileBytes},
                   {"bytes_per_sector", bake_.fileBytes / std::max<size_t>(1, b.sectors.size())},
                   {"sector_texture_bytes", texBytes},
                   {"gpu_resident_sector_texture_bytes", atlasTex},
                   {"gpu_resident_probe_record_bytes", atlasInfo},
                   {"probes", stored}};
    j["device"] = device_;
    j["frames"] = totals_.frames;
    j["seconds"] = total;
    nlohmann::ordered_json ph = nlohmann::ordered_json::array();
    for (const Bar& p : phases_) ph.push_back({{"phase", p.label}, {"seconds", p.value}});
    j["phases"] = ph;
    j["images"] = r.images();
    j["embedded_images"] = r.embeddedCount();
    writeFileAtomic(dir_ / "report.json", j.dump(2) + "\n");
}

} // namespace

MERIDIAN_COMMAND(demo, "Bake the town, render it over a day and write an HTML report",
                 [](CLI::App& cmd) {
                     auto o = std::make_shared<DemoOptions>();
                     cmd.add_option("--out", o->out,
                                    "Output folder: images, town.mbake (the cached bake) and "
                                    "index.html (default demo-out)");
                     cmd.add_option("--resolution", o->resolution,
                                    "Size of the grid of views, WxH (default 480x270; 160x90 "
                                    "with --quick)")
                         ->check(resolutionProblem);
                     cmd.add_flag("--quick", o->quick,
                                  "A small town, few hours and thumbnails: the same pipeline "
                                  "in seconds (for tests)");
                     cmd.add_option("--weather", o->weathers,
                                    "Weathers to render the views under (default clear, "
                                    "overcast, rain, fog)")
                         ->delimiter(',');
                     cmd.add_flag("--validation", o->validation,
                                  "Run with the Vulkan validation layer and report its messages");
                     return [o] {
                         for (const std::string& w : o->weathers) loadWeather(w);
                         return Demo(*o).run();
                     };
                 });

} // namespace meridian::app
