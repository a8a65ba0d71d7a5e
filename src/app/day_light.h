// The light of a bake's world at an hour under a weather, as the renderer lights a frame: the ONE
// place the report, `probe --weather` and the viewer's light plots get the main light and the sky
// from (issue 19). It calls render::frameLighting (render/frame_lighting.h), the very function
// Renderer::lightingFor uses, so a change of the sky model there (a physically based sky) reaches
// every plot and every de-normalized probe value without touching their code.
#pragma once

#include "core/sun.h"
#include "core/weather.h"

#include <array>

namespace meridian::app {

struct DayLight {
    double hour = 0.0;
    vec3 direction{0.0f, 0.0f, 1.0f}; // towards the main light (unit)
    double elevationDeg = 0.0;        // of `direction` above the horizon
    double sunElevationDeg = 0.0;     // of the real sun (negative at night)
    bool isSun = true;                // the sun, not the moon or the night stand-in
    // What a normalized probe value is multiplied by (docs/bake-format.md, "Evaluating a probe",
    // step 6): colour x intensity x the hand-over dimming, in main-light units.
    vec3 irradiance{0.0f};
    std::array<vec3, 6> sky{}; // the ambient cube, core/weather.h AmbientFace order
};

DayLight dayLight(const GeoLocation& where, const WeatherPreset& weather, double hour);

} // namespace meridian::app
