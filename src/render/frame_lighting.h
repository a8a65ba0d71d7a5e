// The frame's lighting for an hour and a weather: the main light's direction from the place and
// date (core/sun.h mainLight: sun by day, moon or stand-in by night), its irradiance from the
// atmosphere's transmittance towards it (docs/sky.md), the sky from the sky pass (the frame
// computes it from `skyInputs`), exposure, wetness, fog and rain from the weather curves.
#pragma once

#include "core/sun.h"
#include "core/weather.h"
#include "render/frame.h"

namespace meridian::render {

// The moon's irradiance at the top of the atmosphere when full, in the frame's light unit. Not
// the physical ratio (a full moon gives about 2.5e-6 of the sun): the project's moonlit night,
// "about 0.05" (docs/sun-and-weather.md "Units"), which the weather's exposure brings up.
inline constexpr vec3 kMoonIrradianceTop{0.06f, 0.06f, 0.06f};
// The full moon's irradiance over the sun's, both at the top of the atmosphere: the apparent
// magnitudes -12.74 and -26.74 (Allen's Astrophysical Quantities, 4th ed., 2000), 10^(-0.4 x 14).
// By day the moon's disc is drawn at this true ratio, by night at kMoonIrradianceTop (the light
// the moonlit night is lit by), blended by the sun's hand-over weight (docs/sky.md "The moon").
inline constexpr float kMoonToSunIrradiance = 2.51e-6f;
// The night light's floor: starlight and airglow, what the stand-in night light gives when no
// moon is up, so that a night is never unlit (about 1/5 of the full moon, bluish).
inline constexpr vec3 kNightLightFloor{0.0075f, 0.0085f, 0.01f};

// The main light's irradiance by the physical model, with its parts.
struct PhysicalLight {
    vec3 sunTransmittance{0.0f};  // along the sun's light direction (elevation >= 2 deg)
    vec3 sun{0.0f};               // the sun's irradiance at the ground
    float moonPhase = 0.0f;       // lit fraction of the moon's disc
    float moonWeight = 0.0f;      // 0 moon down .. 1 moon up (core/sun.h)
    vec3 moonTransmittance{0.0f}; // along the moon's light direction
    vec3 moonTop{0.0f};           // the moon's irradiance at the top x phase x weight
    vec3 night{0.0f};             // the night light at the ground: floor + moon
    vec3 irradiance{0.0f};        // the main light: intensityScale x (sun or night), no clouds
    vec3 moonDisc{0.0f};          // radiance of the moon's lit face at the top (compose's disc)
};
PhysicalLight physicalMainLight(const MainLight& light, const AtmosphereParams& atmosphere);
// The fraction of the direct light the overcast layer lets through: 1 - cover (1 - t).
float cloudDirectFactor(const CloudState& clouds);

FrameLighting frameLighting(const GeoLocation& location, double hour, const WeatherState& weather,
                            float exposureScale = 1.0f);
// The same with the main light given (a bake's art-directed light, probes/lights.h lightAtHour).
FrameLighting frameLighting(const MainLight& light, double hour, const WeatherState& weather,
                            float exposureScale = 1.0f);

} // namespace meridian::render
