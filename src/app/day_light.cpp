#include "app/day_light.h"

#include "render/frame_lighting.h"

#include <algorithm>
#include <cmath>

namespace meridian::app {

DayLight dayLight(const GeoLocation& where, const WeatherPreset& weather, double hour) {
    const render::FrameLighting l = render::frameLighting(where, hour, evaluate(weather, hour));
    const MainLight ml = mainLight(where, hour); // which body it is, for the labels only
    DayLight d;
    d.hour = hour;
    d.direction = l.lightDirection;
    d.elevationDeg = std::asin(std::clamp(double(l.lightDirection.z), -1.0, 1.0)) * 180.0 / kPi;
    d.sunElevationDeg = ml.sun.elevationDeg;
    d.isSun = ml.isSun;
    d.irradiance = l.lightIrradiance;
    d.sky = l.sky;
    return d;
}

} // namespace meridian::app
