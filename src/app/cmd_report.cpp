// `meridian report --bake FILE [--weather A,B] --out page.html`: one self-contained HTML page that
// explains a bake's light (docs/report.md): the main light and the sky over the day, the baked
// irradiance top down, what the probes add to a few views, how right the probes are against the
// Monte Carlo reference, and the bake's stages and memory. Every picture is embedded.
#include "app/bake_report.h"
#include "app/cli_checks.h"
#include "app/command.h"
#include "app/demo.h"
#include "app/svg_chart.h"
#include "core/error.h"
#include "core/file.h"
#include "core/log.h"
#include "gfx/gfx.h"
#include "runtime/renderer.h"
#include "scene/raytrace.h"
#include "tools/bake_world.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <memory>
#include <unistd.h>

namespace meridian::app {

namespace {

namespace fs = std::filesystem;

struct ReportOptions {
    std::string bake;
    std::vector<std::string> weathers;
    std::string out;
    std::string stats;
    std::string json;
    std::string resolution = "320x180";
    uint32_t mcProbes = 24;
    uint32_t mcSamples = 1024;
    bool validation = false;
};

// The picture files live in a scratch folder beside the page until they are embedded.
struct ScratchDir {
    fs::path path;
    ~ScratchDir() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
};

// Views for the GI difference: the renderer's default view of the world and the same view from
// the opposite side (north-east), at a morning and an afternoon hour.
std::vector<std::pair<std::string, runtime::FrameRequest>> giRequests(const World& world) {
    render::Camera a = runtime::defaultCamera(world);
    render::Camera c = a;
    c.position = a.target - (a.position - a.target) * vec3(1, 1, -1) +
                 vec3(0, 0, 2 * (a.position.z - a.target.z));
    runtime::FrameRequest m{.camera = a, .hour = 10.5}, e{.camera = c, .hour = 16.5};
    return {{"from the south-west at 10:30", m}, {"from the north-east at 16:30", e}};
}

void reportStagesAndMemory(HtmlReport& r, const probes::Bake& b, uint64_t fileBytes,
                           const nlohmann::json& stats, runtime::Renderer& renderer) {
    r.heading("Bake stages and memory");
    if (stats.is_object() && stats.contains("seconds")) {
        std::vector<Bar> stages;
        for (const char* k : {"placement", "capture", "shadows", "relight", "projection", "pack"})
            stages.push_back({k, stats["seconds"].value(k, 0.0), ""});
        r.raw("<h3>Time per stage (the bake's --stats file)</h3>\n" + barChartSvg(stages, "s"));
    } else {
        r.paragraph("No statistics of the bake were given (<code>--stats</code>, the file "
                    "<code>meridian bake --stats</code> wrote): the stage times are unknown.");
    }
    const uint32_t n = b.settings.sectorProbes, t = b.timeCount();
    uint64_t stored = 0;
    for (const probes::Sector& s : b.sectors)
        for (const probes::ProbeInfo& p : s.probes) stored += p.state != probes::ProbeState::Empty;
    const render::ProbeAtlas& atlas = renderer.frame().atlas();
    const uint64_t atlasTex =
        uint64_t(atlas.irradiance.extent.width) * atlas.irradiance.extent.height * 4;
    const uint64_t atlasInfo = uint64_t(atlas.info.extent.width) * atlas.info.extent.height * 8;
    r.table({{"figure", "bytes", ""},
             {"bake file", fmt::format("{}", fileBytes), bytesText(fileBytes)},
             {"sector texture", fmt::format("{}", probes::sectorTextureBytes(n, t)),
              fmt::format("{} x {} RGBA8, {} sectors stored", probes::sectorTextureWidth(n),
                          probes::sectorTextureHeight(n, t), b.sectors.size())},
             {"GPU: resident sector textures", fmt::format("{}", atlasTex), bytesText(atlasTex)},
             {"GPU: resident probe records", fmt::format("{}", atlasInfo), bytesText(atlasInfo)},
             {"probes stored", fmt::format("{}", stored), ""}});
}

int runReport(const ReportOptions& o) {
    const auto [width, height] = parseExtent2(o.resolution, "--resolution", 4096);
    if (fs::path(o.out).extension() != ".html")
        throw CLI::ValidationError("--out", fmt::format("'{}' must end in .html", o.out));
    checkOutputFile(o.out, "--out");
    checkOutputFile(o.json, "--json");
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<WeatherPreset> presets;
    for (const std::string& w : o.weathers.empty() ? std::vector<std::string>{"clear"} : o.weathers)
        presets.push_back(loadWeather(w));
    const nlohmann::json stats =
        o.stats.empty() ? nlohmann::json() : nlohmann::json::parse(readTextFile(o.stats));
    auto bake = std::make_shared<const probes::Bake>(probes::readBake(o.bake));
    const probes::Bake& b = *bake;
    auto world = std::make_shared<World>(tools::loadBakeWorld(b.world, o.bake));

    ScratchDir scratch{fs::path(o.out).parent_path() /
                       fmt::format(".{}.{}.images", fs::path(o.out).filename().string(), getpid())};
    fs::create_directories(scratch.path);
    HtmlReport r(scratch.path, "Meridian report: " + fs::path(o.bake).filename().string());
    r.embedEverything();
    r.raw(fmt::format("<h1>The light of {}</h1>\n",
                      htmlEscape(fs::path(o.bake).filename().string())));
    r.raw(fmt::format("<p class=\"lead\">{} &middot; {} sectors &middot; baked hours {} &middot; "
                      "spacing {} m &middot; {} bounce(s)</p>\n",
                      htmlEscape(tools::describeIdentity(b.world)), b.sectors.size(),
                      fmt::join(b.settings.times, ", "), b.settings.spacing, b.settings.bounces));
    r.contents();
    std::vector<const WeatherPreset*> weathers;
    for (const WeatherPreset& p : presets) weathers.push_back(&p);
    gfx::ContextPtr ctx = gfx::createContext({.validation = o.validation});
    // "step K of N" lines: the viewer's report button shows them as its progress.
    logInfo("report: step 1 of 5: the light over the day");
    {
        DaySky sky(*ctx);
        reportLightOverDay(r, b, weathers, sky);
    }
    logInfo("report: step 2 of 5: the irradiance maps");
    reportIrradianceMaps(r, b, scratch.path, o.weathers.empty() ? nullptr : &presets.front());

    auto renderer =
        runtime::Renderer::create(*ctx, world, std::make_unique<runtime::MemorySectorSource>(bake));
    logInfo("report: step 3 of 5: the views with and without GI");
    std::vector<GiView> views;
    for (auto [label, request] : giRequests(*world)) {
        request.weather = evaluate(presets.front(), request.hour, b.location);
        runtime::FrameOptions opt{.width = width, .height = height, .readHdr = true};
        renderer->runtime().settings().enabled = true;
        runtime::FrameOutput on = renderer->renderFrame(request, opt);
        renderer->runtime().settings().enabled = false;
        runtime::FrameOutput off = renderer->renderFrame(request, opt);
        renderer->runtime().settings().enabled = true;
        views.push_back({fmt::format("{}, {}", label, presets.front().name), std::move(on.combined),
                         std::move(off.combined)});
    }
    if (o.validation && gfx::validationMessageCount(*ctx) != 0)
        fail("report: the validation layer reported {} message(s)",
             gfx::validationMessageCount(*ctx));
    reportGiDifference(r, views, scratch.path);

    logInfo("report: step 4 of 5: the Monte Carlo check");
    const FlatScene flat = flatten(*world);
    const scene::RayScene rays(flat, world.get());
    const bake::BakeScene scene{world.get(), &flat, &rays, nullptr, {}};
    const nlohmann::json accuracy =
        reportAccuracy(r, b, scene, {.probes = o.mcProbes, .samples = o.mcSamples});
    logInfo("report: step 5 of 5: stages and memory, writing the page");
    reportStagesAndMemory(r, b, fs::file_size(o.bake), stats, *renderer);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.raw(fmt::format("<p class=\"note\">Written by <code>meridian report</code> {} in {:.1f} s "
                      "on {}.</p>\n",
                      MERIDIAN_VERSION, seconds, htmlEscape(gfx::describeDevice(ctx->info))));
    writeFileAtomic(o.out, r.html());
    if (!o.json.empty()) {
        nlohmann::ordered_json j;
        j["bake"] = o.bake;
        j["images"] = r.images();
        j["embedded_images"] = r.embeddedCount();
        j["accuracy"] = accuracy;
        j["seconds"] = seconds;
        writeFileAtomic(o.json, j.dump(2) + "\n");
    }
    logInfo("report: {} ({} pictures embedded) in {:.1f} s", o.out, r.embeddedCount(), seconds);
    return 0;
}

} // namespace

MERIDIAN_COMMAND(
    report, "One self-contained HTML page that explains a bake's light", [](CLI::App& cmd) {
        auto o = std::make_shared<ReportOptions>();
        cmd.add_option("--bake", o->bake, "The .mbake file (it names its world)")->required();
        cmd.add_option("--weather", o->weathers,
                       "Weathers of the light plots (default clear); the first also "
                       "de-normalizes the irradiance maps and lights the views")
            ->delimiter(',');
        cmd.add_option("--out", o->out, "The page (.html)")->required();
        cmd.add_option("--stats", o->stats,
                       "The bake's statistics (bake --stats) for its stage times");
        cmd.add_option("--json", o->json, "Also write the report's figures as JSON");
        cmd.add_option("--resolution", o->resolution, "WIDTHxHEIGHT of the GI difference views")
            ->capture_default_str();
        cmd.add_option("--mc-probes", o->mcProbes,
                       "Probes checked against the Monte Carlo reference")
            ->check(CLI::Range(1u, 100000u))
            ->capture_default_str();
        cmd.add_option("--mc-samples", o->mcSamples, "Monte Carlo samples per basis direction")
            ->check(CLI::Range(16u, 1u << 22))
            ->capture_default_str();
        cmd.add_flag("--validation", o->validation,
                     "Enable the Vulkan validation layer; any message is an error");
        return [o] { return runReport(*o); };
    });

} // namespace meridian::app
