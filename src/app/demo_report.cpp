#include "app/demo_report.h"

#include "app/bake_report.h"
#include "app/demo.h"
#include "app/svg_chart.h"
#include "core/error.h"
#include "core/file.h"
#include "core/progress.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <ctime>

namespace meridian::app {

std::string base64Encode(std::span<const uint8_t> bytes) {
    static constexpr char kAlphabet[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    size_t i = 0;
    for (; i + 3 <= bytes.size(); i += 3) {
        const uint32_t v = uint32_t(bytes[i]) << 16 | uint32_t(bytes[i + 1]) << 8 | bytes[i + 2];
        out += kAlphabet[v >> 18];
        out += kAlphabet[(v >> 12) & 63];
        out += kAlphabet[(v >> 6) & 63];
        out += kAlphabet[v & 63];
    }
    const size_t rest = bytes.size() - i;
    if (rest > 0) {
        uint32_t v = uint32_t(bytes[i]) << 16;
        if (rest == 2) v |= uint32_t(bytes[i + 1]) << 8;
        out += kAlphabet[v >> 18];
        out += kAlphabet[(v >> 12) & 63];
        out += rest == 2 ? kAlphabet[(v >> 6) & 63] : '=';
        out += '=';
    }
    return out;
}

std::string htmlEscape(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (char c : text) {
        switch (c) {
        case '&':
            out += "&amp;";
            break;
        case '<':
            out += "&lt;";
            break;
        case '>':
            out += "&gt;";
            break;
        case '"':
            out += "&quot;";
            break;
        case '\'':
            out += "&#39;";
            break;
        default:
            out += c;
        }
    }
    return out;
}

namespace {

std::string formatValue(double v, const std::string& unit) {
    const double a = std::abs(v);
    const std::string number = a >= 100   ? fmt::format("{:.0f}", v)
                               : a >= 10  ? fmt::format("{:.1f}", v)
                               : a >= 0.1 ? fmt::format("{:.2f}", v)
                                          : fmt::format("{:.3f}", v);
    return unit.empty() ? number : number + " " + unit;
}

const char* kStyle = R"(
body { font-family: system-ui, -apple-system, "Segoe UI", sans-serif; margin: 0 auto;
       max-width: 1500px; padding: 1em 2em; background: #f4f3ef; color: #1d1d1f; }
h1 { margin-bottom: 0.2em; }
h2 { border-bottom: 2px solid #c9c5b9; padding-bottom: 0.2em; margin-top: 2em; }
h3 { margin-bottom: 0.4em; }
p.lead { color: #555; margin-top: 0; }
figure { margin: 0 0 0.8em 0; display: inline-block; vertical-align: top; }
figure img { display: block; max-width: 100%; height: auto; border: 1px solid #bbb;
             image-rendering: auto; }
figcaption { font-size: 0.85em; color: #444; margin-top: 0.2em; }
.grid { display: grid; gap: 6px; }
.grid figure { margin: 0; }
.grid img { width: 100%; }
.scroll { overflow-x: auto; }
.scroll img { max-width: none; }
table { border-collapse: collapse; margin: 0.5em 0 1em 0; font-size: 0.92em; }
th, td { border: 1px solid #c9c5b9; padding: 0.25em 0.6em; text-align: left; vertical-align: top; }
th { background: #e6e3da; }
td.num, th.num { text-align: right; font-variant-numeric: tabular-nums; }
table.views td { padding: 2px; border: none; }
table.views th { background: none; border: none; font-weight: 600; }
.pair { display: flex; gap: 8px; flex-wrap: wrap; margin-bottom: 0.8em; }
.note { color: #555; font-size: 0.9em; }
nav.contents { background: #e6e3da; padding: 0.5em 0.8em; font-size: 0.92em; line-height: 1.7; }
nav.contents a { color: #1d1d1f; }
code { background: #e6e3da; padding: 0 0.25em; }
svg text { font-family: system-ui, sans-serif; font-size: 12px; fill: #1d1d1f; }
)";

} // namespace

std::string barChartSvg(const std::vector<Bar>& bars, const std::string& unit, int width) {
    // The label and value columns are as wide as their widest text (textWidthEstimate never
    // under-estimates), and the chart grows rather than clip one ("ake (navmesh + bake + write)").
    const int rowH = 22, top = 6;
    double widestLabel = 0.0, widestValue = 0.0;
    for (const Bar& b : bars) {
        widestLabel = std::max(widestLabel, textWidthEstimate(b.label));
        std::string value = formatValue(b.value, unit);
        if (!b.note.empty()) value += "  " + b.note;
        widestValue = std::max(widestValue, textWidthEstimate(value));
    }
    const int labelW = int(std::ceil(widestLabel)) + 12, valueW = int(std::ceil(widestValue)) + 10;
    width = std::max(width, labelW + valueW + 60);
    const int barW = width - labelW - valueW;
    double maxV = 0.0;
    for (const Bar& b : bars) maxV = std::max(maxV, b.value);
    if (maxV <= 0.0) maxV = 1.0;
    const int height = top * 2 + rowH * int(bars.size());
    std::string s = fmt::format("<svg width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\" "
                                "role=\"img\">\n",
                                width, height, width, height);
    // Colours cycle through a palette that stays distinguishable for common colour blindness
    // (Okabe & Ito, "Color Universal Design", 2008).
    static const char* kPalette[] = {"#0072B2", "#E69F00", "#009E73", "#D55E00",
                                     "#56B4E9", "#CC79A7", "#F0E442", "#999999"};
    for (size_t i = 0; i < bars.size(); ++i) {
        const Bar& b = bars[i];
        const int y = top + int(i) * rowH;
        const double w = std::max(0.0, b.value) / maxV * barW;
        s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{}</text>\n", labelW - 8,
                         y + 15, htmlEscape(b.label));
        s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{:.1f}\" height=\"{}\" fill=\"{}\"/>\n",
                         labelW, y + 3, std::max(w, 1.0), rowH - 6, kPalette[i % 8]);
        std::string value = formatValue(b.value, unit);
        if (!b.note.empty()) value += "  " + b.note;
        s += fmt::format("<text x=\"{:.1f}\" y=\"{}\">{}</text>\n", labelW + w + 6, y + 15,
                         htmlEscape(value));
    }
    s += "</svg>\n";
    return s;
}

HtmlReport::HtmlReport(std::filesystem::path dir, std::string title, uintmax_t embedLimitBytes)
    : dir_(std::move(dir)), title_(std::move(title)), embedLimit_(embedLimitBytes) {}

namespace {
constexpr const char* kContentsMarker = "<!--contents-->";
}

void HtmlReport::heading(const std::string& text, int level) {
    level = std::clamp(level, 1, 6);
    if (level != 2) {
        body_ += fmt::format("<h{}>{}</h{}>\n", level, htmlEscape(text), level);
        return;
    }
    // An id of lower-case letters, digits and dashes, unique within the page.
    std::string id;
    for (char c : text) {
        if (std::isalnum(uint8_t(c)))
            id += char(std::tolower(uint8_t(c)));
        else if (!id.empty() && id.back() != '-')
            id += '-';
    }
    while (!id.empty() && id.back() == '-') id.pop_back();
    if (id.empty()) id = "section";
    const std::string base = id;
    for (int k = 2; std::any_of(toc_.begin(), toc_.end(), [&](auto& e) { return e.first == id; });
         ++k)
        id = fmt::format("{}-{}", base, k);
    toc_.push_back({id, text});
    body_ += fmt::format("<h2 id=\"{}\">{}</h2>\n", id, htmlEscape(text));
}

void HtmlReport::contents() {
    body_ += kContentsMarker;
}

void HtmlReport::paragraph(const std::string& html) {
    body_ += "<p>" + html + "</p>\n";
}

void HtmlReport::raw(const std::string& html) {
    body_ += html;
}

void HtmlReport::table(const std::vector<std::vector<std::string>>& rows,
                       const std::string& cssClass) {
    if (rows.empty()) return;
    body_ += cssClass.empty() ? "<table>\n" : "<table class=\"" + cssClass + "\">\n";
    for (size_t r = 0; r < rows.size(); ++r) {
        body_ += "<tr>";
        for (const std::string& cell : rows[r]) {
            const char* tag = r == 0 ? "th" : "td";
            // Numbers (and figures with units) align right so columns can be compared.
            const bool numeric = !cell.empty() &&
                                 (std::isdigit(uint8_t(cell[0])) || cell[0] == '-') &&
                                 cell.find('<') == std::string::npos;
            body_ += numeric ? fmt::format("<{} class=\"num\">{}</{}>", tag, cell, tag)
                             : fmt::format("<{}>{}</{}>", tag, cell, tag);
        }
        body_ += "</tr>\n";
    }
    body_ += "</table>\n";
}

std::string HtmlReport::figure(const std::filesystem::path& relative, const std::string& caption,
                               int displayWidth) {
    const std::filesystem::path file = dir_ / relative;
    std::error_code ec;
    const uintmax_t bytes = std::filesystem::file_size(file, ec);
    if (ec)
        fail("{}: the report shows this image but it was not written ({})", file.string(),
             ec.message());
    const std::string rel = relative.generic_string();
    images_.push_back(rel);
    std::string src;
    if (bytes <= embedLimit_ || inlineOnly_) {
        src = "data:image/png;base64," + base64Encode(readFile(file));
        ++embedded_;
    } else {
        src = htmlEscape(rel);
    }
    const std::string style =
        displayWidth > 0 ? fmt::format(" style=\"width:{}px\"", displayWidth) : std::string();
    const std::string img =
        "<img src=\"" + src + "\" alt=\"" + htmlEscape(caption) + "\" loading=\"lazy\">";
    std::string s = "<figure" + style + ">" +
                    (inlineOnly_ ? img : "<a href=\"" + htmlEscape(rel) + "\">" + img + "</a>");
    if (!caption.empty()) s += "<figcaption>" + htmlEscape(caption) + "</figcaption>";
    s += "</figure>";
    return s;
}

std::string HtmlReport::html() const {
    std::string page = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
    page += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
    page += "<title>" + htmlEscape(title_) + "</title>\n<style>" + kStyle + "</style>\n";
    page += "</head>\n<body>\n";
    std::string nav = "<nav class=\"contents\">";
    for (size_t i = 0; i < toc_.size(); ++i)
        nav += fmt::format("{}<a href=\"#{}\">{}</a>", i ? " &middot; " : "", toc_[i].first,
                           htmlEscape(toc_[i].second));
    nav += "</nav>\n";
    std::string body = body_;
    if (const size_t at = body.find(kContentsMarker); at != std::string::npos)
        body.replace(at, std::string(kContentsMarker).size(), nav);
    page += body;
    page += "</body>\n</html>\n";
    return page;
}

// ---- The demo's report (Demo::writeReport and its sections; the run is in cmd_demo.cpp) ----

void Demo::writeReport(const PlacementMap& map) {
    const auto t0 = Clock::now();
    HtmlReport r(dir_, "Meridian demo");
    reportHead(r);
    reportHero(r);
    reportViews(r);
    reportGi(r);
    reportSkies(r);
    const nlohmann::json accuracy = reportLight(r);
    reportPlacement(r, map);
    reportBake(r);
    const MemoryFigures memory = reportMemory(r);
    const double total = reportTimings(r, t0);
    writeFileAtomic(dir_ / "index.html", r.html());
    writeReportJson(r, map, memory, total, accuracy);
}

nlohmann::json Demo::reportLight(HtmlReport& r) {
    const probes::Bake& b = *bake_.bake;
    std::vector<const WeatherPreset*> weathers;
    for (const std::string& w : plan_.weathers) weathers.push_back(&weather(w));
    DaySky sky(*ctx_);
    reportLightOverDay(r, b, weathers, sky);
    reportIrradianceMaps(r, b, dir_, nullptr);
    const bake::BakeScene scene{
        &world_.town.world, world_.flat.get(), world_.rays.get(), nullptr, {}};
    // The quick run checks a handful of probes with few samples: seconds, for the tests.
    return reportAccuracy(r, b, scene,
                          plan_.quick ? AccuracyOptions{.probes = 6, .samples = 256}
                                      : AccuracyOptions{.probes = 24, .samples = 1024});
}

void Demo::reportHead(HtmlReport& r) {
    const probes::Bake& b = *bake_.bake;
    const nlohmann::json& st = bake_.stats;
    // ---- Head ----
    char date[64] = {};
    const std::time_t now = std::time(nullptr);
    std::strftime(date, sizeof date, "%Y-%m-%d %H:%M", std::localtime(&now));
    r.raw("<h1>Meridian demo: the harbour town over a day</h1>\n");
    r.raw(fmt::format(
        "<p class=\"lead\">Town {} m, seed {} &middot; {} triangles &middot; {} probes in {} "
        "sectors &middot; bake {} &middot; rendered on {} &middot; {}{}</p>\n",
        plan_.town.size, plan_.town.seed, world_.town.world.triangleCount(),
        st.is_object() && st.contains("probes") ? st["probes"].value("placed", uint64_t(0)) : 0,
        b.sectors.size(), bake_.reused ? "<b>reused</b> from town.mbake" : "<b>baked</b> this run",
        htmlEscape(device_), date, plan_.quick ? " &middot; <b>quick mode</b>" : ""));
    r.raw("<p>Deferred normalized irradiance probes: the baker placed probes on the walkable "
          "navmesh, captured each once, relit it for 8 times of day with a white sun and stored "
          "one bounce in 4 basis directions; the renderer streams the 5&times;5 sectors around the "
          "camera, blends the two baked times around the hour and scales the result by the "
          "weather's sun colour and strength. Click any picture for its full-size PNG.</p>\n");
    r.contents();
}

void Demo::reportHero(HtmlReport& r) {
    // ---- Hero and decomposition ----
    r.heading("The frame and its terms");
    r.raw("<div class=\"pair\">" +
          r.figure(heroFile_, fmt::format("{} view at {}, clear ({}x{}); HDR: {}", plan_.heroCamera,
                                          hourLabel(plan_.heroHour), plan_.hero.width,
                                          plan_.hero.height, hdrFile_)) +
          "</div>\n");
    r.raw(
        "<div>" +
        r.figure(
            sheetFile_,
            "Decomposition: direct + sky (probe sky sets, world AO beyond) + indirect = combined; "
            "SSAO darkens the ambient terms (combined x ssao), SSR adds "
            "reflections, the fog volume scatters in; tone mapped = final. "
            "Lighting layers are shown through the frame's own exposure and "
            "tone curve.") +
        "</div>\n");
    {
        std::string cells;
        for (const auto& [label, file] : layerFiles_) cells += r.figure(file, label);
        r.raw("<details><summary>Each layer at full size</summary><div class=\"grid\" "
              "style=\"grid-template-columns: repeat(2, 1fr)\">" +
              cells + "</div></details>\n");
    }
}

void Demo::reportViews(HtmlReport& r) {
    // ---- Views ----
    for (const std::string& w : plan_.weathers) {
        r.heading(fmt::format("Views over the day: {}", w));
        const WeatherPreset& preset = weather(w);
        if (!preset.description.empty()) r.paragraph(htmlEscape(preset.description));
        for (const DemoCamera& cam : cameras_) {
            r.raw(fmt::format("<h3>{}</h3>\n", htmlEscape(cam.description)));
            const auto& list = views_[w][cam.name];
            const int cols = int(std::min<size_t>(5, list.size()));
            std::string cells;
            // Hours between the baked ones say so: the probes there are the runtime's blend.
            for (const auto& [hour, file] : list) {
                const std::string role = hourRole(*bake_.bake, hour);
                cells += r.figure(file, fmt::format("{} {}{}", hourLabel(hour), w,
                                                    role == "baked" ? "" : " (" + role + ")"));
            }
            r.raw(fmt::format("<div class=\"grid\" style=\"grid-template-columns: repeat({}, "
                              "1fr)\">{}</div>\n",
                              cols, cells));
        }
    }
    if (plan_.weathers.size() > 1) {
        r.heading("Weather side by side");
        r.paragraph("The same view and hour under each weather: the sun's path is the same, the "
                    "weather scales and tints the light, the sky and the probes' bounce.");
        for (const DemoCamera& cam : cameras_) {
            // The hour nearest mid-morning, where every weather differs most.
            const auto& list = views_[plan_.weathers.front()][cam.name];
            size_t pick = 0;
            for (size_t i = 0; i < list.size(); ++i)
                if (std::abs(list[i].first - 9.0) < std::abs(list[pick].first - 9.0)) pick = i;
            std::string cells;
            for (const std::string& w : plan_.weathers)
                cells +=
                    r.figure(views_[w][cam.name][pick].second,
                             fmt::format("{} {} {}", cam.name, hourLabel(list[pick].first), w));
            r.raw(fmt::format("<div class=\"grid\" style=\"grid-template-columns: repeat({}, "
                              "1fr)\">{}</div>\n",
                              plan_.weathers.size(), cells));
        }
    }
}

void Demo::reportGi(HtmlReport& r) {
    // ---- GI on/off ----
    r.heading("Probe GI on and off");
    r.paragraph("Each pair is the same frame with the probe term switched off (the neutral "
                "constant everywhere) and on; the third picture is the probe term alone at four "
                "times the exposure. The difference images under the pairs show what the probes "
                "add, on a scale with its legend.");
    for (const GiPair& p : giPairs_) {
        r.raw("<div class=\"grid\" style=\"grid-template-columns: repeat(3, 1fr)\">" +
              r.figure(p.off, fmt::format("{} {} clear, GI off", p.camera, hourLabel(p.hour))) +
              r.figure(p.on, fmt::format("{} {} clear, GI on", p.camera, hourLabel(p.hour))) +
              r.figure(p.indirect,
                       fmt::format("probe GI alone, x4: {:.1f} % of the light on the geometry; "
                                   "mean |on - off| = {:.2f} / 255",
                                   100.0 * p.indirectShare, p.meanDiff)) +
              "</div>\n");
    }
    std::vector<GiView> views;
    for (const GiPair& p : giPairs_)
        views.push_back({fmt::format("{} {}", p.camera, hourLabel(p.hour)), p.onHdr, p.offHdr});
    reportGiDifference(r, views, dir_);

    // ---- The sky term ----
    r.heading("The sky in the probes");
    r.paragraph("The same frames with the sky light from the probes' sky sets (the default: what "
                "each probe sees of a unit sky, directly and after the bounces, times the "
                "weather's sky) and with the seed's sky term, the top-down world AO times the "
                "ambient cube, everywhere. The shares are of the ambient light on the geometry "
                "(the sky and indirect layers, luminance), and of the direct light in all.");
    std::vector<GiView> skyViews;
    std::vector<std::vector<std::string>> shares = {{"view", "sky share of the ambient",
                                                     "sun-bounce share of the ambient",
                                                     "direct share of all"}};
    for (const GiPair& p : giPairs_) {
        shares.push_back({fmt::format("{} {}", p.camera, hourLabel(p.hour)),
                          fmt::format("{:.1f} %", 100.0 * p.skyShare),
                          fmt::format("{:.1f} %", 100.0 * p.bounceShare),
                          fmt::format("{:.1f} %", 100.0 * p.directShare)});
        if (p.skyOff.empty()) continue;
        r.raw("<div class=\"grid\" style=\"grid-template-columns: repeat(2, 1fr)\">" +
              r.figure(p.skyOff, fmt::format("{} {} clear, sky: world AO x ambient cube", p.camera,
                                             hourLabel(p.hour))) +
              r.figure(p.on, fmt::format("{} {} clear, sky: the probes' sky sets", p.camera,
                                         hourLabel(p.hour))) +
              "</div>\n");
        skyViews.push_back(
            {fmt::format("{} {}", p.camera, hourLabel(p.hour)), p.onHdr, p.skyOffHdr});
    }
    r.table(shares);
    DifferenceLabels labels;
    labels.heading = "What the probes' sky sets change";
    labels.intro = "Per view, the luminance of the HDR frame with the probes' sky sets minus the "
                   "same frame with the world AO x ambient cube, before tone mapping: red where "
                   "the sky sets give more light, blue where they give less.";
    labels.folder = "sky-diff";
    labels.on = "probe sky";
    labels.off = "world AO sky";
    reportGiDifference(r, skyViews, dir_, labels);
    reportBounces(r);

    // ---- Time-lapse ----
    r.heading("Time-lapse");
    r.paragraph(fmt::format("The {} view through the day under clear weather, {} frames.",
                            plan_.stripCamera, plan_.stripHours.size()));
    r.raw("<div class=\"scroll\">" + r.figure(stripFile_, "") + "</div>\n");
}

void Demo::reportBounces(HtmlReport& r) {
    // ---- One bounce against N ----
    const uint32_t n = bake_.bake->settings.bounces;
    r.heading(fmt::format("One bounce against {}", n));
    r.paragraph(fmt::format(
        "The same frames lit by the one-bounce probes of the same bake (the sun's first surface "
        "alone, the sky sets' direct light and first surface: what <code>bake --bounces 1</code> "
        "stores; handed back by the same run, {}) and by the {}-bounce probes the demo uses, with "
        "their ambient light (sky + indirect layers) at four times the exposure. The shares are of "
        "the {}-bounce ambient light on the geometry (luminance) and add up to 100 %.",
        htmlEscape(bake_.oneBounceReason), n, n));
    std::vector<GiView> views;
    std::vector<std::vector<std::string>> shares = {
        {"view", "sun bounce 1", fmt::format("sun bounces 2..{}", n), "sky: direct + 1 surface",
         fmt::format("sky: surfaces 2..{}", n), fmt::format("bounces 2..{}", n)}};
    for (const GiPair& p : giPairs_) {
        if (p.oneBounce.empty()) continue;
        const std::string view = fmt::format("{} {}", p.camera, hourLabel(p.hour));
        r.raw("<div class=\"grid\" style=\"grid-template-columns: repeat(4, 1fr)\">" +
              r.figure(p.oneBounce, view + " clear, 1 bounce") +
              r.figure(p.on, fmt::format("{} clear, {} bounces", view, n)) +
              r.figure(p.ambientOne, "ambient light, 1 bounce, x4") +
              r.figure(p.ambientMulti, fmt::format("ambient light, {} bounces, x4", n)) +
              "</div>\n");
        auto pct = [](double v) { return fmt::format("{:.1f} %", 100.0 * v); };
        shares.push_back({view, pct(p.sunOneShare), pct(p.sunMoreShare), pct(p.skyOneShare),
                          pct(p.skyMoreShare), pct(p.sunMoreShare + p.skyMoreShare)});
        views.push_back({view, p.onHdr, p.oneBounceHdr});
    }
    r.table(shares);
    DifferenceLabels labels;
    labels.heading = fmt::format("What bounces 2..{} add", n);
    labels.intro = fmt::format("Per view, the luminance of the HDR frame with the {}-bounce "
                               "probes minus the same frame with the one-bounce probes, before "
                               "tone mapping: red where the further bounces add light.",
                               n);
    labels.folder = "bounce-diff";
    labels.on = fmt::format("{} bounces", n);
    labels.off = "1 bounce";
    reportGiDifference(r, views, dir_, labels);
}

void Demo::reportPlacement(HtmlReport& r, const PlacementMap& map) {
    const probes::Bake& b = *bake_.bake;
    const nlohmann::json& st = bake_.stats;
    // ---- Placement ----
    const PlacementCounts& c = map.counts;
    r.heading("Probe placement");
    r.paragraph(fmt::format(
        "Probe columns every {} m; a probe stands {} m above the highest free surface of its "
        "column. Grid placement keeps every column with a surface; navmesh placement keeps only "
        "those over the reachable navmesh and replaces probes that ended up inside geometry by a "
        "connected neighbour (the yellow dots, with a line to the neighbour).",
        b.settings.spacing, b.settings.probeHeight));
    r.raw("<div>" + r.figure("placement.png", "grid versus navmesh placement") + "</div>\n");
    auto pct = [&](uint64_t v) {
        return c.grid ? fmt::format("{:.1f} %", 100.0 * double(v) / double(c.grid)) : "-";
    };
    r.table({{"probes", "count", "of grid"},
             {"grid placement", fmt::format("{}", c.grid), "100 %"},
             {"navmesh: kept", fmt::format("{}", c.kept), pct(c.kept)},
             {"navmesh: trimmed", fmt::format("{}", c.trimmed), pct(c.trimmed)},
             {"navmesh: replaced (collided)", fmt::format("{}", c.replaced), pct(c.replaced)},
             {"navmesh: collided, no neighbour (left empty)",
              st.is_object() && st.contains("probes")
                  ? fmt::format("{}", st["probes"].value("unresolved", uint64_t(0)))
                  : "unknown",
              ""}});
}

void Demo::reportBake(HtmlReport& r) {
    const probes::Bake& b = *bake_.bake;
    const nlohmann::json& st = bake_.stats;
    // ---- Bake ----
    r.heading("Bake");
    if (bake_.reused)
        r.paragraph(fmt::format(
            "The bake was <b>reused</b>: <code>town.mbake</code> names this world (content hash "
            "<code>{:016x}</code>) and the same settings, and every sector's CRC checked out; "
            "reading it took {:.2f} s. The stage times below are those of the run that made it.",
            b.world.contentHash, bake_.seconds));
    else
        r.paragraph(fmt::format("The bake was made this run ({}), in {:.1f} s including the "
                                "navmesh and writing the file.",
                                htmlEscape(bake_.reason), bake_.seconds));
    if (bake_.statsKnown) {
        const nlohmann::json& s = st["seconds"];
        std::vector<Bar> stages;
        if (bake_.navmeshSeconds > 0) stages.push_back({"navmesh", bake_.navmeshSeconds, ""});
        for (const char* k :
             {"placement", "capture", "shadows", "relight", "projection", "pack", "write"})
            stages.push_back({k, s.value(k, 0.0), ""});
        r.raw("<h3>Time per stage</h3>\n" + barChartSvg(stages, "s"));
        const nlohmann::json& rays = st["rays"];
        r.table({{"figure", "value"},
                 {"bake total (baker stages)", fmt::format("{:.2f} s", s.value("total", 0.0))},
                 {"threads", fmt::format("{}", st.value("threads", 0))},
                 {"rays: placement", fmt::format("{}", rays.value("placement", uint64_t(0)))},
                 {"rays: capture", fmt::format("{}", rays.value("capture", uint64_t(0)))},
                 {"rays: shadow maps", fmt::format("{}", rays.value("shadows", uint64_t(0)))},
                 {"shadow maps", fmt::format("{}", st.value("shadow_maps", uint64_t(0)))}});
    } else {
        r.paragraph("The statistics of the run that made the cached file were not found "
                    "(<code>town.bake.json</code> is missing or belongs to another file).");
    }
    {
        std::vector<std::vector<std::string>> rows = {{"bake setting", "value"}};
        rows.push_back(
            {"placement", b.settings.placement == probes::Placement::Navmesh ? "navmesh" : "grid"});
        rows.push_back({"spacing", fmt::format("{} m", b.settings.spacing)});
        rows.push_back({"sector", fmt::format("{0} x {0} probes ({1} m)", b.settings.sectorProbes,
                                              b.sectorSize())});
        rows.push_back(
            {"cube capture", fmt::format("{0} x {0} texels per face, {1} m range",
                                         b.settings.faceResolution, b.settings.captureDistance)});
        rows.push_back({"baked hours", fmt::format("{}", fmt::join(b.settings.times, ", "))});
        rows.push_back(
            {"place and date",
             fmt::format("{:.2f}°, {:.2f}°, {}-{:02}-{:02}, UTC{:+g}", b.location.latitudeDeg,
                         b.location.longitudeDeg, b.location.year, b.location.month, b.location.day,
                         b.location.timezoneHours)});
        r.table(rows);
    }
}

Demo::MemoryFigures Demo::reportMemory(HtmlReport& r) {
    const probes::Bake& b = *bake_.bake;
    const nlohmann::json& st = bake_.stats;
    // ---- Memory ----
    r.heading("Memory");
    const uint32_t n = b.settings.sectorProbes, times = b.timeCount();
    MemoryFigures m;
    const uint64_t texBytes = probes::sectorTextureBytes(n, times);
    const render::ProbeAtlas& atlas = renderer_->frame().atlas();
    const uint64_t atlasTex =
        uint64_t(atlas.irradiance.extent.width) * atlas.irradiance.extent.height * 4;
    const uint64_t atlasInfo = uint64_t(atlas.info.extent.width) * atlas.info.extent.height * 16;
    const uint64_t probes =
        st.is_object() && st.contains("probes") ? st["probes"].value("placed", uint64_t(0)) : 0;
    uint64_t stored = 0, layered = 0;
    for (const probes::Sector& s : b.sectors) {
        for (const probes::ProbeInfo& p : s.probes) stored += p.state != probes::ProbeState::Empty;
        for (const probes::Sector& l : s.layers)
            for (const probes::ProbeInfo& p : l.probes)
                layered += p.state != probes::ProbeState::Empty;
    }
    r.table(
        {{"figure", "bytes", ""},
         {"bake file (town.mbake)", fmt::format("{}", bake_.fileBytes), bytesText(bake_.fileBytes)},
         {"per stored sector (file)",
          fmt::format("{}", bake_.fileBytes / std::max<size_t>(1, b.sectors.size())),
          fmt::format("{} sectors stored of {} x {}", b.sectors.size(), b.grid.sectorsX,
                      b.grid.sectorsY)},
         {"sector texture", fmt::format("{}", texBytes),
          fmt::format("{} x {} RGBA8", probes::sectorTextureWidth(n),
                      probes::sectorTextureHeight(n, times))},
         {"GPU: 5 x 5 resident sector textures", fmt::format("{}", atlasTex),
          fmt::format("{} x {} RGBA8 ({})", atlas.irradiance.extent.width,
                      atlas.irradiance.extent.height, bytesText(atlasTex))},
         {"GPU: 5 x 5 probe records", fmt::format("{}", atlasInfo),
          fmt::format("{} x {} RGBA32F ({})", atlas.info.extent.width, atlas.info.extent.height,
                      bytesText(atlasInfo))},
         {"probes stored in the bake", fmt::format("{}", stored),
          probes ? fmt::format("{} placed by the baker", probes) : ""},
         {"height layers (K) and their probes", fmt::format("{}", b.settings.layers),
          fmt::format("{} probes in layers 1.. (the atlas holds K layers: docs/renderer.md, "
                      "\"Height layers\")",
                      layered)}});
    m.texBytes = texBytes;
    m.atlasTex = atlasTex;
    m.atlasInfo = atlasInfo;
    m.stored = stored;
    return m;
}

double Demo::reportTimings(HtmlReport& r, Clock::time_point t0) {
    // ---- Timings ----
    r.heading("Timings of this run");
    phase("report (HTML + images)", secondsSince(t0));
    const double total = secondsSince(start_);
    r.paragraph(fmt::format("Whole demo: <b>{}</b> on {} ({} frames, {} images written).",
                            formatDuration(total), htmlEscape(device_), totals_.frames,
                            imagesWritten_));
    r.raw(barChartSvg(phases_, "s", 720));
    if (totals_.frames > 0) {
        std::vector<Bar> passes;
        for (const std::string& name : totals_.passOrder)
            passes.push_back({name, totals_.passMs[name] / totals_.frames, ""});
        r.raw("<h3>GPU time per pass (mean over all frames, timestamp queries)</h3>\n" +
              barChartSvg(passes, "ms"));
        r.table(
            {{"per frame", "mean"},
             {"renderFrame wall time (with read-back)",
              fmt::format("{:.1f} ms", totals_.wallMs / totals_.frames)},
             {"GPU time (sum of passes)", fmt::format("{:.2f} ms", totals_.gpuMs / totals_.frames)},
             {"runtime update (CPU)",
              fmt::format("{:.4f} ms (max {:.4f} ms)", totals_.runtimeSumMs / totals_.frames,
                          totals_.runtimeMaxMs)},
             {"pixels", fmt::format("{:.0f}", double(totals_.pixels) / totals_.frames)}});
    }
    r.raw(fmt::format("<p class=\"note\">Device: {}. Cameras: {}. Generated by <code>meridian "
                      "demo</code> {}.</p>\n",
                      htmlEscape(device_), cameras_.size(), MERIDIAN_VERSION));
    return total;
}

void Demo::writeReportJson(const HtmlReport& r, const PlacementMap& map, const MemoryFigures& m,
                           double total, const nlohmann::json& accuracy) {
    const probes::Bake& b = *bake_.bake;
    const PlacementCounts& c = map.counts;
    // A machine-readable summary beside the page (tests and scripts read it).
    nlohmann::ordered_json j;
    j["bake"] = {{"file", "town.mbake"},
                 {"reused", bake_.reused},
                 {"reason", bake_.reason},
                 {"file_bytes", bake_.fileBytes},
                 {"sectors", b.sectors.size()},
                 {"stats", bake_.statsKnown ? bake_.stats : nlohmann::json()},
                 {"one_bounce",
                  {{"file", bake_.oneBounceFile.filename().string()},
                   {"reason", bake_.oneBounceReason},
                   {"seconds", bake_.oneBounceSeconds}}}};
    // The GI views' one bounce against N: the shares of the N-bounce ambient light.
    nlohmann::ordered_json bounces = nlohmann::ordered_json::array();
    for (const GiPair& p : giPairs_)
        if (!p.oneBounce.empty())
            bounces.push_back({{"view", fmt::format("{} {}", p.camera, hourLabel(p.hour))},
                               {"one_bounce", p.oneBounce},
                               {"ambient_one_bounce", p.ambientOne},
                               {"ambient", p.ambientMulti},
                               {"sun_bounce_1", p.sunOneShare},
                               {"sun_bounces_2_n", p.sunMoreShare},
                               {"sky_direct_1", p.skyOneShare},
                               {"sky_surfaces_2_n", p.skyMoreShare}});
    j["bounces"] = {{"n", b.settings.bounces}, {"views", bounces}};
    j["placement"] = {
        {"grid", c.grid}, {"kept", c.kept}, {"trimmed", c.trimmed}, {"replaced", c.replaced}};
    j["memory"] = {{"bake_file_bytes", bake_.fileBytes},
                   {"bytes_per_sector", bake_.fileBytes / std::max<size_t>(1, b.sectors.size())},
                   {"sector_texture_bytes", m.texBytes},
                   {"gpu_resident_sector_texture_bytes", m.atlasTex},
                   {"gpu_resident_probe_record_bytes", m.atlasInfo},
                   {"probes", m.stored}};
    j["accuracy"] = accuracy;
    j["device"] = device_;
    j["frames"] = totals_.frames;
    j["seconds"] = total;
    nlohmann::ordered_json ph = nlohmann::ordered_json::array();
    for (const Bar& p : phases_) ph.push_back({{"phase", p.label}, {"seconds", p.value}});
    j["phases"] = ph;
    j["images"] = r.images();
    j["embedded_images"] = r.embeddedCount();
    writeFileAtomic(dir_ / "report.json", j.dump(2) + "\n");
}

} // namespace meridian::app
