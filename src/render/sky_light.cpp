#include "render/sky_light.h"

#include "core/colour.h"
#include "core/error.h"
#include "render/frame_lighting.h"

namespace meridian::render {

SkyLightSample skyLightAt(gfx::Context& ctx, SkyPass& sky, const GeoLocation& where,
                          const WeatherPreset& preset, double hour, vec3 camera) {
    if (const std::string problem = geoLocationProblem(where); !problem.empty())
        fail("sky light: {}", problem);
    return skyLightAt(ctx, sky, where, mainLight(where, hour), preset, hour, camera);
}

SkyLightSample skyLightAt(gfx::Context& ctx, SkyPass& sky, const GeoLocation& where,
                          const MainLight& ml, const WeatherPreset& preset, double hour,
                          vec3 camera) {
    if (const std::string problem = geoLocationProblem(where); !problem.empty())
        fail("sky light: {}", problem);
    const WeatherState weather = evaluate(preset, hour, where);
    const FrameLighting light = frameLighting(ml, hour, weather);
    SkyLightSample s;
    s.hour = hour;
    s.isSun = ml.isSun;
    s.elevationDeg = ml.isSun ? ml.sun.elevationDeg : ml.moon.elevationDeg;
    s.sunElevationDeg = ml.sun.elevationDeg;
    s.irradiance = light.lightIrradiance;
    s.intensity = luminance(s.irradiance);
    s.colour = s.intensity > 0.0f ? s.irradiance / s.intensity : vec3(0.0f);
    s.physicalSky = light.atmosphere;
    for (size_t f = 0; f < 6; ++f) s.ambient[f] = light.sky[f];
    if (light.atmosphere) {
        // The frame's own steps (FrameRenderer::updateSky): the LUTs for these inputs, then the
        // clouds and the night-sky floor.
        SkyInputs in = light.skyInputs;
        in.camera = camera;
        update(ctx, sky, in);
        s.ambient = applyClouds(sky, light.clouds);
    }
    return s;
}

} // namespace meridian::render
