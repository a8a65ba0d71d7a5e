// The light of a place, a weather and an hour as the frame gets it, for plots and reports (the
// demo report's main light and ambient over the day): the main light's source, elevation, colour
// and intensity and the sky's ambient cube, from the same code the frame uses (frameLighting,
// then for a version-2 weather the sky pass's LUTs under the clouds, docs/sky.md). One call per
// hour; the sky pass recomputes its LUTs only when the sun or the night light moved more than its
// update angle since the last call (render/sky_pass.h).
#pragma once

#include "core/sun.h"
#include "core/weather.h"
#include "gfx/gfx.h"
#include "render/sky_pass.h"

#include <array>

namespace meridian::render {

struct SkyLightSample {
    double hour = 0.0;            // local hours, as given
    bool isSun = true;            // the main light is the sun (else the night light: moon or floor)
    double elevationDeg = 0.0;    // the true elevation of the main light's body (the sun's or the
                                  // moon's; for the night light with the moon down, the moon's)
    double sunElevationDeg = 0.0; // the sun's true elevation (what a version-2 weather is keyed by)
    vec3 irradiance{0.0f};        // the main light's irradiance facing it (colour x intensity)
    float intensity = 0.0f;       // luminance(irradiance) (core/colour.h, Rec. 709 weights)
    vec3 colour{0.0f};            // irradiance / intensity (luminance 1); 0 when intensity is 0
    std::array<vec3, 6> ambient{}; // the ambient cube, irradiance +X, -X, +Y, -Y, +Z, -Z
    bool physicalSky = false;      // a version-2 weather: light and sky from the atmosphere
};

// The light at `hour` at `where` under `preset`, with the camera at `camera` (its z is the
// altitude the sky is seen from). `sky`: a sky pass created on `ctx` (createSkyPass), reused
// across calls; version-1 presets do not touch it. Throws Error for an invalid location.
SkyLightSample skyLightAt(gfx::Context& ctx, SkyPass& sky, const GeoLocation& where,
                          const WeatherPreset& preset, double hour, vec3 camera = vec3(0.0f));
// The same with the main light given, as Renderer::lightingFor gives it (a bake's art-directed
// light, probes/lights.h lightAtHour); the weather is still evaluated at `where`'s real sun, as
// the frame's callers do (`render`, the viewer).
SkyLightSample skyLightAt(gfx::Context& ctx, SkyPass& sky, const GeoLocation& where,
                          const MainLight& light, const WeatherPreset& preset, double hour,
                          vec3 camera = vec3(0.0f));

} // namespace meridian::render
