// The SSAO pass against its ground truth: on fixed views of the harbour town (scene/scene.h
// loadScene), the renderer's G-buffer is rendered, SSAO accumulates N frames, and the result is
// compared with ambient occlusion traced by Embree from the same pixels' positions and normals
// with the same radius and estimator (src/reference/ssao_reference.cpp). Prints the mean squared
// error per view, its mean, what "AO = 1 everywhere" would score, and the GPU ms of the pass.
//
//   bench_ssao [--resolution WxH] [--frames N] [--rays N] [--half] [--size M] [--seed N] [--json]
#include "bench/bench_report.h"
#include "gfx/gfx.h"
#include "render/ssao_pass.h"
#include "reference/ssao_reference.h"
#include "scene/raytrace.h"
#include "scene/scene.h"
#include "scene/town.h"
#include "tests/render/pass_harness.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

using namespace meridian;
using scene::generateTownWithInfo;
using scene::RayScene;
using scene::Town;
using scene::TownParams;

namespace {

struct View {
    const char* name;
    vec3 position, target; // as fractions of the town's half size (x, y) and metres above ground
};

// Street level, a plaza from above, and a long view down the town.
const View kViews[] = {{"street", {-0.12f, -0.20f, 2.0f}, {0.05f, 0.05f, 1.0f}},
                       {"above", {-0.30f, -0.35f, 14.0f}, {0.0f, 0.0f, 0.0f}},
                       {"long", {-0.45f, -0.05f, 5.0f}, {0.25f, 0.05f, 2.0f}}};

} // namespace

int main(int argc, char** argv) {
    bench::Report report("bench_ssao", argc, argv);
    uint32_t width = 320, height = 180, frames = 16, rays = 256, seed = 1;
    float size = 96.0f;
    bool half = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const bool more = i + 1 < argc;
        if (a == "--resolution" && more) {
            if (std::sscanf(argv[++i], "%ux%u", &width, &height) != 2 || width == 0 ||
                height == 0) {
                std::fprintf(stderr, "bench_ssao: --resolution '%s': expected WxH\n", argv[i]);
                return report.finish(2);
            }
        } else if (a == "--frames" && more) {
            frames = uint32_t(std::max(1, std::atoi(argv[++i])));
        } else if (a == "--rays" && more) {
            rays = uint32_t(std::max(1, std::atoi(argv[++i])));
        } else if (a == "--size" && more) {
            size = float(std::atof(argv[++i]));
        } else if (a == "--seed" && more) {
            seed = uint32_t(std::atoi(argv[++i]));
        } else if (a == "--half") {
            half = true;
        } else {
            std::fprintf(stderr,
                         "usage: bench_ssao [--resolution WxH] [--frames N] [--rays N] [--half] "
                         "[--size M] [--seed N] [--json]\n");
            return report.finish(2);
        }
    }
    try {
        const Town town = generateTownWithInfo(TownParams{seed, size});
        gfx::ContextPtr owner = gfx::createContext({});
        gfx::Context& ctx = *owner;
        test::GBufferHarness g(ctx, town.world);
        const RayScene rayScene(g.flat);
        render::SsaoSettings settings;
        settings.halfResolution = half;
        render::SsaoPass ssao = render::createSsaoPass(ctx, settings);
        gfx::GpuTimer timer = gfx::createGpuTimer(ctx, 4);
        const VkExtent2D e{width, height};
        g.prepare(e);
        render::resize(ctx, ssao, e);
        fmt::print("SSAO vs Embree ground truth: town {} m (seed {}), {}x{}{}, {} frames, {} rays "
                   "per pixel, radius {} m, device {}\n",
                   size, seed, width, height, half ? " (half-resolution SSAO)" : "", frames, rays,
                   settings.radius, ctx.info.name);
        report.device(gfx::describeDevice(ctx.info));
        double sumMse = 0.0, sumOne = 0.0, sumMs = 0.0;
        int msCount = 0;
        const float hs = town.info.halfSize;
        for (const View& v : kViews) {
            render::Camera cam;
            cam.position = vec3(v.position.x * hs, v.position.y * hs,
                                town.info.groundHeight(v.position.y * hs) + v.position.z);
            cam.target = vec3(v.target.x * hs, v.target.y * hs,
                              town.info.groundHeight(v.target.y * hs) + v.target.z);
            render::resetHistory(ssao);
            gfx::submitOnce(ctx, [&](VkCommandBuffer cmd) { g.record(cmd, cam); });
            const render::SsaoCamera sc{test::GBufferHarness::viewProj(cam, e), cam.position};
            for (uint32_t f = 0; f < frames; ++f) {
                gfx::submitOnce(ctx, [&](VkCommandBuffer cmd) {
                    gfx::timerReset(cmd, timer);
                    gfx::timerBegin(cmd, timer, "ssao");
                    render::record(cmd, ssao, g.gbuffer, sc);
                    gfx::timerEnd(cmd, timer);
                });
                for (auto& [name, ms] : gfx::timerResults(ctx, timer)) {
                    sumMs += ms;
                    ++msCount;
                }
            }
            const ImageF ao = g.read(ssao.ao);
            const ImageF pos = g.read(g.gbuffer.position);
            const ImageF nrm = g.read(g.gbuffer.normal);
            const ImageF ref = reference::referenceAo(rayScene, pos, nrm, settings.radius, rays);
            const double mse = reference::aoMeanSquaredError(ao, ref, pos);
            const double one =
                reference::aoMeanSquaredError(makeImageF(width, height, vec4(1.0f)), ref, pos);
            fmt::print("  {:8s} MSE {:.5f}   (AO = 1 everywhere: {:.5f})\n", v.name, mse, one);
            report.add(fmt::format("{} view MSE", v.name), mse, "");
            sumMse += mse;
            sumOne += one;
        }
        const double n = double(std::size(kViews));
        fmt::print("  mean     MSE {:.5f}   (AO = 1 everywhere: {:.5f})\n", sumMse / n, sumOne / n);
        fmt::print("  GPU      {:.3f} ms per SSAO frame (mean of {})\n",
                   msCount ? sumMs / msCount : 0.0, msCount);
        report.add("mean MSE", sumMse / n, "");
        report.add("mean MSE of AO = 1", sumOne / n, "");
        report.add(fmt::format("SSAO pass {}x{}{}", width, height, half ? " (half)" : ""),
                   msCount ? sumMs / msCount : 0.0, "ms");
        gfx::destroyGpuTimer(ctx, timer);
        render::destroy(ctx, ssao);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_ssao: error: %s\n", e.what());
        return report.finish(1);
    }
    return report.finish(0);
}
