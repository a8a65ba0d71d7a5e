#include "app/day_light.h"

#include "probes/lights.h"
#include "render/frame_lighting.h"
#include "render/sky_light.h"

#include <algorithm>
#include <cmath>

namespace meridian::app {

DayLightSource dayLightSource(const probes::Bake& bake) {
    return {bake.location, bake.settings.times, bake.lights};
}

DaySky::DaySky(gfx::Context& c) : ctx(c), pass(render::createSkyPass(c)) {}

DaySky::~DaySky() {
    render::destroy(ctx, pass);
}

DayLight dayLight(const DayLightSource& source, const WeatherPreset& weather, double hour,
                  DaySky* sky) {
    // Renderer::lightingFor's light and the weather as its callers evaluate it (cmd_render.cpp,
    // viewer/window.cpp): at the bake's place, keyed by the real sun there.
    const MainLight ml = probes::lightAtHour(source.lights, source.times, source.where, hour);
    const render::FrameLighting l =
        render::frameLighting(ml, hour, evaluate(weather, hour, source.where));
    DayLight d;
    d.hour = hour;
    d.direction = l.lightDirection;
    d.elevationDeg = std::asin(std::clamp(double(l.lightDirection.z), -1.0, 1.0)) * 180.0 / kPi;
    d.sunElevationDeg = ml.sun.elevationDeg;
    d.isSun = ml.isSun;
    d.irradiance = l.lightIrradiance;
    if (!l.atmosphere) {
        d.sky = l.sky;
        d.hasSky = true;
    } else if (sky) {
        d.sky = render::skyLightAt(sky->ctx, sky->pass, source.where, ml, weather, hour).ambient;
        d.hasSky = true;
    }
    return d;
}

} // namespace meridian::app
