// `meridian demo`: the main job of `make demo` (docs/demo.md). Bakes the default town (or reuses
// the cached bake), renders it from several cameras over the day and under several weathers, the
// layer decomposition, GI on/off pairs and a time-lapse strip, draws the probe placement map and
// writes everything with one self-contained HTML report, DIR/index.html.
#include "app/command.h"
#include "app/demo.h"
#include "app/demo_images.h"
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

} // namespace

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

namespace {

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

} // namespace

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
    add("sky: probes + world AO", "sky_worldao", toneMapped(L.sky, exposure));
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

namespace {

// Luminance sums of a frame's layers over the geometry (the sky's pixels left out).
struct LayerSums {
    double indirect = 0.0, combined = 0.0, sky = 0.0, direct = 0.0;
};
LayerSums sumLayers(const runtime::FrameLayers& L) {
    auto lum = [](const ImageF& im, size_t i) {
        return double(luminance(vec3(im.rgba[i], im.rgba[i + 1], im.rgba[i + 2])));
    };
    LayerSums s;
    for (size_t i = 0; i < L.indirect.rgba.size(); i += 4) {
        if (!(L.distance.rgba[i] > 0.0f)) continue; // sky
        s.indirect += lum(L.indirect, i);
        s.combined += lum(L.combined, i);
        s.sky += lum(L.sky, i);
        s.direct += lum(L.direct, i);
    }
    return s;
}

// The ambient light (sky + indirect layers) of a frame, tone mapped at `exposure`.
Image8 ambientImage(const runtime::FrameLayers& L, float exposure) {
    ImageF a = L.sky;
    for (size_t i = 0; i < a.rgba.size(); ++i)
        if (i % 4 != 3) a.rgba[i] += L.indirect.rgba[i];
    return toneMapped(a, exposure);
}

} // namespace

void Demo::renderBouncePair(GiPair& p, const render::Camera& camera, const runtime::FrameOutput& on,
                            const std::string& stem) {
    // The same renderer with the one-bounce sectors: the streamer reads the 5 x 5 window again.
    source_->useOneBounce(true);
    renderer_->runtime().streamer().reset();
    const runtime::FrameOutput one = render(camera, p.hour, "clear", plan_.pair, true);
    source_->useOneBounce(false);
    renderer_->runtime().streamer().reset();
    const LayerSums m = sumLayers(*on.layers), o = sumLayers(*one.layers);
    const double ambient = m.sky + m.indirect;
    if (ambient > 0.0) {
        p.sunOneShare = o.indirect / ambient;
        p.sunMoreShare = (m.indirect - o.indirect) / ambient;
        p.skyOneShare = o.sky / ambient;
        p.skyMoreShare = (m.sky - o.sky) / ambient;
    }
    // Both ambient pictures at the N-bounce frame's exposure x4 (the frames' exposures are the
    // weather's, the same for both), so that they compare pixel by pixel.
    const float exposure = on.stats.exposure * 4.0f;
    Image8 img = one.final, ambOne = ambientImage(*one.layers, exposure),
           ambMulti = ambientImage(*on.layers, exposure);
    // The ambient pictures carry no label (their captions say what they are): they compare
    // pixel by pixel (tests/app/test_demo.cpp).
    drawLabel(img, "1 bounce", 2);
    p.oneBounce = stem + "_1bounce.png";
    p.ambientOne = stem + "_ambient_1bounce.png";
    p.ambientMulti = stem + "_ambient.png";
    writeImage(p.oneBounce, img);
    writeImage(p.ambientOne, ambOne);
    writeImage(p.ambientMulti, ambMulti);
    p.oneBounceHdr = one.combined;
    logInfo("demo: bounce pair {} {}: of the ambient light, sun bounce 1 {:.1f} %, sun bounces "
            "2..{} {:.1f} %, sky direct + 1 surface {:.1f} %, sky surfaces 2..{} {:.1f} %; "
            "bounces 2..{} carry {:.1f} %",
            p.camera, hourLabel(p.hour), 100.0 * p.sunOneShare, bake_.bake->settings.bounces,
            100.0 * p.sunMoreShare, 100.0 * p.skyOneShare, bake_.bake->settings.bounces,
            100.0 * p.skyMoreShare, bake_.bake->settings.bounces,
            100.0 * (p.sunMoreShare + p.skyMoreShare));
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
        // Layers on for the HDR image: the report shows the difference of the two (bake_report.h).
        const runtime::FrameOutput off = render(cam.camera, hour, "clear", plan_.pair, true);
        gi.enabled = true;
        const runtime::FrameLayers& L = *on.layers;
        const LayerSums sums = sumLayers(L);
        const double ind = sums.indirect, all = sums.combined, sky = sums.sky, direct = sums.direct;
        p.indirectShare = all > 0.0 ? ind / all : 0.0;
        p.skyShare = sky + ind > 0.0 ? sky / (sky + ind) : 0.0;
        p.bounceShare = sky + ind > 0.0 ? ind / (sky + ind) : 0.0;
        p.directShare = direct + sky + ind > 0.0 ? direct / (direct + sky + ind) : 0.0;
        // The sky term off (the seed's world AO x ambient cube) for the first two views only, to
        // keep the demo's time small.
        if (giPairs_.size() < 2) {
            gi.sky = shared::kProbeSkyOff;
            const runtime::FrameOutput skyOff = render(cam.camera, hour, "clear", plan_.pair, true);
            gi.sky = render::ProbeGiSettings::kDefaultProbeSky;
            Image8 img = skyOff.final;
            drawLabel(img, "sky: world AO", 2);
            p.skyOff = stem + "_skyoff.png";
            writeImage(p.skyOff, img);
            p.skyOffHdr = skyOff.combined;
            // One bounce against N, for the same two views.
            if (source_->hasOneBounce()) renderBouncePair(p, cam.camera, on, stem);
        }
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
        p.onHdr = on.combined;
        p.offHdr = off.combined;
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
    // With the one-bounce probes of the same run (the GI pairs' one bounce against N).
    bake_ = ensureBake(world_, probes::BakeSettings{}, dir_, false, "town", true);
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
    auto source = std::make_unique<BounceSource>(bake_.bake, bake_.oneBounce);
    source_ = source.get();
    renderer_ = runtime::Renderer::create(*ctx_, worldPtr, std::move(source));
    phase("GPU device + scene upload", secondsSince(t0));
    logInfo("demo: device {} ready in {:.2f} s", device_, secondsSince(t0));

    renderViews();
    renderHero();
    renderGiPairs();
    renderStrip();
    renderSkies();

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
