// The SSR pass's cost on the harbour town (scene/town.h), dry and wet: the renderer's G-buffer of
// fixed views, then SSR frames timed step by step (GPU timestamps: tile mask, march, blur,
// upsample) with the number of tiles the mask listed. The lighting layers SSR reflects are the
// G-buffer's albedo (the cost does not depend on what is reflected). Prints the mean GPU ms per
// step and in total for each view and wetness (docs/ssr.md "Cost").
//
//   bench_ssr [--resolution WxH] [--frames N] [--size M] [--seed N] [--json]
#include "bench/bench_report.h"
#include "gfx/gfx.h"
#include "render/ssr_pass.h"
#include "scene/town.h"
#include "tests/render/pass_harness.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

using namespace meridian;

namespace {

struct View {
    const char* name;
    vec3 position, target; // as fractions of the town's half size (x, y) and metres above ground
};

// The `meridian render` default camera (above the plaza), street level, and a long view.
const View kViews[] = {{"above", {-0.5f, -0.6667f, 18.0f}, {0.0f, 0.0f, 0.0f}},
                       {"street", {-0.12f, -0.20f, 2.0f}, {0.05f, 0.05f, 1.0f}},
                       {"long", {-0.45f, -0.05f, 5.0f}, {0.25f, 0.05f, 2.0f}}};

} // namespace

int main(int argc, char** argv) {
    bench::Report report("bench_ssr", argc, argv);
    uint32_t width = 320, height = 180, frames = 8, seed = 3;
    float size = 96.0f;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const bool more = i + 1 < argc;
        if (a == "--resolution" && more) {
            if (std::sscanf(argv[++i], "%ux%u", &width, &height) != 2 || width == 0 ||
                height == 0) {
                std::fprintf(stderr, "bench_ssr: --resolution '%s': expected WxH\n", argv[i]);
                return report.finish(2);
            }
        } else if (a == "--frames" && more) {
            frames = uint32_t(std::max(1, std::atoi(argv[++i])));
        } else if (a == "--size" && more) {
            size = float(std::atof(argv[++i]));
        } else if (a == "--seed" && more) {
            seed = uint32_t(std::atoi(argv[++i]));
        } else {
            std::fprintf(stderr, "usage: bench_ssr [--resolution WxH] [--frames N] [--size M] "
                                 "[--seed N] [--json]\n");
            return report.finish(2);
        }
    }
    try {
        const scene::Town town = scene::generateTownWithInfo(scene::TownParams{seed, size});
        gfx::ContextPtr owner = gfx::createContext({});
        gfx::Context& ctx = *owner;
        test::GBufferHarness g(ctx, town.world);
        render::SsrPass ssr = render::createSsrPass(ctx);
        gfx::GpuTimer timer = gfx::createGpuTimer(ctx, 8);
        const VkExtent2D e{width, height};
        g.prepare(e);
        render::resize(ctx, ssr, e);
        fmt::print(
            "SSR cost: town {} m (seed {}), {}x{} ({} tiles), {} frames per case, device {}\n",
            size, seed, width, height, ssr.tileCount.width * ssr.tileCount.height, frames,
            ctx.info.name);
        report.device(gfx::describeDevice(ctx.info));
        const float hs = town.info.halfSize;
        for (const float wetness : {0.0f, 1.0f}) {
            for (const View& v : kViews) {
                render::Camera cam;
                cam.position = vec3(v.position.x * hs, v.position.y * hs,
                                    town.info.groundHeight(v.position.y * hs) + v.position.z);
                cam.target = vec3(v.target.x * hs, v.target.y * hs,
                                  town.info.groundHeight(v.target.y * hs) + v.target.z);
                gfx::submitOnce(ctx, [&](VkCommandBuffer cmd) { g.record(cmd, cam, wetness); });
                const render::SsrView view{
                    test::GBufferHarness::viewProj(cam, e), cam.position, {}};
                const gfx::Image* layer = &g.gbuffer.albedo;
                std::map<std::string, double> sum;
                double total = 0.0;
                // One frame untimed first: lavapipe compiles the pipelines on their first use.
                gfx::submitOnce(ctx, [&](VkCommandBuffer cmd) {
                    render::record(cmd, ssr, g.gbuffer, render::SsrInputs{layer, layer, layer},
                                   view);
                });
                ssr.stepScopes = true; // one scope per step
                for (uint32_t f = 0; f < frames; ++f) {
                    gfx::submitOnce(ctx, [&](VkCommandBuffer cmd) {
                        gfx::timerReset(cmd, timer);
                        render::record(cmd, ssr, g.gbuffer, render::SsrInputs{layer, layer, layer},
                                       view, &timer);
                    });
                    for (auto& [name, ms] : gfx::timerResults(ctx, timer)) {
                        sum[name] += ms;
                        total += ms;
                    }
                }
                const uint32_t tiles = render::readListedTiles(ctx, ssr);
                const uint32_t pixels = render::readMarchedPixels(ctx, ssr);
                const auto ms = [&](const char* name) { return sum[name] / frames; };
                fmt::print("  {} {:7s} tiles {:4d} rays {:5d}   tiles {:6.3f}  march {:6.3f}  blur "
                           "{:6.3f}  "
                           "upsample {:6.3f}   total {:6.3f} ms\n",
                           wetness > 0.0f ? "wet" : "dry", v.name, tiles, pixels, ms("ssr tiles"),
                           ms("ssr march"), ms("ssr blur"), ms("ssr upsample"), total / frames);
                report.add(fmt::format("{} {} {}x{}: total", wetness > 0.0f ? "wet" : "dry", v.name,
                                       width, height),
                           total / frames, "ms");
            }
        }
        gfx::destroyGpuTimer(ctx, timer);
        render::destroy(ctx, ssr);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_ssr: error: %s\n", e.what());
        return report.finish(1);
    }
    return report.finish(0);
}
