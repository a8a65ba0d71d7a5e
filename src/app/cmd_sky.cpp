// `meridian sky --bake FILE --weather W --time H --out SKY.exr [--width N] [--json]`: the light
// of a bake's place at an hour under a physically based (version-2) weather, for an outside
// renderer: the sky's radiance as a lat-long EXR, and the main light's direction and irradiance
// and the ambient cube the renderer uses, printed (or as JSON). docs/sky.md ("The sky for an
// outside renderer") defines the mapping and the units; bench/pathtracer/ uses it to light a
// Cycles render of the town with the same sky the probes are de-normalized by.
//
// The radiance is the CPU reference of the atmosphere (render/atmosphere_reference.h), not the
// sky-view LUT: it is what the LUT approximates (within a few per cent, tests/render/sky_test.cpp),
// so a comparison against it counts the renderer's sky approximations as the renderer's error.
#include "app/cli_checks.h"
#include "app/command.h"
#include "app/day_light.h"
#include "core/error.h"
#include "core/image.h"
#include "core/log.h"
#include "core/weather.h"
#include "probes/bakefile.h"
#include "probes/lights.h"
#include "render/atmosphere.h"
#include "render/atmosphere_reference.h"
#include "render/frame_lighting.h"
#include "render/sky_pass.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <tbb/parallel_for.h>

#include <cmath>
#include <memory>

namespace meridian::app {

namespace {

using Json = nlohmann::json;

struct SkyOptions {
    std::string bake, weather, out;
    double time = 12.0;
    int width = 512;
    int steps = 256;
    bool json = false;
};

// Direction of pixel (x, y) of a W x W/2 lat-long map: azimuth from +X (east) towards +Y
// (north), elevation from +90 degrees at the top row to -90 at the bottom one, pixel centres.
vec3 latLongDirection(int x, int y, int w, int h) {
    const double phi = 2.0 * kPi * (x + 0.5) / w;
    const double elevation = 0.5 * kPi - kPi * (y + 0.5) / h;
    return vec3(float(std::cos(elevation) * std::cos(phi)),
                float(std::cos(elevation) * std::sin(phi)), float(std::sin(elevation)));
}

// The sky of a version-2 weather as the frame computes it (sky_pass.cpp update and
// applyClouds), with the reference's radiance in place of the LUTs: the sun's sky and the night
// light's, the clouds' uniform grey by the cover, and the night-sky floor. Zero below the
// horizon: the probes' sky set counts only rays that leave upwards (docs/baker.md, "The sky set").
ImageF skyRadianceMap(const render::FrameLighting& l, const shared::AtmosphereConstants& a,
                      int width, int steps) {
    const int height = width / 2;
    struct Light {
        vec3 direction, irradiance;
    };
    const Light lights[2] = {{l.skyInputs.sunDirection, l.skyInputs.sunIrradiance},
                             {l.skyInputs.nightDirection, l.skyInputs.nightIrradiance}};
    const render::AtmosphereReference ref(a);
    const float r = a.radii.x + a.camera.w;
    const float cover = glm::clamp(l.clouds.cover, 0.0f, 1.0f);
    vec3 overcast(0.0f);
    if (cover > 0.0f) {
        // applyClouds: kCloudDiffuse of the light on a horizontal surface above the clouds.
        const vec3 sunDir = glm::normalize(lights[0].direction);
        const vec3 sunGround = lights[0].irradiance *
                               render::atmosphereTransmittanceTowards(a, a.camera.w, sunDir) *
                               std::max(sunDir.z, 0.0f);
        const vec3 up = lights[0].irradiance * ref.ambientCube(r, sunDir)[shared::kSkyCubePosZ];
        overcast = vec3(render::kCloudDiffuse * luminance(sunGround + up) / float(kPi));
    }
    ImageF image;
    image.width = uint32_t(width);
    image.height = uint32_t(height);
    image.rgba.assign(size_t(width) * size_t(height) * 4, 0.0f);
    tbb::parallel_for(0, height / 2, [&](int y) {
        for (int x = 0; x < width; ++x) {
            const vec3 d = latLongDirection(x, y, width, height);
            vec3 clear(0.0f);
            for (const Light& li : lights)
                if (glm::length(li.irradiance) > 0.0f)
                    clear +=
                        li.irradiance * ref.skyRadiance(r, d, glm::normalize(li.direction), steps);
            const vec3 L =
                (1.0f - cover) * clear + cover * overcast + render::kNightSkyFloorRadiance;
            float* px = &image.rgba[(size_t(y) * width + size_t(x)) * 4];
            px[0] = L.x, px[1] = L.y, px[2] = L.z, px[3] = 1.0f;
        }
    });
    for (int y = height / 2; y < height; ++y)
        for (int x = 0; x < width; ++x) image.rgba[(size_t(y) * width + size_t(x)) * 4 + 3] = 1.0f;
    return image;
}

Json vec3Json(vec3 v) {
    return Json::array({v.x, v.y, v.z});
}

int runSky(const SkyOptions& o) {
    if (o.width < 8 || o.width % 4 != 0)
        throw CLI::ValidationError("--width",
                                   fmt::format("{} is not a multiple of 4 from 8 on", o.width));
    checkOutputFile(o.out, "--out");
    const WeatherPreset weather = loadWeather(o.weather);
    const probes::Bake b = probes::readBake(o.bake);
    const DayLightSource source = dayLightSource(b);
    const MainLight ml = probes::lightAtHour(source.lights, source.times, source.where, o.time);
    const render::FrameLighting l =
        render::frameLighting(ml, o.time, evaluate(weather, o.time, source.where));
    if (!l.atmosphere)
        fail("{}: weather '{}' is a version-1 preset (a hand-made ambient cube): it has no sky "
             "radiance to write; use a version-2 preset such as clear",
             o.weather, weather.name);
    // The ambient cube the renderer de-normalizes the probes' sky set by (the sky pass on the
    // GPU, as `probe --weather` gets it).
    gfx::ContextPtr ctx = gfx::createContext({});
    DaySky sky(*ctx);
    const DayLight dl = dayLight(source, weather, o.time, &sky);
    // The atmosphere as the sky pass sets it up for the sun (camera at sea level): the map's
    // medium, and the sun's angular radius printed below.
    const shared::AtmosphereConstants a = render::makeAtmosphereConstants(
        l.skyInputs.atmosphere, l.skyInputs.sunDirection, vec3(0.0f));
    writeExr(o.out, skyRadianceMap(l, a, o.width, o.steps));

    Json cube = Json::array();
    for (const vec3& f : dl.sky) cube.push_back(vec3Json(f));
    const Json j = {
        {"bake", o.bake},
        {"weather", weather.name},
        {"hour", o.time},
        {"sky_map", o.out},
        {"width", o.width},
        {"height", o.width / 2},
        {"mapping", "lat-long: azimuth from +X towards +Y, elevation +90 at the top row"},
        {"main_light",
         {{"direction", vec3Json(dl.direction)},
          {"irradiance", vec3Json(dl.irradiance)},
          {"is_sun", dl.isSun},
          {"angular_radius", dl.isSun ? a.radii.w : shared::kMoonAngularRadius}}},
        {"ambient_cube", cube}};
    if (o.json) {
        fmt::print("{}\n", j.dump());
    } else {
        fmt::print("{}: {} at {} h, {}x{} lat-long; main light ({:.4f}, {:.4f}, {:.4f}) towards "
                   "({:.3f}, {:.3f}, {:.3f})\n",
                   o.out, weather.name, o.time, o.width, o.width / 2, dl.irradiance.x,
                   dl.irradiance.y, dl.irradiance.z, dl.direction.x, dl.direction.y,
                   dl.direction.z);
    }
    return 0;
}

} // namespace

MERIDIAN_COMMAND(
    sky, "The sky of a bake's place at an hour as a lat-long EXR, for an outside renderer",
    [](CLI::App& cmd) {
        auto o = std::make_shared<SkyOptions>();
        cmd.add_option("--bake", o->bake, "The .mbake file (its place, date and main light)")
            ->required();
        cmd.add_option("--weather", o->weather,
                       "A version-2 weather: a preset name or a .json file")
            ->required();
        cmd.add_option("--time", o->time, "Hour of the day [0, 24)")
            ->capture_default_str()
            ->check(CLI::Range(0.0, 24.0));
        cmd.add_option("--out", o->out, "The .exr file (linear radiance, main-light units)")
            ->required();
        cmd.add_option("--width", o->width, "Map width in pixels (height: width / 2)")
            ->capture_default_str();
        cmd.add_option("--steps", o->steps, "Integration steps per view ray")
            ->capture_default_str()
            ->check(CLI::Range(16, 4096));
        cmd.add_flag("--json", o->json, "Print the main light and the ambient cube as JSON");
        return [o] { return runSky(*o); };
    });

} // namespace meridian::app
