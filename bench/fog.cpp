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

Result run(gfx::Context& ctx, render::FogPass& pass, const render::FogInputs& base,
           uint32_t width, uint32_t height, int frames) {
    render::FogInputs in = base;
    in.aspect = float(width) / float(height);
    auto image = [&](const char* name) {
        return gfx::createImage(ctx, {.format = VK_FORMAT_R32G32B32A32_SFLOAT,
                                      .width = width,
                                      .height = height,
                                      .usage = VK_IMAGE_USAGE_STORAGE_BIT,
                                      .name = name});
    };
    // Surfaces 40 m away in every pixel (the apply's cost does not depend on where they are).
    gfx::Image positions = image("positions"), colours = image("colours");
    gfx::Image result = image("fogged"), fogOut = image("fog texel");
    gfx::submitOnce(ctx, [&](VkCommandBuffer cmd) {
        using namespace gfx;
        std::vector<VkImageMemoryBarrier2> b;
        for (const Image* img : {&positions, &colours, &result, &fogOut})
            b.push_back(imageBarrier(*img, VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE,
                                     VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_CLEAR_BIT,
                                     VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_GENERAL));
        pipelineBarrier(cmd, b);
        const VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        const vec3 p = in.camera.position + 40.0f * in.camera.forward();
        const VkClearColorValue pos{{p.x, p.y, p.z, 1.0f}}, grey{{0.5f, 0.5f, 0.5f, 1.0f}};
        vkCmdClearColorImage(cmd, positions.image, VK_IMAGE_LAYOUT_GENERAL, &pos, 1, &range);
        vkCmdClearColorImage(cmd, colours.image, VK_IMAGE_LAYOUT_GENERAL, &grey, 1, &range);
        b.clear();
        for (const Image* img : {&positions, &colours, &result, &fogOut})
            b.push_back(imageBarrier(*img, VK_PIPELINE_STAGE_2_CLEAR_BIT,
                                     VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_GENERAL,
                                     VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                     VK_ACCESS_2_SHADER_STORAGE_READ_BIT |
                                         VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                                     VK_IMAGE_LAYOUT_GENERAL));
        pipelineBarrier(cmd, b);
    });

    gfx::GpuTimer timer = gfx::createGpuTimer(ctx, 8);
    std::vector<double> passes, apply;
    std::vector<std::vector<double>> perPass(3);
    std::vector<std::string> names;
    for (int f = 0; f <= frames; ++f) {
        in.time = 23400.0 + 0.033 * f; // the noise drifts as in a running game
        gfx::submitOnce(ctx, [&](VkCommandBuffer cmd) {
            gfx::timerReset(cmd, timer);
            render::record(cmd, pass, in, &timer);
            gfx::timerBegin(cmd, timer, "fog apply");
            render::recordApply(cmd, pass, positions, colours, result, fogOut);
            gfx::timerEnd(cmd, timer);
        });
        if (f == 0) continue; // warm-up
        double sum = 0.0;
        names.clear();
        for (const auto& [name, ms] : gfx::timerResults(ctx, timer)) {
            if (name == "fog apply") {
                apply.push_back(ms);
                continue;
            }
            perPass[names.size()].push_back(ms);
            names.push_back(name);
            sum += ms;
        }
        passes.push_back(sum);
    }
    Result r;
    r.passes = median(passes);
    for (size_t i = 0; i < names.size(); ++i) r.perPass.push_back({names[i], median(perPass[i])});
    r.apply = median(apply);
    gfx::destroyGpuTimer(ctx, timer);
    for (gfx::Image* img : {&positions, &colours, &result, &fogOut}) gfx::destroyImage(ctx, *img);
    return r;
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
        const Result small = run(*ctx, pass, in, 640, 360, frames);
        const Result large = run(*ctx, pass, in, 2560, 1440, frames);
        render::destroy(*ctx, pass);

        fmt::print("device: {}\n", gfx::describeDevice(ctx->info));
        fmt::print("fog '{}' at {} h, {}x{}x{} froxels, {} m, median of {} frames\n", weather,
                   hour, settings.width, settings.height, settings.slices, settings.range, frames);
        for (size_t i = 0; i < small.perPass.size(); ++i)
            fmt::print("  gpu {:<15} {:9.3f} ms at 640x360  {:9.3f} ms at 2560x1440\n",
                       small.perPass[i].first, small.perPass[i].second,
                       large.perPass[i].second);
        fmt::print("  gpu {:<15} {:9.3f} ms at 640x360  {:9.3f} ms at 2560x1440\n",
                   "fog passes", small.passes, large.passes);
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
