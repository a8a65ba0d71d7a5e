#include "render/frame_lighting.h"

namespace meridian::render {

FrameLighting frameLighting(const GeoLocation& location, double hour, const WeatherState& weather,
                            float exposureScale) {
    return frameLighting(mainLight(location, hour), hour, weather, exposureScale);
}

FrameLighting frameLighting(const MainLight& ml, double hour, const WeatherState& weather,
                            float exposureScale) {
    FrameLighting l;
    l.lightDirection = ml.direction;
    // The hand-over between sun and night light dims the light to 0 half-way (core/sun.h), so
    // the direction can swing without a visible jump; the probes are de-normalized by the same
    // irradiance, so they dim with it.
    l.lightIrradiance = weather.mainLightIrradiance() * ml.intensityScale;
    for (size_t i = 0; i < 6; ++i) l.sky[i] = weather.sky.faces[i];
    l.exposure = weather.exposureMultiplier() * exposureScale;
    l.wetness = weather.wetness;
    l.fog = weather.fog;
    // Lanterns and windows (nightOnly lights) light the fog as the sun hands over to the night.
    l.nightLights = 1.0f - ml.sunWeight;
    // The fog's noise drifts with the wind over the day (a still frame of an hour is one state).
    l.time = hour * 3600.0;
    // Rain (docs/rain.md): the weather's intensity, blown by the same wind as the fog.
    l.rain = weather.rain;
    l.wind = weather.fog.wind;
    return l;
}

} // namespace meridian::render
