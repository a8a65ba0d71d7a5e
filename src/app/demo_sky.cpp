// `meridian demo`: the sky at two places (docs/demo.md "The sky at two places"). The harbour view
// at sunrise, solar noon, sunset and night for the town's own place and date and for a northern
// city in winter, each with its own physically based sky (docs/sky.md); the northern city gets a
// small bake of its own (coarse probes, only the four hours shown), cached as DIR/north.mbake.
#include "app/demo.h"
#include "core/log.h"
#include "core/sun.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace meridian::app {

namespace {

// The sun's day at a place, in local hours, from a one-minute scan of its true elevation
// (core/sun.h solarPosition; geometric, no refraction): the first upward and the last downward
// crossing of the horizon, the highest point, and night four hours after sunset. A day without
// a sunrise or a sunset (polar day or night) takes noon -/+ 6 h.
struct SunDay {
    double sunrise = 6.0, noon = 12.0, sunset = 18.0, night = 22.0;
};

SunDay sunDay(const GeoLocation& where) {
    SunDay d;
    double best = -90.0, prev = solarPosition(where, 0.0).elevationDeg;
    double rise = -1.0, set = -1.0;
    for (int m = 1; m < 24 * 60; ++m) {
        const double h = m / 60.0;
        const double e = solarPosition(where, h).elevationDeg;
        if (e > best) {
            best = e;
            d.noon = h;
        }
        if (prev < 0.0 && e >= 0.0 && rise < 0.0) rise = h;
        if (prev >= 0.0 && e < 0.0) set = h;
        prev = e;
    }
    d.sunrise = rise >= 0.0 ? rise : d.noon - 6.0;
    d.sunset = set >= 0.0 ? set : d.noon + 6.0;
    d.night = std::fmod(d.sunset + 4.0, 24.0);
    return d;
}

std::vector<std::pair<std::string, double>> skyHours(const GeoLocation& where) {
    const SunDay d = sunDay(where);
    return {{"sunrise", d.sunrise}, {"noon", d.noon}, {"sunset", d.sunset}, {"night", d.night}};
}

} // namespace

void Demo::renderSkies() {
    const auto t0 = Clock::now();
    std::filesystem::create_directories(dir_ / "sky");
    const DemoCamera& cam = camera("harbour");
    // The northern city: the same town, its own place and date, a small bake at the four hours.
    const GeoLocation home = world_.town.world.location;
    const auto northHours = skyHours(plan_.north);
    probes::BakeSettings settings;
    settings.spacing = plan_.northSpacing;
    settings.faceResolution = plan_.northFaceResolution;
    settings.times.clear();
    for (const auto& [label, hour] : northHours)
        settings.times.push_back(float(std::round(hour * 60.0) / 60.0));
    std::sort(settings.times.begin(), settings.times.end());
    const auto tb = Clock::now();
    world_.town.world.location = plan_.north;
    northBake_ = ensureBake(world_, settings, dir_, false, "north");
    auto northWorld = std::make_shared<const World>(world_.town.world);
    world_.town.world.location = home;
    phase(northBake_.reused ? "north bake (reused)" : "north bake (navmesh + bake + write)",
          secondsSince(tb));

    auto renderRow = [&](const std::string& place, const GeoLocation& where, const char* stem) {
        SkyRow row{place, {}};
        for (const auto& [label, hour] : skyHours(where)) {
            const std::string file = fmt::format("sky/{}_{}.png", stem, label);
            writeImage(file, render(cam.camera, hour, "clear", plan_.view, false).final);
            row.cells.push_back({label, file, hour, solarPosition(where, hour).elevationDeg});
        }
        skyRows_.push_back(std::move(row));
    };
    renderRow("the town's own place and date", home, "home");
    std::unique_ptr<runtime::Renderer> northRenderer = runtime::Renderer::create(
        *ctx_, northWorld, std::make_unique<runtime::MemorySectorSource>(northBake_.bake));
    std::swap(renderer_, northRenderer);
    renderRow(plan_.northName, plan_.north, "north");
    std::swap(renderer_, northRenderer);
    phase("sky at two places (8 pictures)", secondsSince(t0));
    logInfo("demo: the sky at two places in {:.1f} s (north bake {:.1f} s, {})", secondsSince(t0),
            northBake_.seconds, northBake_.reason);
}

void Demo::reportSkies(HtmlReport& r) {
    r.heading("The sky at two places");
    r.paragraph(fmt::format(
        "The harbour view, clear weather, at sunrise, solar noon, sunset and four hours after "
        "sunset (the sun's true elevation crossing the horizon and its highest point), for the "
        "town's own place and date and for {} at latitude {:.2f}: the same town, its own bake "
        "({} m probes, {} px capture faces, the four hours only: {}). The sky, the sun and moon "
        "discs, the main light's colour and the ambient come from the atmosphere model for the "
        "sun's and the moon's true positions (docs/sky.md).",
        htmlEscape(plan_.northName), plan_.north.latitudeDeg, plan_.northSpacing,
        plan_.northFaceResolution, htmlEscape(northBake_.reason)));
    for (const SkyRow& row : skyRows_) {
        r.raw(fmt::format("<h3>{}</h3>\n", htmlEscape(row.place)));
        std::string cells;
        for (const SkyCell& c : row.cells)
            cells += r.figure(c.file, fmt::format("{} {} (sun {:+.1f}°)", c.label,
                                                  hourLabel(c.hour), c.sunElevationDeg));
        r.raw(fmt::format("<div class=\"grid\" style=\"grid-template-columns: repeat({}, "
                          "1fr)\">{}</div>\n",
                          row.cells.size(), cells));
    }
}

} // namespace meridian::app
