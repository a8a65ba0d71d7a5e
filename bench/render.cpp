// Renders the harbour town at 1280x720 and prints GPU milliseconds per pass (timestamp queries,
// median of the frames) and the CPU milliseconds of the per-frame runtime update (sector
// selection and streaming, time blending setup, probe constants) plus the copy of the changed
// slots into the atlas's staging buffer (render/probe_atlas.h stageUploads, the CPU half of the
// frame's upload), which must stay at or under 0.1 ms (issue 5; the shipped game spent 0.6 ms).
//
//   bench_render [--bake FILE.mbake] [--frames N] [--resolution WxH] [--size M] [--seed N]
//                [--cold] [--json]
//
// Without --bake the town's probes are synthetic (the GPU cost does not depend on their values):
// a closed-form ground bounce per baked hour, streamed from a bake file written to a temporary
// folder, so the update's numbers include real sector reads. Those reads normally hit the page
// cache (the file was just written or read); --cold drops the bake file's pages from the cache
// before every update (posix_fadvise POSIX_FADV_DONTNEED after an fsync), so a sector read goes
// to the disk, and prints how much of the file was still cached (mincore) after the drops: on a
// tmpfs /tmp nothing can be dropped, so give --bake a file on a disk there.
#include "probes/bakefile.h"
#include "bench/bench_report.h"
#include "bench/bench_town.h"
#include "core/weather.h"
#include "gfx/gfx.h"
#include "tools/bake_world.h"
#include "runtime/renderer.h"
#include "scene/town.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <malloc.h>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

using namespace meridian;

namespace {

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

// The bake file's pages in the page cache: drop them (cold reads) and measure what is left.
class PageCache {
  public:
    explicit PageCache(const std::string& path) : path_(path) {
        fd_ = open(path.c_str(), O_RDONLY);
        if (fd_ < 0) throw std::runtime_error(path + ": cannot open for posix_fadvise");
        bytes_ = size_t(lseek(fd_, 0, SEEK_END));
        fsync(fd_); // dirty pages cannot be dropped: write them back first
    }
    ~PageCache() { close(fd_); }
    PageCache(const PageCache&) = delete;
    PageCache& operator=(const PageCache&) = delete;
    void drop() const { posix_fadvise(fd_, 0, 0, POSIX_FADV_DONTNEED); }
    // Share of the file's pages in the page cache now (0..1).
    double residentShare() const {
        if (bytes_ == 0) return 0.0;
        void* map = mmap(nullptr, bytes_, PROT_READ, MAP_SHARED, fd_, 0);
        if (map == MAP_FAILED) return -1.0;
        const size_t page = size_t(sysconf(_SC_PAGESIZE));
        std::vector<unsigned char> in((bytes_ + page - 1) / page);
        double share = -1.0;
        if (mincore(map, bytes_, in.data()) == 0) {
            size_t resident = 0;
            for (unsigned char c : in) resident += c & 1;
            share = double(resident) / double(in.size());
        }
        munmap(map, bytes_);
        return share;
    }

  private:
    std::string path_;
    int fd_ = -1;
    size_t bytes_ = 0;
};

using Clock = std::chrono::steady_clock;

// The CPU side of streaming along a street-level walk across the town (1.5 m per frame, crossing
// sectors), no GPU work in between: each step is the runtime update plus the staging copy of the
// slots it changed (what the next frame's recordUploads would copy first).
void runtimeWalk(runtime::Renderer& renderer, float size, const std::string& bakePath, bool cold,
                 bench::Report& report) {
    runtime::WorldRuntime& rt = renderer.runtime();
    render::ProbeAtlas& atlas = renderer.frame().atlas();
    std::unique_ptr<PageCache> cache;
    if (cold) cache = std::make_unique<PageCache>(bakePath);
    const float half = 0.45f * size;
    std::vector<double> steady, crossing;
    double residentAfterDrop = 0.0;
    int drops = 0;
    const vec3 light(2.5f);
    auto step = [&](vec3 cam, double hour) {
        if (cache) {
            cache->drop();
            // Sampled, not every step: mincore maps the file, which would disturb the timing.
            if (drops++ % 256 == 0)
                residentAfterDrop = std::max(residentAfterDrop, cache->residentShare());
        }
        const auto t0 = Clock::now();
        rt.update(cam, hour, light);
        const render::StagedUploads staged = render::stageUploads(atlas);
        const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        // No frame records these copies here: mark them done, as recordUploads would.
        atlas.dirty.fill(false);
        return std::pair<double, size_t>(ms, staged.irradiance.size());
    };
    // The path starts far from the GPU view: that first update is a jump that loads the whole
    // window at once (as a first frame does); it is measured apart.
    const double jumpMs = step(vec3(-half, -half * 0.5f, 3.0f), 6.0).first;
    for (int k = 0; k < 4000; ++k) {
        const float t = float(k) / 4000.0f;
        const vec3 cam(-half + 2.0f * half * t, -half * 0.5f + half * std::sin(6.0f * t), 3.0f);
        const uint64_t readsBefore = rt.stats().streamer.totalReads;
        const double ms = step(cam, 6.0 + 12.0 * t).first;
        (rt.stats().streamer.totalReads != readsBefore ? crossing : steady).push_back(ms);
    }
    double sum = 0.0, worst = 0.0;
    std::vector<double> all = steady;
    all.insert(all.end(), crossing.begin(), crossing.end());
    for (double v : all) sum += v, worst = std::max(worst, v);
    std::sort(all.begin(), all.end());
    const double p99 = all[all.size() * 99 / 100];
    const double mean = sum / double(all.size());
    const std::string mode =
        cold ? "cold: page cache dropped before every update" : "warm: sectors in the page cache";
    fmt::print("runtime update + staging copy (CPU), {} frames, {} of them entering new sectors "
               "({}):\n",
               all.size(), crossing.size(), mode);
    if (cold)
        fmt::print("  bake file pages still cached after a drop: {:.1f} % (at most){}\n",
                   100.0 * residentAfterDrop,
                   residentAfterDrop > 0.5 ? " -- the drop did not work (tmpfs?): not cold" : "");
    fmt::print("  mean over all frames      {:8.4f} ms  (budget 0.1 ms)\n", mean);
    fmt::print("  median, same sector       {:8.4f} ms\n", median(steady));
    fmt::print("  median, reading a sector  {:8.4f} ms  (one sector per frame)\n",
               median(crossing));
    fmt::print("  99th percentile           {:8.4f} ms\n", p99);
    fmt::print("  worst frame               {:8.4f} ms  (includes the OS preempting the process)\n",
               worst);
    fmt::print("  a jump (whole window)     {:8.4f} ms  (first frame or teleport, not per frame)\n",
               jumpMs);
    const std::string at = cold ? "update cold: " : "update warm: ";
    report.add(at + "mean", mean, "ms");
    report.add(at + "median same sector", median(steady), "ms");
    report.add(at + "median reading a sector", median(crossing), "ms");
    report.add(at + "99th percentile", p99, "ms");
    report.add(at + "jump", jumpMs, "ms");
    if (cold) report.add(at + "pages cached after a drop", 100.0 * residentAfterDrop, "%");
}

} // namespace

int main(int argc, char** argv) {
    bench::Report report("bench_render", argc, argv);
    mallopt(M_MMAP_THRESHOLD, 32 << 20); // docs/design.md, "Dependencies": steadier lavapipe frame times
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    std::string bakePath;
    int frames = 5;
    uint32_t width = 1280, height = 720, seed = 1;
    float size = 200.0f;
    bool cold = false;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--cold")) {
            cold = true;
            continue;
        }
        if (i + 1 >= argc) break;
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
        ++i;
    }
    try {
        std::shared_ptr<World> world;
        if (bakePath.empty()) {
            scene::Town town;
            bakePath = bench::writeSyntheticTown(size, seed, town);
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
        report.device(gfx::describeDevice(ctx->info));
        fmt::print("device: {}\n", gfx::describeDevice(ctx->info));
        fmt::print("town {} m (seed {}), {}x{}, median of {} frames\n", size, seed, width, height,
                   frames);
        const std::string res = fmt::format(" {}x{}", width, height);
        for (const auto& name : order) {
            fmt::print("  gpu {:<9} {:8.3f} ms\n", name, median(passMs[name]));
            report.add("gpu " + name + res, median(passMs[name]), "ms");
        }
        fmt::print("  gpu {:<9} {:8.3f} ms\n", "total", median(totals));
        report.add("gpu total" + res, median(totals), "ms");

        runtimeWalk(*renderer, size, bakePath, cold, report);
        return report.finish(0);
    } catch (const std::exception& e) {
        fmt::print(stderr, "bench_render: error: {}\n", e.what());
        return report.finish(1);
    }
}
