// The volumetric fog's GPU cost in the frame, at two output resolutions, 640x360 and 2560x1440:
// the harbour town rendered by the renderer itself (runtime::Renderer, the same passes and the
// same order as `meridian render`), and the frame's own timer scopes read back. The three froxel
// passes (fog density, fog lighting, fog accumulate) work on the froxel grid (default
// 160x90x64), so their milliseconds should not depend on the output resolution (a ratio near 1).
// The fog is applied per pixel inside the compose pass (compose.frag.glsl), which is printed
// beside them: it is the only part of the fog's cost that scales with the pixels, and it is shared
// with compose's other work.
//
//   bench_fog [--frames N] [--froxels WxHxD] [--weather NAME] [--hour H] [--size M]
//             [--air 0|1] [--json]
//
// --air 0 leaves the sky's air out of the medium (docs/fog.md "Air"): the difference of the
// fog passes' milliseconds with and without it is the aerial perspective's cost.
//
// The fog is the weather's (default: the "fog" preset at 6.5 h, morning mist), lit by the main
// light of the hour, the sky and the town's lights, with temporal reprojection (the frames of one
// resolution follow each other, so the history is valid after the first).
#include "bench/bench_report.h"
#include "bench/bench_town.h"
#include "core/weather.h"
#include "gfx/gfx.h"
#include "runtime/renderer.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <malloc.h>
#include <map>
#include <memory>
#include <string>
#include <vector>

using namespace meridian;

namespace {

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

const char* const kFogPasses[] = {"fog density", "fog lighting", "fog accumulate"};

struct Result {
    std::map<std::string, double> ms; // median per timer scope of the frame
    double fogPasses = 0.0;           // density + lighting + accumulate
};

// `frames` frames after one warm-up at width x height; the medians of the frame's scopes.
Result run(runtime::Renderer& renderer, const runtime::FrameRequest& request, uint32_t width,
           uint32_t height, int frames) {
    runtime::FrameOptions options{width, height, false, false};
    renderer.renderFrame(request, options); // warm-up: pipelines compiled, history filled
    std::map<std::string, std::vector<double>> samples;
    std::vector<double> fog;
    for (int f = 0; f < frames; ++f) {
        const runtime::FrameOutput out = renderer.renderFrame(request, options);
        double sum = 0.0;
        for (const auto& t : out.stats.gpuMs) {
            samples[t.name].push_back(t.ms);
            for (const char* p : kFogPasses)
                if (t.name == p) sum += t.ms;
        }
        fog.push_back(sum);
    }
    Result res;
    for (const auto& [name, v] : samples) res.ms[name] = median(v);
    res.fogPasses = median(fog);
    return res;
}

} // namespace

int main(int argc, char** argv) {
    bench::Report report("bench_fog", argc, argv);
    mallopt(M_MMAP_THRESHOLD,
            32 << 20); // docs/design.md, "Dependencies": steadier lavapipe frame times
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    int frames = 3;
    float size = 96.0f;
    render::FogSettings settings;
    std::string weather = "fog";
    double hour = 6.5;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!std::strcmp(argv[i], "--frames"))
            frames = std::max(1, std::atoi(argv[i + 1]));
        else if (!std::strcmp(argv[i], "--froxels"))
            std::sscanf(argv[i + 1], "%ux%ux%u", &settings.width, &settings.height,
                        &settings.slices);
        else if (!std::strcmp(argv[i], "--weather"))
            weather = argv[i + 1];
        else if (!std::strcmp(argv[i], "--hour"))
            hour = std::atof(argv[i + 1]);
        else if (!std::strcmp(argv[i], "--size"))
            size = float(std::atof(argv[i + 1]));
        else if (!std::strcmp(argv[i], "--air"))
            settings.air = std::atoi(argv[i + 1]) != 0;
    }
    try {
        scene::Town town;
        const std::string bakePath = bench::writeSyntheticTown(size, 1, town);
        auto world = std::make_shared<World>(std::move(town.world));
        gfx::ContextPtr ctx = gfx::createContext({});
        auto renderer = runtime::Renderer::create(
            *ctx, world, std::make_unique<runtime::FileSectorSource>(bakePath));
        renderer->frame().settings().fog = settings; // applied (and validated) by the next frame

        runtime::FrameRequest request;
        request.camera = runtime::defaultCamera(*world);
        request.hour = hour;
        request.weather = evaluate(loadWeather(weather), hour);
        const Result small = run(*renderer, request, 640, 360, frames);
        const Result large = run(*renderer, request, 2560, 1440, frames);

        report.device(gfx::describeDevice(ctx->info));
        fmt::print("device: {}\n", gfx::describeDevice(ctx->info));
        fmt::print("fog '{}' at {} h in the town's frame ({} m), {}x{}x{} froxels, {} m, air {}, "
                   "median of {} frames per resolution\n",
                   weather, hour, size, settings.width, settings.height, settings.slices,
                   settings.range, settings.air ? "on" : "off", frames);
        auto line = [&](const std::string& name, double a, double b, const char* note) {
            fmt::print("  gpu {:<15} {:9.3f} ms at 640x360  {:9.3f} ms at 2560x1440{}\n", name, a,
                       b, note);
            report.add("gpu " + name + " 640x360", a, "ms");
            report.add("gpu " + name + " 2560x1440", b, "ms");
        };
        for (const char* p : kFogPasses) line(p, small.ms.at(p), large.ms.at(p), "");
        line("fog passes", small.fogPasses, large.fogPasses, "");
        const double ratio = large.fogPasses / std::max(small.fogPasses, 1e-9);
        fmt::print("  ratio 2560x1440 / 640x360 of the fog passes: {:.3f} (16x the pixels)\n",
                   ratio);
        report.add("fog passes ratio 2560x1440 / 640x360", ratio, "");
        line("compose", small.ms.at("compose"), large.ms.at("compose"),
             " (applies the fog per pixel, with the rest of compose)");
        return report.finish(0);
    } catch (const std::exception& e) {
        fmt::print(stderr, "bench_fog: error: {}\n", e.what());
        return report.finish(1);
    }
}
