#include "render/frame_lighting.h"

#include "render/atmosphere.h"

#include <algorithm>
#include <cmath>

namespace meridian::render {

namespace {

// A body's direction with its elevation raised to at least kMinLightElevationDeg (the rule the
// main light's direction follows, core/sun.h), so that its transmittance is the light's.
vec3 lightDirectionOf(const CelestialPosition& body) {
    const double d2r = 3.14159265358979323846 / 180.0;
    const double e = std::max(body.elevationDeg, MainLightModel::kMinLightElevationDeg) * d2r;
    const double az = body.azimuthDeg * d2r;
    return vec3(float(std::cos(e) * std::sin(az)), float(std::cos(e) * std::cos(az)),
                float(std::sin(e)));
}

float smoothStep(float a, float b, float x) {
    const float t = std::clamp((x - a) / (b - a), 0.0f, 1.0f);
    return t * t * (3.0f - 2.0f * t);
}

} // namespace

float cloudDirectFactor(const CloudState& clouds) {
    const float cover = std::clamp(clouds.cover, 0.0f, 1.0f);
    return 1.0f - cover * (1.0f - std::clamp(clouds.transmittance, 0.0f, 1.0f));
}

PhysicalLight physicalMainLight(const MainLight& ml, const AtmosphereParams& atmosphere) {
    PhysicalLight p;
    const shared::AtmosphereConstants a =
        makeAtmosphereConstants(atmosphere, ml.sun.direction, vec3(0.0f));
    p.sunTransmittance = atmosphereTransmittanceTowards(a, 0.0f, lightDirectionOf(ml.sun));
    p.sun = kSunIrradianceTop * p.sunTransmittance;
    // The moon: the sun's light reflected, scaled by the lit fraction of its disc,
    // k = (1 - cos psi) / 2 with psi the sun-moon elongation (Meeus, "Astronomical Algorithms",
    // chapter 48, with the phase angle approximated by 180 deg - psi).
    const float cosPsi = glm::dot(ml.sun.direction, ml.moon.direction);
    p.moonPhase = std::clamp(0.5f * (1.0f - cosPsi), 0.0f, 1.0f);
    p.moonWeight = smoothStep(float(MainLightModel::kMoonDownDeg),
                              float(MainLightModel::kMoonUpDeg), float(ml.moon.elevationDeg));
    p.moonTransmittance = atmosphereTransmittanceTowards(a, 0.0f, lightDirectionOf(ml.moon));
    p.moonTop = kMoonIrradianceTop * p.moonPhase * p.moonWeight;
    p.night = kNightLightFloor + p.moonTop * p.moonTransmittance;
    p.irradiance = ml.intensityScale * (ml.isSun ? p.sun : p.night);
    // The moon's disc (docs/sky.md "The moon"): its lit face uniformly bright, so that the lit
    // fraction gives the moon's irradiance; by night the project's moon, by day the true ratio to
    // the sun (the night's would outshine the day sky), blended by the sun's weight.
    const float day = std::clamp(ml.sunWeight, 0.0f, 1.0f);
    const vec3 full =
        (1.0f - day) * kMoonIrradianceTop + day * vec3(kSunIrradianceTop * kMoonToSunIrradiance);
    p.moonDisc = full * shared::atmosphereSunDiscRadiance(shared::kMoonAngularRadius);
    return p;
}

FrameLighting frameLighting(const GeoLocation& location, double hour, const WeatherState& weather,
                            float exposureScale) {
    return frameLighting(mainLight(location, hour), hour, weather, exposureScale);
}

FrameLighting frameLighting(const MainLight& ml, double hour, const WeatherState& weather,
                            float exposureScale) {
    FrameLighting l;
    l.lightDirection = ml.direction;
    // The main light's colour and intensity come from the atmosphere (docs/sky.md): the sun's
    // irradiance at the top of the atmosphere times the transmittance along its direction, or
    // the moon's by night, dimmed by the clouds. The hand-over between sun and night light dims
    // the light to 0 half-way (core/sun.h), so the direction can swing without a visible jump;
    // the probes are de-normalized by the same irradiance, so they dim with it.
    const PhysicalLight p = physicalMainLight(ml, weather.atmosphere);
    for (size_t i = 0; i < 6; ++i) l.sky[i] = weather.sky.faces[i];
    if (!weather.physicalSky) {
        // A version-1 preset: its hand-made, clock-keyed light and ambient cube.
        l.lightIrradiance = weather.mainLightIrradiance() * ml.intensityScale;
    } else {
        l.lightIrradiance = p.irradiance * cloudDirectFactor(weather.clouds);
        l.atmosphere = true;
    }
    l.skyInputs.atmosphere = weather.atmosphere;
    l.skyInputs.sunDirection = ml.sun.direction;
    l.skyInputs.sunIrradiance = vec3(kSunIrradianceTop);
    l.skyInputs.nightDirection = lightDirectionOf(ml.moon);
    l.skyInputs.nightIrradiance = p.moonTop;
    l.skyInputs.moonDirection = ml.moon.direction;
    l.skyInputs.moonRadiance = p.moonDisc;
    l.clouds = weather.clouds;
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
