#include "render/frame_lighting.h"

namespace meridian::render {

FrameLighting frameLighting(const GeoLocation& location, double hour, const WeatherState& weather,
                            float exposureScale) {
    FrameLighting l;
    const MainLight ml = mainLight(location, hour);
    l.lightDirection = ml.direction;
    // The hand-over between sun and night light dims the light to 0 half-way (core/sun.h), so
    // the direction can swing without a visible jump; the probes are de-normalized by the same
    // irradiance, so they dim with it.
    l.lightIrradiance = weather.mainLightIrradiance() * ml.intensityScale;
    for (size_t i = 0; i < 6; ++i) l.sky[i] = weather.sky.faces[i];
    l.exposure = weather.exposureMultiplier() * exposureScale;
    l.wetness = weather.wetness;
    return l;
}

} // namespace meridian::render
