// Renders the harbour town at 1280x720 and prints GPU milliseconds per pass (timestamp queries,
// median of the frames) and the CPU milliseconds of the per-frame runtime update (sector
// selection and streaming, time blending setup, probe constants), which must stay at or under
// 0.1 ms (issue 5; the shipped game spent 0.6 ms).
//
//   bench_render [--bake FILE.mbake] [--frames N] [--resolution WxH] [--size M] [--seed N]
//
// Without --bake the town's probes are synthetic (the GPU cost does not depend on their values):
// a closed-form ground bounce per baked hour, streamed from a bake file written to a temporary
// folder, so the update's numbers include real sector reads.
#include "probes/bakefile.h"
#include "core/weather.h"
#include "gfx/gfx.h"
#include "tools/bake_world.h"
#include "runtime/renderer.h"
#include "scene/town.h"
#include "shaders/shared/basis.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <malloc.h>
#include <map>
#include <string>

using namespace meridian;

namespace {

probes::Bake syntheticTownBake(const Town& town) {
    const TownInfo& info = town.info;
    const uint32_t n = 16;
    const float spacing = 2.0f;
    probes::Bake b;
    b.settings.sectorProbes = n;
    b.settings.spacing = spacing;
    b.world = town.world.identity;
    b.location = town.world.location;
    const int sectors = int(std::ceil(2.0f * info.halfSize / (float(n) * spacing)));
    b.grid.origin = vec2(-info.halfSize);
    b.grid.sectorsX = b.grid.sectorsY = uint32_t(sectors);
    std::vector<vec3> dirs;
    for (float h : b.settings.times) dirs.push_back(mainLight(b.location, h).direction);
    for (int j = 0; j < sectors; ++j)
        for (int i = 0; i < sectors; ++i) {
            probes::Sector s;
            s.index = ivec2(i, j);
            s.texture.assign(probes::sectorTextureBytes(n, b.timeCount()), 0);
            s.probes.resize(size_t(n) * n);
            for (uint32_t v = 0; v < n; ++v)
                for (uint32_t u = 0; u < n; ++u) {
                    auto& p = s.probes[size_t(v) * n + u];
                    p.state = probes::ProbeState::Baked;
                    p.z = info.groundHeight(b.grid.origin.y +
                                            (float(j * int(n) + int(v)) + 0.5f) * spacing) +
                          1.5f;
                    for (uint32_t t = 0; t < b.timeCount(); ++t) {
                        probes::ProbeIrradiance e;
                        for (int k = 0; k < 4; ++k)
                            e.basis[size_t(k)] = vec3(0.35f * std::max(dirs[t].z, 0.0f) *
                                                      (1.0f - shared::basisDirection(k).z) * 0.5f);
                        probes::encodeProbe(s, n, u, v, t, e);
                    }
                }
            b.sectors.push_back(std::move(s));
        }
    return b;
}

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

} // namespace

int main(int argc, char** argv) {
    mallopt(M_MMAP_THRESHOLD, 32 << 20); // DEPENDENCIES.md: steadier lavapipe frame times
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    std::string bakePath;
    int frames = 5;
    uint32_t width = 1280, height = 720, seed = 1;
    float size = 200.0f;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!std::strcmp(argv[i], "--bake"))
            bakePath = argv[i + 1];
        else if (!std::strcmp(argv[i], "--frames"))
            frames = std::max(1, std::atoi(argv[i + 1]));
        else if (!std::strcmp(argv[i], "--resolution"))
            std::sscanf(argv[i + 1], "%ux%u", &width, &height);
        else if (!std::strcmp(argv[i], "--size"))
            size = float(std::atof(argv[i + 1]));
        else if (!std::strcmp(argv[i], "--seed"))
            seed = uint32_t(std::atoi(argv[i + 1]));
    }
    try {
        std::shared_ptr<World> world;
        if (bakePath.empty()) {
            Town town = generateTownWithInfo(TownParams{seed, size});
            const auto dir = std::filesystem::temp_directory_path() / "meridian-bench-render";
            std::filesystem::create_directories(dir);
            bakePath = (dir / fmt::format("town{}-{}.mbake", int(size), seed)).string();
            probes::writeBake(bakePath, syntheticTownBake(town));
            world = std::make_shared<World>(std::move(town.world));
        } else {
            world = std::make_shared<World>(
                tools::loadBakeWorld(probes::readBakeHeader(bakePath).world, bakePath));
        }
        gfx::ContextPtr ctx = gfx::createContext({});
        auto renderer = runtime::Renderer::create(
            *ctx, world, std::make_unique<runtime::FileSectorSource>(bakePath));
        const WeatherPreset clear = loadWeather("clear");

        // GPU: the default view, `frames` frames after one warm-up.
        runtime::FrameRequest request;
        request.camera = runtime::defaultCamera(*world);
        request.hour = 10.5;
        request.weather = evaluate(clear, request.hour);
        runtime::FrameOptions options{width, height, false, false};
        renderer->renderFrame(request, options);
        std::map<std::string, std::vector<double>> passMs;
        std::vector<std::string> order;
        std::vector<double> totals;
        for (int f = 0; f < frames; ++f) {
            const runtime::FrameOutput out = renderer->renderFrame(request, options);
            for (const auto& t : out.stats.gpuMs) {
                if (!passMs.count(t.name)) order.push_back(t.name);
                passMs[t.name].push_back(t.ms);
            }
            totals.push_back(out.stats.gpuTotalMs);
        }
        fmt::print("device: {}\n", gfx::describeDevice(ctx->info));
        fmt::print("town {} m (seed {}), {}x{}, median of {} frames\n", size, seed, width, height,
                   frames);
        for (const auto& name : order)
            fmt::print("  gpu {:<9} {:8.3f} ms\n", name, median(passMs[name]));
        fmt::print("  gpu {:<9} {:8.3f} ms\n", "total", median(totals));

        // CPU: the runtime update alone along a camera path across the town (a street-level walk
        // at 1.5 m per frame, crossing sectors), no GPU work in between.
        runtime::WorldRuntime& rt = renderer->runtime();
        const float half = 0.45f * size;
        std::vector<double> steady, crossing;
        const vec3 light(2.5f);
        // The path starts far from the GPU view: that first update is a jump that loads the
        // whole window at once (as a first frame does); it is measured apart.
        rt.update(vec3(-half, -half * 0.5f, 3.0f), 6.0, light);
        const double jumpMs = rt.stats().updateMs;
        for (int k = 0; k < 4000; ++k) {
            const float t = float(k) / 4000.0f;
            const vec3 cam(-half + 2.0f * half * t, -half * 0.5f + half * std::sin(6.0f * t), 3.0f);
            const uint64_t readsBefore = rt.stats().streamer.totalReads;
            rt.update(cam, 6.0 + 12.0 * t, light);
            (rt.stats().streamer.totalReads != readsBefore ? crossing : steady)
                .push_back(rt.stats().updateMs);
        }
        double sum = 0.0, worst = 0.0;
        std::vector<double> all = steady;
        all.insert(all.end(), crossing.begin(), crossing.end());
        for (double v : all) sum += v, worst = std::max(worst, v);
        std::sort(all.begin(), all.end());
        const double p99 = all[all.size() * 99 / 100];
        const double mean = sum / double(steady.size() + crossing.size());
        fmt::print("runtime update (CPU), {} frames, {} of them entering new sectors:\n",
                   steady.size() + crossing.size(), crossing.size());
        fmt::print("  mean over all frames      {:8.4f} ms  (budget 0.1 ms)\n", mean);
        fmt::print("  median, same sector       {:8.4f} ms\n", median(steady));
        fmt::print("  median, reading a sector  {:8.4f} ms  (one sector per frame)\n",
                   median(crossing));
        fmt::print("  99th percentile           {:8.4f} ms\n", p99);
        fmt::print(
            "  worst frame               {:8.4f} ms  (includes the OS preempting the process)\n",
            worst);
        fmt::print(
            "  a jump (whole window)     {:8.4f} ms  (first frame or teleport, not per frame)\n",
            jumpMs);
        return 0;
    } catch (const std::exception& e) {
        fmt::print(stderr, "bench_render: error: {}\n", e.what());
        return 1;
    }
}
