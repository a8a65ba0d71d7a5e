// The light of a bake's world at an hour under a weather, as the renderer lights a frame: the ONE
// place the report and `probe --weather` get the main light and the sky from (issue 19). The main
// light is Renderer::lightingFor's (runtime/renderer.cpp): the bake's own light
// (probes/lights.h lightAtHour, art-directed or the sky model's) through render::frameLighting,
// with the weather evaluated at the bake's place as `render` and the viewer evaluate it. The
// ambient cube of a physically based (version-2) weather is computed by the sky pass on the GPU,
// as FrameRenderer::updateSky does (render/sky_light.h skyLightAt), so it needs a DaySky.
#pragma once

#include "core/sun.h"
#include "core/weather.h"
#include "gfx/gfx.h"
#include "probes/bakefile.h"
#include "render/sky_pass.h"

#include <array>
#include <vector>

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
    // The ambient cube (core/weather.h AmbientFace order), as the frame's lighting pass gets it;
    // valid when `hasSky` (a version-1 weather's curves, or a DaySky was given).
    std::array<vec3, 6> sky{};
    bool hasSky = false;
};

// What the renderer takes a bake's main light from (runtime::SectorSource gives it the same).
struct DayLightSource {
    GeoLocation where;
    std::vector<float> times;
    std::vector<probes::BakedLight> lights;
};
DayLightSource dayLightSource(const probes::Bake& bake);

// A sky pass on a context, reused across dayLight calls (it recomputes its LUTs only when the
// light moved more than its update angle, render/sky_pass.h). The sky is seen from sea level.
class DaySky {
  public:
    explicit DaySky(gfx::Context& ctx);
    ~DaySky();
    DaySky(const DaySky&) = delete;
    DaySky& operator=(const DaySky&) = delete;
    gfx::Context& ctx;
    render::SkyPass pass;
};

// `sky` null: the main light only (CPU; exactly the irradiance the renderer de-normalizes the
// probes by, so `probe --weather` needs no GPU), and the ambient cube only for a version-1
// weather. With `sky`: also a version-2 weather's ambient cube from the sky pass.
DayLight dayLight(const DayLightSource& source, const WeatherPreset& weather, double hour,
                  DaySky* sky = nullptr);

} // namespace meridian::app
