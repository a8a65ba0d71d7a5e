// GPU rain's cost per frame at about 100k and 1M live drops (docs/rain.md): the simulation
// (update + spawn + finalize, shaders/rain_*.comp.glsl) and each streak path (geometry shader,
// vertex-shader instancing) drawn over the same drops, in a street of the procedural town with
// its rain map, depth-tested against the town's G-buffer.
//
//   bench_rain [--frames N] [--resolution WxH] [--drops N[,N...]] [--json]
//
// Each size fills the window on its first frame (warm start), then runs N timed frames (default
// 3: lavapipe is slow) and prints the median GPU milliseconds of each part, the simulated drops
// and the drops in the clusters that were drawn.
#include "bench/bench_report.h"
#include "gfx/gfx.h"
#include "render/rain_pass.h"
#include "scene/town.h"
#include "tests/render/pass_harness.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

using namespace meridian;
using scene::generateTownWithInfo;
using scene::RayScene;
using scene::Town;
using scene::TownParams;

namespace {

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

struct Options {
    uint32_t width = 640, height = 360, frames = 3;
    std::vector<uint32_t> sizes = {100000, 1000000};
};

// The command line; false (after saying why on stderr) for a usage error.
bool parseOptions(int argc, char** argv, Options& o) {
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const bool more = i + 1 < argc;
        if (a == "--resolution" && more) {
            if (std::sscanf(argv[++i], "%ux%u", &o.width, &o.height) != 2 || o.width == 0 ||
                o.height == 0) {
                std::fprintf(stderr, "bench_rain: --resolution '%s': expected WxH\n", argv[i]);
                return false;
            }
        } else if (a == "--frames" && more) {
            o.frames = uint32_t(std::max(1, std::atoi(argv[++i])));
        } else if (a == "--drops" && more) {
            o.sizes.clear();
            std::stringstream list(argv[++i]);
            for (std::string n; std::getline(list, n, ',');)
                o.sizes.push_back(uint32_t(std::max(9, std::atoi(n.c_str()))));
        } else {
            std::fprintf(stderr,
                         "usage: bench_rain [--frames N] [--resolution WxH] [--drops N[,N...]] "
                         "[--json]\n");
            return false;
        }
    }
    return true;
}

// Settings for about `n` live drops in the 9 clusters round the camera.
render::RainSettings settingsFor(uint32_t n) {
    render::RainSettings s;
    s.above = 20.0f;
    s.below = 2.0f;
    s.capacity = uint32_t(double(n) * 1.3 / 9.0) * 9;
    // The warm start fills 9 columns of cluster area x (above + below) at this density; a tenth
    // more for the spawns the rain map refuses under roofs.
    s.density = 1.1f * float(n) / (9.0f * s.clusterSize * s.clusterSize * (s.above + s.below));
    return s;
}

// Full rain, a light wind, a grey sky and a high sun.
render::RainInputs inputsFor(const render::Camera& cam, float aspect) {
    render::RainInputs in;
    in.camera = cam;
    in.aspect = aspect;
    in.intensity = 1.0f;
    in.wind = vec3(1.5f, 0.5f, 0.0f);
    in.lightDirection = glm::normalize(vec3(0.3f, -0.4f, 0.8f));
    in.lightIrradiance = vec3(0.6f);
    in.sky = {vec3(0.3f), vec3(0.3f), vec3(0.3f), vec3(0.3f), vec3(0.45f), vec3(0.05f)};
    return in;
}

// One size of about `n` drops: the warm start, then o.frames timed frames of the simulation and
// both streak paths over the same drops (one draw pass per path); prints the row and reports it.
void benchDrops(gfx::Context& ctx, const test::GBufferHarness& g, const HeightField& map,
                const render::Camera& cam, const Options& o, uint32_t n, bench::Report& report) {
    const VkExtent2D extent{o.width, o.height};
    const render::RainSettings s = settingsFor(n);
    render::RainSimulatePass pass = render::createRainSimulatePass(ctx, s, &map);
    render::RainDrawPass instanced =
        render::createRainDrawPass(ctx, s, render::RainRenderPath::Instanced);
    render::RainDrawPass gsDraw;
    if (ctx.features.geometryShader) {
        gsDraw = render::createRainDrawPass(ctx, s, render::RainRenderPath::GeometryShader);
        render::resize(ctx, gsDraw, extent);
    }
    render::resize(ctx, pass, extent);
    render::resize(ctx, instanced, extent);
    const render::RainInputs in = inputsFor(cam, float(o.width) / float(o.height));
    gfx::GpuTimer timer = gfx::createGpuTimer(ctx, 8);
    std::vector<double> sim, gs, inst;
    render::RainStats st;
    for (uint32_t f = 0; f <= o.frames; ++f) {
        gfx::submitOnce(ctx, [&](VkCommandBuffer cmd) {
            gfx::timerReset(cmd, timer);
            gfx::timerBegin(cmd, timer, "simulate");
            render::record(cmd, pass, in, g.gbuffer.position);
            gfx::timerEnd(cmd, timer);
            if (ctx.features.geometryShader) {
                gfx::timerBegin(cmd, timer, "gs");
                render::record(cmd, gsDraw, pass, g.gbuffer.depth);
                gfx::timerEnd(cmd, timer);
            }
            gfx::timerBegin(cmd, timer, "instanced");
            render::record(cmd, instanced, pass, g.gbuffer.depth);
            gfx::timerEnd(cmd, timer);
        });
        st = render::rainStats(pass);
        if (f == 0) continue; // the warm start
        for (auto& [name, ms] : gfx::timerResults(ctx, timer)) {
            if (name == "simulate") sim.push_back(ms);
            if (name == "gs") gs.push_back(ms);
            if (name == "instanced") inst.push_back(ms);
        }
    }
    fmt::print("{:>10} {:>10} {:>10} {:>14.3f} {:>14} {:>14.3f}\n", n, st.simulated, st.drawn,
               median(sim),
               ctx.features.geometryShader ? fmt::format("{:.3f}", median(gs)) : std::string("n/a"),
               median(inst));
    const std::string at = fmt::format("{} drops, {}x{}: ", n, o.width, o.height);
    report.add(at + "simulated", double(st.simulated), "drops");
    report.add(at + "simulate", median(sim), "ms");
    if (ctx.features.geometryShader) report.add(at + "geometry-shader draw", median(gs), "ms");
    report.add(at + "instanced draw", median(inst), "ms");
    gfx::destroyGpuTimer(ctx, timer);
    render::destroy(ctx, instanced);
    render::destroy(ctx, gsDraw);
    render::destroy(ctx, pass);
}

} // namespace

int main(int argc, char** argv) {
    bench::Report report("bench_rain", argc, argv);
    Options o;
    if (!parseOptions(argc, argv, o)) return report.finish(2);
    try {
        const Town town = generateTownWithInfo(TownParams{1, 96.0f});
        gfx::ContextPtr owner = gfx::createContext({});
        gfx::Context& ctx = *owner;
        test::GBufferHarness g(ctx, town.world);
        const VkExtent2D extent{o.width, o.height};
        const float ground = town.info.groundHeight(0.0f);
        render::Camera cam;
        cam.position = vec3(0.5f, -20.0f, ground + 2.0f);
        cam.target = vec3(0.5f, 10.0f, ground + 4.0f);
        g.prepare(extent);
        gfx::submitOnce(ctx, [&](VkCommandBuffer cmd) { g.record(cmd, cam); });
        const HeightField map = bake::buildWorldMaps(RayScene(g.flat), g.flat.bounds).rain;

        fmt::print("bench_rain: {}x{}, {} timed frames, device {}\n", o.width, o.height, o.frames,
                   gfx::describeDevice(ctx.info));
        report.device(gfx::describeDevice(ctx.info));
        fmt::print("{:>10} {:>10} {:>10} {:>14} {:>14} {:>14}\n", "target", "simulated", "drawn",
                   "simulate ms", "gs draw ms", "instanced ms");
        for (uint32_t n : o.sizes) benchDrops(ctx, g, map, cam, o, n, report);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_rain: %s\n", e.what());
        return report.finish(1);
    }
    return report.finish(0);
}
