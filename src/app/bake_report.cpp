#include "app/bake_report.h"

#include "app/day_light.h"
#include "app/svg_chart.h"
#include "bake/reference.h"
#include "core/colour.h"
#include "core/false_colour.h"
#include "shaders/shared/basis.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace meridian::app {

namespace fs = std::filesystem;

namespace {

// Okabe & Ito's colour-blind-safe palette ("Color Universal Design", 2008), as in barChartSvg.
const char* kPalette[] = {"#0072B2", "#E69F00", "#009E73", "#D55E00",
                          "#56B4E9", "#CC79A7", "#999999", "#000000"};

const char* kBasisNames[4] = {"b0: east, up", "b1: north-west, up", "b2: south-west, up",
                              "b3: down"};

std::vector<ChartMarker> bakedMarkers(const probes::Bake& b) {
    std::vector<ChartMarker> m;
    for (float h : b.settings.times) m.push_back({h, "baked " + hourText(h)});
    return m;
}

// A colour's hue and saturation at full brightness (its largest component 1): how the light is
// tinted, whatever its strength.
vec3 chroma(vec3 c) {
    const float m = std::max({c.x, c.y, c.z});
    if (!(m > 0.0f)) return vec3(0.0f);
    const vec3 n = c / m;
    return vec3(linearToSrgb(n.x), linearToSrgb(n.y), linearToSrgb(n.z));
}

} // namespace

std::string hourRole(const probes::Bake& bake, double hour) {
    for (float h : bake.settings.times)
        if (std::abs(h - hour) < 1e-4) return "baked";
    const shared::TimeBlend t = probes::blendTimes(bake.settings.times, hour);
    return fmt::format("blend {} + {} ({:.0f} %)", hourText(bake.settings.times[size_t(t.lo)]),
                       hourText(bake.settings.times[size_t(t.hi)]), 100.0 * t.t);
}

void reportLightOverDay(HtmlReport& r, const probes::Bake& b,
                        const std::vector<const WeatherPreset*>& weathers, DaySky& daySky) {
    r.heading("The light over the day");
    r.paragraph(fmt::format(
        "The main light and the sky as the renderer lights a frame (one function, "
        "<code>app::dayLight</code>: the bake's light through the renderer's "
        "<code>render::frameLighting</code>, the sky's ambient cube from the sky pass seen from "
        "sea level), the main light every quarter hour and the sky every hour (each sky sample "
        "of a physically based weather is one update of the sky's look-up tables on the GPU) at "
        "{:.2f}°, {:.2f}° on {}-{:02}-{:02}. Dotted lines mark the {} baked "
        "hours; between them the probes are a blend of the two nearest (for example 07:30 is "
        "{}, 19:30 is {}). Intensities are in the project's one light unit: the irradiance on "
        "a surface facing the light, 3 for the clear noon sun (docs/sun-and-weather.md); probe "
        "values are per unit of it.",
        b.location.latitudeDeg, b.location.longitudeDeg, b.location.year, b.location.month,
        b.location.day, b.settings.times.size(), htmlEscape(hourRole(b, 7.5)),
        htmlEscape(hourRole(b, 19.5))));
    std::vector<double> hours;
    for (int i = 0; i <= 96; ++i) hours.push_back(i * 0.25);
    const DayLightSource source = dayLightSource(b);
    std::vector<double> skyHours;
    for (int i = 0; i <= 24; ++i) skyHours.push_back(i);
    std::vector<std::vector<DayLight>> day(weathers.size()), skyDay(weathers.size());
    for (size_t w = 0; w < weathers.size(); ++w) {
        for (double h : hours) day[w].push_back(dayLight(source, *weathers[w], h));
        for (double h : skyHours) skyDay[w].push_back(dayLight(source, *weathers[w], h, &daySky));
    }
    const std::vector<ChartMarker> markers = bakedMarkers(b);

    LineChart elev{
        .xLabel = "local time", .yLabel = "elevation (°)", .markers = markers, .hours = true};
    ChartSeries main{"main light (sun, moon or night stand-in)", kPalette[0], {}};
    ChartSeries sun{"the sun", kPalette[1], {}, false, true};
    for (const DayLight& d : day[0]) {
        main.points.push_back({d.hour, d.elevationDeg});
        sun.points.push_back({d.hour, d.sunElevationDeg});
    }
    elev.series = {main, sun};
    elev.xMin = 0, elev.xMax = 24, elev.yMin = -90, elev.yMax = 90;
    r.raw("<h3>Main light: elevation</h3>\n" + lineChartSvg(elev));

    LineChart inten{.xLabel = "local time",
                    .yLabel = "irradiance (light units)",
                    .markers = markers,
                    .hours = true};
    LineChart sky{.xLabel = "local time",
                  .yLabel = "sky irradiance (light units)",
                  .markers = markers,
                  .hours = true};
    std::vector<ColourRow> rows, skyRows;
    for (size_t w = 0; w < weathers.size(); ++w) {
        const std::string name = weathers[w]->name;
        ChartSeries s{name, kPalette[w % 8], {}}, up{name + " up", kPalette[w % 8], {}},
            horizon{name + " horizon", kPalette[w % 8], {}, false, true};
        ColourRow light{name + ": main light", {}}, skyUp{name + ": sky up", {}},
            skyHorizon{name + ": sky horizon", {}};
        for (const DayLight& d : day[w]) {
            s.points.push_back({d.hour, luminance(d.irradiance)});
            light.colours.push_back(chroma(d.irradiance));
        }
        for (const DayLight& d : skyDay[w]) {
            const vec3 h = 0.25f * (d.sky[kPosX] + d.sky[kNegX] + d.sky[kPosY] + d.sky[kNegY]);
            up.points.push_back({d.hour, luminance(d.sky[kPosZ])});
            horizon.points.push_back({d.hour, luminance(h)});
            skyUp.colours.push_back(chroma(d.sky[kPosZ]));
            skyHorizon.colours.push_back(chroma(h));
        }
        inten.series.push_back(s);
        sky.series.push_back(up);
        sky.series.push_back(horizon);
        rows.push_back(light);
        skyRows.insert(skyRows.end(), {skyUp, skyHorizon});
    }
    r.raw("<h3>Main light: intensity (luminance of colour × intensity × hand-over)</h3>\n" +
          lineChartSvg(inten));
    r.raw("<h3>Colours: the main light and the sky (hue at full brightness; black = no light)"
          "</h3>\n" +
          colourStripSvg(hours, rows, markers) + colourStripSvg(skyHours, skyRows, markers));
    r.raw("<h3>Sky: the ambient cube's up and horizon faces (luminance)</h3>\n" +
          lineChartSvg(sky));

    std::vector<std::vector<std::string>> table = {{"baked hour", "main light", "elevation",
                                                    weathers[0]->name + ": irradiance (R, G, B)",
                                                    "sky up (R, G, B)"}};
    for (float h : b.settings.times) {
        const DayLight d = dayLight(source, *weathers[0], h, &daySky);
        table.push_back(
            {hourText(h), d.isSun ? "sun" : "moon / night stand-in",
             fmt::format("{:.1f}°", d.elevationDeg),
             fmt::format("{:.3f}, {:.3f}, {:.3f}", d.irradiance.x, d.irradiance.y, d.irradiance.z),
             fmt::format("{:.3f}, {:.3f}, {:.3f}", d.sky[kPosZ].x, d.sky[kPosZ].y,
                         d.sky[kPosZ].z)});
    }
    r.table(table);
}

void reportIrradianceMaps(HtmlReport& r, const probes::Bake& b, const fs::path& dir,
                          const WeatherPreset* weather) {
    r.heading("Baked irradiance, top down");
    const uint32_t n = b.settings.sectorProbes, cw = b.grid.sectorsX * n, ch = b.grid.sectorsY * n;
    const uint32_t k = std::max(1u, 200u / std::max(cw, ch));
    const uint32_t times = b.timeCount();
    // value[t][basis][gy * cw + gx]; negative = no probe.
    std::vector<std::vector<std::vector<float>>> value(
        times, std::vector<std::vector<float>>(4, std::vector<float>(size_t(cw) * ch, -1.0f)));
    float top = 0.0f;
    for (uint32_t t = 0; t < times; ++t) {
        const vec3 L = weather
                           ? dayLight(dayLightSource(b), *weather, b.settings.times[t]).irradiance
                           : vec3(1.0f);
        for (const probes::Sector& s : b.sectors)
            for (uint32_t v = 0; v < n; ++v)
                for (uint32_t u = 0; u < n; ++u) {
                    if (s.probes[v * n + u].state == probes::ProbeState::Empty) continue;
                    const probes::ProbeIrradiance e = probes::decodeProbe(s, n, u, v, t);
                    const size_t at =
                        size_t(s.index.y * n + v) * cw + size_t(s.index.x * int(n) + int(u));
                    for (int i = 0; i < 4; ++i) {
                        value[t][size_t(i)][at] = luminance(e.basis[size_t(i)] * L);
                        top = std::max(top, value[t][size_t(i)][at]);
                    }
                }
    }
    if (!(top > 0.0f)) top = 1.0f;
    // Three decades below the largest value (core/false_colour.h LogScale, the viewer's too).
    const LogScale scale{double(top), 3.0};
    const double decades = scale.decades;
    const std::string unit = weather
                                 ? fmt::format("irradiance under {} (light units)", weather->name)
                                 : "normalized irradiance (per unit of main-light irradiance)";
    r.paragraph(fmt::format(
        "Each picture is the grid of probe columns seen from above, north up, one pixel block per "
        "column ({} m): the luminance of the value stored for one basis direction at one baked "
        "hour ({}). Grey: no probe. White lines: sector borders ({} × {} columns). One "
        "logarithmic scale for every picture.",
        b.settings.spacing, htmlEscape(unit), n, n));
    std::vector<ColourTick> ticks;
    for (int d = 0; d <= int(decades); ++d)
        ticks.push_back({d / decades, fmt::format("{:.3g}", scale.valueAt(d))});
    r.raw(colourBarSvg([](double t) { return viridis(t); }, ticks, unit));
    fs::create_directories(dir / "maps");
    std::vector<std::vector<std::string>> rows = {{"hour"}};
    for (const char* name : kBasisNames) rows[0].push_back(name);
    for (uint32_t t = 0; t < times; ++t) {
        std::vector<std::string> row = {hourText(b.settings.times[t])};
        for (int i = 0; i < 4; ++i) {
            Image8 img = makeImage8(cw * k, ch * k, {48, 48, 48, 255});
            for (uint32_t gy = 0; gy < ch; ++gy)
                for (uint32_t gx = 0; gx < cw; ++gx) {
                    const float v = value[t][size_t(i)][size_t(gy) * cw + gx];
                    if (v < 0.0f) continue;
                    const vec3 c = viridis(scale(v));
                    fillRect(img, int(gx * k), int((ch - 1 - gy) * k), int(k), int(k),
                             {uint8_t(std::lround(c.x * 255)), uint8_t(std::lround(c.y * 255)),
                              uint8_t(std::lround(c.z * 255)), 255});
                }
            for (uint32_t sx = 0; sx <= b.grid.sectorsX; ++sx)
                fillRect(img, std::min(int(sx * n * k), int(cw * k) - 1), 0, 1, int(ch * k),
                         {255, 255, 255, 255});
            for (uint32_t sy = 0; sy <= b.grid.sectorsY; ++sy)
                fillRect(img, 0, std::min(int(sy * n * k), int(ch * k) - 1), int(cw * k), 1,
                         {255, 255, 255, 255});
            const std::string file = fmt::format("maps/irradiance_{}_b{}.png",
                                                 int(std::lround(b.settings.times[t] * 60)), i);
            writePng(dir / file, img);
            row.push_back(
                r.figure(file, fmt::format("{} {}", hourText(b.settings.times[t]), kBasisNames[i]),
                         int(std::min(240u, cw * k))));
        }
        rows.push_back(row);
    }
    r.table(rows, "views");
}

void reportGiDifference(HtmlReport& r, const std::vector<GiView>& views, const fs::path& dir,
                        const DifferenceLabels& labels) {
    r.heading(labels.heading);
    r.paragraph(labels.intro + " Each view has its own symmetric scale, from its 99th percentile "
                               "of |difference|.");
    fs::create_directories(dir / labels.folder);
    std::vector<std::vector<std::string>> table = {
        {"view", "mean difference", "99th percentile |difference|", "pixels brighter by > 1 %",
         "pixels darker by > 1 %"}};
    for (size_t v = 0; v < views.size(); ++v) {
        const GiView& g = views[v];
        const size_t count = size_t(g.on.width) * g.on.height;
        std::vector<float> d(count), mag(count);
        double sum = 0.0;
        size_t brighter = 0, darker = 0;
        for (size_t i = 0; i < count; ++i) {
            const float on =
                luminance(vec3(g.on.rgba[i * 4], g.on.rgba[i * 4 + 1], g.on.rgba[i * 4 + 2]));
            const float off =
                luminance(vec3(g.off.rgba[i * 4], g.off.rgba[i * 4 + 1], g.off.rgba[i * 4 + 2]));
            d[i] = on - off;
            mag[i] = std::abs(d[i]);
            sum += d[i];
            brighter += d[i] > 0.01f * std::max(on, 1e-6f);
            darker += d[i] < -0.01f * std::max(on, 1e-6f);
        }
        std::nth_element(mag.begin(), mag.begin() + long(count * 99 / 100), mag.end());
        const float s = std::max(mag[count * 99 / 100], 1e-6f);
        Image8 img = makeImage8(g.on.width, g.on.height);
        for (size_t i = 0; i < count; ++i) {
            const vec3 c = divergingBlueRed(d[i] / s);
            for (int k = 0; k < 3; ++k) img.rgba[i * 4 + k] = uint8_t(std::lround(c[k] * 255.0f));
        }
        const std::string file = fmt::format("{}/view{}.png", labels.folder, v);
        writePng(dir / file, img);
        const std::vector<ColourTick> ticks = {{0.0, fmt::format("{:.3g}", -s)},
                                               {0.25, fmt::format("{:.3g}", -s / 2)},
                                               {0.5, "0"},
                                               {0.75, fmt::format("{:.3g}", s / 2)},
                                               {1.0, fmt::format("{:.3g}", s)}};
        r.raw("<h3>" + htmlEscape(g.label) + "</h3>\n<div class=\"pair\">" +
              r.figure(file, g.label + ": " + labels.on + " − " + labels.off,
                       int(std::max(320u, g.on.width))) +
              "</div>\n" +
              colourBarSvg([](double t) { return divergingBlueRed(2.0 * t - 1.0); }, ticks,
                           "luminance difference, " + labels.on + " − " + labels.off +
                               " (radiance, light units per sr)"));
        table.push_back({htmlEscape(g.label), fmt::format("{:.4g}", sum / double(count)),
                         fmt::format("{:.4g}", s),
                         fmt::format("{:.1f} %", 100.0 * double(brighter) / double(count)),
                         fmt::format("{:.1f} %", 100.0 * double(darker) / double(count))});
    }
    r.table(table);
}

namespace {

struct AccuracyPoint {
    vec3 position{0.0f};
    float hour = 0.0f;
    int basis = 0;
    double baked = 0.0, reference = 0.0, stdError = 0.0;
    double scale = 0.0; // the probe's largest reference value at that hour
    double error = 0.0; // (baked - reference) / scale
};

} // namespace

nlohmann::json reportAccuracy(HtmlReport& r, const probes::Bake& b, const bake::BakeScene& scene,
                              const AccuracyOptions& o) {
    r.heading("How right is the light");
    const uint32_t n = b.settings.sectorProbes;
    std::vector<probes::ProbeLocation> baked;
    for (size_t s = 0; s < b.sectors.size(); ++s)
        for (uint32_t v = 0; v < n; ++v)
            for (uint32_t u = 0; u < n; ++u) {
                const probes::Sector& sec = b.sectors[s];
                const probes::ProbeInfo& p = sec.probes[v * n + u];
                if (p.state != probes::ProbeState::Baked) continue;
                probes::ProbeLocation l;
                l.sector = int(s);
                l.probe = uvec2(u, v);
                l.column = ivec2(sec.index.x * int(n) + int(u), sec.index.y * int(n) + int(v));
                l.position = probes::columnPosition(b, l.column, p.z);
                baked.push_back(l);
            }
    const size_t want = std::min<size_t>(o.probes, baked.size());
    const std::vector<probes::BakedLight> lights =
        b.lights.empty() ? probes::lightsFor(b.location, b.settings.times) : b.lights;
    std::vector<AccuracyPoint> points;
    uint64_t rays = 0;
    for (size_t k = 0; k < want; ++k) {
        const probes::ProbeLocation& l = baked[k * baked.size() / want];
        for (uint32_t t = 0; t < b.timeCount(); ++t) {
            const bake::ReferenceResult ref =
                bake::referenceIrradiance(scene, b.settings, l.position, lights[t].direction,
                                          o.samples, 1, b.settings.bounces);
            rays += ref.rays;
            const probes::ProbeIrradiance e =
                probes::decodeProbe(b.sectors[size_t(l.sector)], n, l.probe.x, l.probe.y, t);
            double scale = 0.0;
            for (int i = 0; i < 4; ++i)
                scale = std::max(scale, double(luminance(ref.irradiance[i])));
            for (int i = 0; i < 4; ++i) {
                AccuracyPoint p{l.position, b.settings.times[t], i};
                p.baked = luminance(e.basis[size_t(i)]);
                p.reference = luminance(ref.irradiance[size_t(i)]);
                p.stdError = luminance(ref.stdError[size_t(i)]);
                p.scale = scale;
                p.error = scale > 0.0 ? (p.baked - p.reference) / scale : 0.0;
                points.push_back(p);
            }
        }
    }
    r.paragraph(fmt::format(
        "The Monte Carlo reference (<code>bake/reference.h</code>: path tracing with Embree, "
        "no cube, no shadow map, no SH; {} bounce(s) as baked) at {} of the {} baked probes, "
        "evenly through the file, at every baked hour, {} samples per basis direction ({} rays), "
        "against the 8-bit values the file holds. Error = (baked − reference) / the probe's "
        "largest reference value at that hour; the baker's own tests accept 5 % of it plus 4 "
        "standard errors (docs/baker.md, \"Checking the numbers\").{}",
        b.settings.bounces, want, baked.size(), o.samples, rays,
        b.settings.basis == 1
            ? " This bake stores SH L1 (basis 1): a stored value is the SH L1 irradiance in its "
              "direction, so the error also holds the basis's own error there "
              "(docs/probe-basis.md, \"Which basis: measured\")."
            : ""));
    nlohmann::json j = {{"probes", want}, {"samples", o.samples}, {"rays", rays}};
    if (points.empty()) {
        r.paragraph("The bake holds no baked probe.");
        return j;
    }
    LineChart scatter{.xLabel = "reference (normalized irradiance, luminance)",
                      .yLabel = "baked",
                      .width = 420,
                      .height = 420};
    double top = 0.0;
    for (const AccuracyPoint& p : points) top = std::max({top, p.baked, p.reference});
    top = top > 0.0 ? top * 1.05 : 1.0;
    ChartSeries dots{"one basis value at one hour", kPalette[0], {}, true};
    for (const AccuracyPoint& p : points) dots.points.push_back({p.reference, p.baked});
    scatter.series = {dots, {"baked = reference", kPalette[3], {{0, 0}, {top, top}}, false, true}};
    scatter.xMin = scatter.yMin = 0.0;
    scatter.xMax = scatter.yMax = top;
    const double range = 0.2;
    std::vector<double> edges, counts(20, 0.0);
    for (int i = 0; i <= 20; ++i) edges.push_back(100.0 * (-range + i * 2 * range / 20));
    size_t within = 0;
    for (const AccuracyPoint& p : points) {
        const int bin = std::clamp(int(std::floor((p.error + range) / (2 * range) * 20)), 0, 19);
        counts[size_t(bin)] += 1;
        within += std::abs(p.baked - p.reference) <= 0.05 * p.scale + 4.0 * p.stdError;
    }
    r.raw("<div class=\"pair\"><div>" + lineChartSvg(scatter) + "</div><div>" +
          histogramSvg(edges, counts, "error (% of the probe's largest value; ends hold the rest)",
                       "values", 520, 420) +
          "</div></div>\n");
    std::vector<AccuracyPoint> sorted = points;
    std::sort(sorted.begin(), sorted.end(), [](const AccuracyPoint& a, const AccuracyPoint& c) {
        return std::abs(a.error) > std::abs(c.error);
    });
    std::vector<double> mags;
    for (const AccuracyPoint& p : points) mags.push_back(std::abs(p.error));
    std::sort(mags.begin(), mags.end());
    const double median = mags[mags.size() / 2], p95 = mags[mags.size() * 95 / 100];
    r.paragraph(fmt::format("{} values: median |error| {:.2f} %, 95th percentile {:.2f} %, "
                            "largest {:.2f} %; {} within the baker's tolerance.",
                            points.size(), 100 * median, 100 * p95, 100 * mags.back(), within));
    std::vector<std::vector<std::string>> worst = {
        {"position (m)", "hour", "basis", "baked", "reference", "± std. error", "error"}};
    for (size_t i = 0; i < std::min<size_t>(10, sorted.size()); ++i) {
        const AccuracyPoint& p = sorted[i];
        worst.push_back(
            {fmt::format("({:.1f}, {:.1f}, {:.1f})", p.position.x, p.position.y, p.position.z),
             hourText(p.hour), kBasisNames[p.basis], fmt::format("{:.4f}", p.baked),
             fmt::format("{:.4f}", p.reference), fmt::format("{:.4f}", p.stdError),
             fmt::format("{:+.2f} %", 100 * p.error)});
    }
    r.raw("<h3>The worst values</h3>\n");
    r.table(worst);
    j["values"] = points.size();
    j["median_abs_error"] = median;
    j["p95_abs_error"] = p95;
    j["max_abs_error"] = mags.back();
    j["within_tolerance"] = within;
    return j;
}

} // namespace meridian::app
