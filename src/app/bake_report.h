// The sections of a report that explain a bake's light (docs/report.md): shared by
// `meridian report` (cmd_report.cpp) and `meridian demo` (demo_report.cpp). Each appends to an
// HtmlReport (demo_report.h) and writes the pictures it shows into the report's folder.
#pragma once

#include "app/day_light.h"

#include "app/demo_report.h"
#include "bake/baker.h"
#include "core/image.h"
#include "core/weather.h"
#include "probes/bakefile.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace meridian::app {

// "baked" for a baked hour, else "blend 06:00 + 09:00 (50 %)": what the runtime shows then.
std::string hourRole(const probes::Bake& bake, double hour);

// Plots over the day of the main light (elevation, colour, intensity) and of the sky's ambient
// cube for each weather, baked hours marked. Everything comes from app::dayLight; `sky` computes
// a physically based weather's ambient cube on the GPU, as the frame does.
void reportLightOverDay(HtmlReport& r, const probes::Bake& bake,
                        const std::vector<const WeatherPreset*>& weathers, DaySky& sky);

// The false-colour top-down map of the baked irradiance: one picture per baked hour and basis
// direction (luminance of the stored value, de-normalized for `weather` at that hour when given),
// one logarithmic colour scale for all, the sector borders drawn. Pictures go to dir/maps/.
void reportIrradianceMaps(HtmlReport& r, const probes::Bake& bake, const std::filesystem::path& dir,
                          const WeatherPreset* weather);

// A view rendered with probe GI on and off (combined HDR images of the same size).
struct GiView {
    std::string label;
    ImageF on, off;
};
// Per view: the luminance difference on - off in false colour on one symmetric scale per view
// with its legend. Pictures go to dir/gi-diff/.
// The words and folder of a difference section: probe GI on - off by default; the demo's sky
// term (probe sky sets - world AO alone) uses the same section with its own.
struct DifferenceLabels {
    std::string heading = "What the probes add";
    std::string intro = "Per view, the luminance of the HDR frame with probe GI on minus the same "
                        "frame with it off (the neutral constant instead), before tone mapping: "
                        "red where the probes add light, blue where they give less than the "
                        "neutral constant.";
    std::string folder = "gi-diff";
    std::string on = "GI on", off = "GI off";
};
void reportGiDifference(HtmlReport& r, const std::vector<GiView>& views,
                        const std::filesystem::path& dir, const DifferenceLabels& labels = {});

struct AccuracyOptions {
    uint32_t probes = 24;    // baked probes sampled, evenly through the file
    uint32_t samples = 1024; // Monte Carlo samples per basis direction
};
// "How right is the light": the Monte Carlo reference (bake/reference.h) at a sample of probes and
// every baked hour against the values the file holds: scatter plot, error histogram, the worst
// probes with their positions. `scene` is the bake's world (ray scene). Returns the figures.
nlohmann::json reportAccuracy(HtmlReport& r, const probes::Bake& bake, const bake::BakeScene& scene,
                              const AccuracyOptions& options);

} // namespace meridian::app
