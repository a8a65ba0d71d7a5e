// The volumetric fog's GPU cost at two output resolutions, 640x360 and 2560x1440: the three
// froxel passes (density, lighting, accumulate) work on the froxel grid (default 160x90x64),
// so their milliseconds should not depend on the output resolution (a ratio near 1). The apply
// (one fetch and a blend per pixel, fog_apply.comp) is printed apart: it is the only part that
// scales with the pixels, and in the frame it rides inside compose.
//
//   bench_fog [--frames N] [--froxels WxHxD] [--weather NAME] [--hour H]
//
// The fog is the weather's (default: the "fog" preset at 6.5 h, morning mist), lit by the main
// light of the hour, the sky and 64 point lights around the camera, with temporal reprojection.
#include "core/sun.h"
#include "core/weather.h"
#include "gfx/gfx.h"
#include "render/fog_pass.h"
#include "render/frame_lighting.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <malloc.h>
#include <string>
#include <vector>

using namespace meridian;

namespace {

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

struct Result {
    double passes = 0.0; // density + lighting + accumulate
    std::vector<std::pair<std::string, double>> perPass;
    double apply = 0.0;
};

// The surfaces of one output resolution: 40 m away in every pixel (the apply's cost does not
// depend on where they are).
struct Target {
    uint32_t width = 0, height = 0;
    gfx::Image positions, colours, result, fogOut;
};

Target createTarget(gfx::Context& ctx, const render::FogInputs& in, uint32_t width,
                    uint32_t height) {
    Target t{width, height};
    auto image = [&](const char* name) {
        return gfx::createImage(ctx, {.format = VK_FORMAT_R32G32B32A32_SFLOAT,
                                      .width = width,
                                      .height = height,
                                      .usage = VK_IMAGE_USAGE_STORAGE_BIT,
                                      .name = name});
    };
    t.positions = image("positions");
    t.colours = image("colours");
    t.result = image("fogged");
    t.fogOut = image("fog texel");
    gfx::submitOnce(ctx, [&](VkCommandBuffer cmd) {
        using namespace gfx;
        Barriers(cmd)
            .use(t.positions, transferWrite(VK_IMAGE_LAYOUT_GENERAL).discarding())
            .use(t.colours, transferWrite(VK_IMAGE_LAYOUT_GENERAL).discarding());
        const VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        const vec3 p = in.camera.position + 40.0f * in.camera.forward();
        const VkClearColorValue pos{{p.x, p.y, p.z, 1.0f}}, grey{{0.5f, 0.5f, 0.5f, 1.0f}};
        vkCmdClearColorImage(cmd, t.positions.image, VK_IMAGE_LAYOUT_GENERAL, &pos, 1, &range);
        vkCmdClearColorImage(cmd, t.colours.image, VK_IMAGE_LAYOUT_GENERAL, &grey, 1, &range);
        // recordApply declares its uses of all four from their records.
    });
    return t;
}

void destroyTarget(gfx::Context& ctx, Target& t) {
    for (gfx::Image* img : {&t.positions, &t.colours, &t.result, &t.fogOut})
        gfx::destroyImage(ctx, *img);
}

// Frames alternate between the resolutions (small, large, small, ...), so that a machine whose
// speed drifts (a shared CPU running lavapipe) slows both alike and the ratio stays meaningful.
std::vector<Result> run(gfx::Context& ctx, render::FogPass& pass, const render::FogInputs& base,
                        std::vector<Target>& targets, int frames) {
    struct Samples {
        std::vector<double> passes, apply;
        std::vector<std::vector<double>> perPass = std::vector<std::vector<double>>(3);
        std::vector<std::string> names;
    };
    std::vector<Samples> samples(targets.size());
    gfx::GpuTimer timer = gfx::createGpuTimer(ctx, 8);
    render::FogInputs in = base;
    for (int f = 0; f <= frames; ++f) {
        for (size_t ti = 0; ti < targets.size(); ++ti) {
            Target& t = targets[ti];
            in.aspect = float(t.width) / float(t.height);
            // The noise drifts as in a running game (1/30 s a frame: the history is kept).
            in.time = 23400.0 + 0.033 * double(f * int(targets.size()) + int(ti));
            gfx::submitOnce(ctx, [&](VkCommandBuffer cmd) {
                gfx::timerReset(cmd, timer);
                render::record(cmd, pass, in, &timer);
                gfx::timerBegin(cmd, timer, "fog apply");
                render::recordApply(cmd, pass, t.positions, t.colours, t.result, t.fogOut);
                gfx::timerEnd(cmd, timer);
            });
            if (f == 0) continue; // warm-up
            Samples& s = samples[ti];
            double sum = 0.0;
            s.names.clear();
            for (const auto& [name, ms] : gfx::timerResults(ctx, timer)) {
                if (name == "fog apply") {
                    s.apply.push_back(ms);
                    continue;
                }
                s.perPass[s.names.size()].push_back(ms);
                s.names.push_back(name);
                sum += ms;
            }
            s.passes.push_back(sum);
        }
    }
    gfx::destroyGpuTimer(ctx, timer);
    std::vector<Result> out;
    for (const Samples& s : samples) {
        Result r;
        r.passes = median(s.passes);
        for (size_t i = 0; i < s.names.size(); ++i)
            r.perPass.push_back({s.names[i], median(s.perPass[i])});
        r.apply = median(s.apply);
        out.push_back(r);
    }
    return out;
}

} // namespace

int main(int argc, char** argv) {
    mallopt(M_MMAP_THRESHOLD, 32 << 20); // DEPENDENCIES.md: steadier lavapipe frame times
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    int frames = 5;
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
    }
    try {
        gfx::ContextPtr ctx = gfx::createContext({});
        const WeatherState w = evaluate(loadWeather(weather), hour);
        const render::FrameLighting light = render::frameLighting(GeoLocation{}, hour, w);
        render::FogInputs in;
        in.camera.position = vec3(-30.0f, -40.0f, 6.0f);
        in.camera.target = vec3(0.0f, 0.0f, 3.0f);
        in.fog = w.fog;
        in.lightDirection = light.lightDirection;
        in.lightIrradiance = light.lightIrradiance;
        in.sky = light.sky;
        std::vector<Light> lights;
        for (int i = 0; i < 64; ++i) {
            Light l;
            l.position = vec3(-40.0f + 10.0f * float(i % 8), -40.0f + 10.0f * float(i / 8), 4.0f);
            l.intensity = 80.0f;
            l.range = 12.0f;
            l.nightOnly = false;
            lights.push_back(l);
        }
        in.lights = lights;
        render::FogPass pass = render::createFogPass(*ctx, settings);
        render::enableFogApply(*ctx, pass);
        std::vector<Target> targets = {createTarget(*ctx, in, 640, 360),
                                       createTarget(*ctx, in, 2560, 1440)};
        const std::vector<Result> results = run(*ctx, pass, in, targets, frames);
        const Result& small = results[0];
        const Result& large = results[1];
        for (Target& t : targets) destroyTarget(*ctx, t);
        render::destroy(*ctx, pass);

        fmt::print("device: {}\n", gfx::describeDevice(ctx->info));
        fmt::print("fog '{}' at {} h, {}x{}x{} froxels, {} m, 64 point lights, median of {} "
                   "frames (alternating resolutions)\n",
                   weather, hour, settings.width, settings.height, settings.slices, settings.range,
                   frames);
        for (size_t i = 0; i < small.perPass.size(); ++i)
            fmt::print("  gpu {:<15} {:9.3f} ms at 640x360  {:9.3f} ms at 2560x1440\n",
                       small.perPass[i].first, small.perPass[i].second, large.perPass[i].second);
        fmt::print("  gpu {:<15} {:9.3f} ms at 640x360  {:9.3f} ms at 2560x1440\n", "fog passes",
                   small.passes, large.passes);
        fmt::print("  ratio 2560x1440 / 640x360 of the fog passes: {:.3f} (16x the pixels)\n",
                   large.passes / std::max(small.passes, 1e-9));
        fmt::print("  gpu {:<15} {:9.3f} ms at 640x360  {:9.3f} ms at 2560x1440 (per pixel; "
                   "in the frame it is part of compose)\n",
                   "apply", small.apply, large.apply);
        return 0;
    } catch (const std::exception& e) {
        fmt::print(stderr, "bench_fog: error: {}\n", e.what());
        return 1;
    }
}
