// The atmosphere on the CPU side: the weather's AtmosphereParams as the sky passes' constants
// (shaders/shared/atmosphere.h), with the Earth of Hillaire 2020 (table 1) scaled by the
// weather, and the transmittance towards a light, which colours and dims the main light
// (docs/sky.md).
#pragma once

#include "core/math.h"
#include "core/weather.h"
#include "shaders/shared/atmosphere.h"

namespace meridian::render {

// The sun's irradiance at the top of the atmosphere in the frame's light unit
// (docs/sun-and-weather.md "Units": the clear noon sun at the ground is about 3). With the
// paper's Earth the zenith transmittance is about (0.94, 0.87, 0.76), so 3.4 gives 3.0 at noon
// in the tropics.
inline constexpr float kSunIrradianceTop = 3.4f;
// The lowest camera altitude the sky is computed for (Hillaire's reference code offsets the
// observer by 10 m so that the horizon's texel row is not degenerate).
inline constexpr float kMinSkyAltitudeKm = 0.01f;

// The constants for an atmosphere, a light direction (unit, world, +Z up; may be below the
// horizon) and the camera's world position in metres (z: its altitude above the sea).
shared::AtmosphereConstants makeAtmosphereConstants(const AtmosphereParams& params,
                                                    vec3 lightDirection, vec3 cameraMetres);

// Transmittance from the camera's altitude (km, clamped to kMinSkyAltitudeKm) along a world
// direction to the top of the atmosphere: 0 when the ray meets the ground. The header's
// integral (atmosphereTransmittance, kTransmittanceSteps midpoint steps), as the LUT stores it.
vec3 atmosphereTransmittanceTowards(const shared::AtmosphereConstants& a, float altitudeKm,
                                    vec3 direction);

} // namespace meridian::render
