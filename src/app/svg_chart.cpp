#include "app/svg_chart.h"

#include "app/demo_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace meridian::app {

double textWidthEstimate(std::string_view text, double px) {
    // Advances of DejaVu Sans in em (its metrics: digits 0.636, lower case 0.52..0.65, upper case
    // 0.6..0.79, m and w 0.97 and 0.82, space 0.318), each class rounded up to its widest member
    // so a narrower system-ui font only leaves spare room.
    double em = 0.0;
    for (size_t i = 0; i < text.size(); ++i) {
        const unsigned char c = uint8_t(text[i]);
        if (c >= 0x80) {
            // A UTF-8 sequence (°, ×, –): one glyph, counted on its lead byte.
            if ((c & 0xC0) == 0xC0) em += 0.84;
            continue;
        }
        if (c == 'm' || c == 'w' || c == 'M' || c == 'W' || c == '%' || c == '@')
            em += 1.0;
        else if (std::isupper(c))
            em += 0.8;
        else if (std::isdigit(c))
            em += 0.64;
        else if (std::islower(c))
            em += 0.66;
        else if (c == ' ')
            em += 0.32;
        else
            em += 0.5;
    }
    return em * px + 2.0;
}

std::string hourText(double hour) {
    const int minutes = int(std::lround(hour * 60.0));
    return fmt::format("{:02}:{:02}", (minutes / 60) % 25, minutes % 60);
}

std::string cssColour(vec3 c) {
    auto byte = [](float v) { return int(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
    return fmt::format("#{:02x}{:02x}{:02x}", byte(c.x), byte(c.y), byte(c.z));
}

namespace {

// Ticks at 1, 2 or 5 times a power of ten covering [lo, hi] (Heckbert, "Nice numbers for graph
// labels", Graphics Gems, 1990).
std::vector<double> niceTicks(double lo, double hi, int want = 5) {
    if (!(hi > lo)) return {lo};
    const double raw = (hi - lo) / want;
    const double p = std::pow(10.0, std::floor(std::log10(raw)));
    const double f = raw / p;
    const double step = (f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0) * p;
    std::vector<double> t;
    for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step)
        t.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
    return t;
}

std::string tickText(double v) {
    const double a = std::abs(v);
    if (a == 0.0) return "0";
    if (a >= 1000 || a < 0.001) return fmt::format("{:.1e}", v);
    if (a >= 10) return fmt::format("{:.0f}", v);
    if (a >= 1) return fmt::format("{:.3g}", v);
    return fmt::format("{:.2g}", v);
}

std::string text(double x, double y, const std::string& s, const char* anchor = "start",
                 const std::string& extra = "") {
    return fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"{}\"{}>{}</text>\n", x, y,
                       anchor, extra, htmlEscape(s));
}

std::string svgOpen(int w, int h) {
    return fmt::format("<svg width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" role=\"img\">\n",
                       w, h);
}

// The plot area and axes shared by the line chart and the histogram: margins sized to the
// labels they hold.
struct Frame {
    double x0, x1, y0, y1;         // plot rectangle (y0 top)
    double xMin, xMax, yMin, yMax; // data range
    double px(double x) const { return x0 + (x - xMin) / (xMax - xMin) * (x1 - x0); }
    double py(double y) const { return y1 - (y - yMin) / (yMax - yMin) * (y1 - y0); }
};

Frame makeFrame(int width, int height, double xMin, double xMax, double yMin, double yMax,
                const std::vector<std::string>& yTickLabels, int legendRows) {
    double tickW = 0.0;
    for (const std::string& s : yTickLabels) tickW = std::max(tickW, textWidthEstimate(s));
    Frame f;
    f.x0 = 22.0 + tickW + 8.0; // rotated y label, tick labels, gap
    f.x1 = width - 24.0;       // half of the last x tick label
    f.y0 = 10.0 + 18.0 * legendRows;
    // Tick labels, then the x label. A label's box is its font's line (ascent + descent, about
    // 1.2 em), taller than its glyphs: x tick labels start 9 px under the axis so that they clear
    // the lowest y tick label, which is centred on the axis.
    f.y1 = height - 46.0;
    f.xMin = xMin;
    f.xMax = xMax > xMin ? xMax : xMin + 1.0;
    f.yMin = yMin;
    f.yMax = yMax > yMin ? yMax : yMin + 1.0;
    return f;
}

std::string axes(const Frame& f, const std::vector<double>& xTicks, bool hours,
                 const std::vector<double>& yTicks, const std::string& xLabel,
                 const std::string& yLabel, int height) {
    std::string s =
        fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" "
                    "fill=\"#fbfaf7\" stroke=\"#999\"/>\n",
                    f.x0, f.y0, f.x1 - f.x0, f.y1 - f.y0);
    for (double t : yTicks) {
        const double y = f.py(t);
        s += fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" "
                         "stroke=\"#ddd\"/>\n",
                         f.x0, y, f.x1, y);
        s += text(f.x0 - 4, y + 4, tickText(t), "end");
    }
    for (double t : xTicks) {
        const double x = f.px(t);
        s += fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" "
                         "stroke=\"#999\"/>\n",
                         x, f.y1, x, f.y1 + 4);
        s += text(x, f.y1 + 20, hours ? hourText(t) : tickText(t), "middle");
    }
    s += text((f.x0 + f.x1) / 2, height - 6, xLabel, "middle");
    const double cy = (f.y0 + f.y1) / 2;
    s += text(14, cy, yLabel, "middle", fmt::format(" transform=\"rotate(-90 14 {:.1f})\"", cy));
    return s;
}

// Legend entries in rows that fit `width`; returns the markup and sets the number of rows.
std::string legend(const std::vector<ChartSeries>& series, double x0, int width, int* rows) {
    std::string s;
    double x = x0;
    int row = 0;
    for (const ChartSeries& e : series) {
        if (e.label.empty()) continue;
        const double w = 22.0 + textWidthEstimate(e.label) + 14.0;
        if (x > x0 && x + w > width) {
            x = x0;
            ++row;
        }
        const double y = 14.0 + 18.0 * row;
        s += fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" "
                         "stroke=\"{}\" stroke-width=\"3\"{}/>\n",
                         x, y - 4, x + 16, y - 4, e.colour,
                         e.dashed ? " stroke-dasharray=\"4 3\"" : "");
        s += text(x + 22, y, e.label);
        x += w;
    }
    *rows = series.empty() ? 0 : row + 1;
    return s;
}

} // namespace

std::string lineChartSvg(const LineChart& c) {
    double xMin = c.xMin, xMax = c.xMax, yMin = c.yMin, yMax = c.yMax;
    if (!(xMax > xMin)) {
        xMin = 1e300, xMax = -1e300;
        for (const ChartSeries& s : c.series)
            for (const ChartPoint& p : s.points)
                xMin = std::min(xMin, p.x), xMax = std::max(xMax, p.x);
    }
    if (!(yMax > yMin)) {
        yMin = 0.0, yMax = 0.0;
        for (const ChartSeries& s : c.series)
            for (const ChartPoint& p : s.points)
                yMin = std::min(yMin, p.y), yMax = std::max(yMax, p.y);
        if (!(yMax > yMin)) yMax = yMin + 1.0;
        const double pad = 0.05 * (yMax - yMin);
        yMax += pad;
        if (yMin < 0.0) yMin -= pad;
    }
    const std::vector<double> yTicks = niceTicks(yMin, yMax);
    std::vector<std::string> yLabels;
    for (double t : yTicks) yLabels.push_back(tickText(t));
    // The legend's rows decide the top margin: lay it out once to count them.
    int rows = 0;
    (void)legend(c.series, 40.0, c.width, &rows);
    Frame f = makeFrame(c.width, c.height, xMin, xMax, yMin, yMax, yLabels, rows);
    std::string s = svgOpen(c.width, c.height);
    s += legend(c.series, f.x0, c.width, &rows);
    const std::vector<double> xTicks = !c.xTicks.empty() ? c.xTicks
                                       : c.hours
                                           ? std::vector<double>{0, 3, 6, 9, 12, 15, 18, 21, 24}
                                           : niceTicks(xMin, xMax);
    s += axes(f, xTicks, c.hours, yTicks, c.xLabel, c.yLabel, c.height);
    for (const ChartMarker& m : c.markers) {
        const double x = f.px(m.x);
        s += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" "
                         "stroke=\"#7a6f5a\" stroke-dasharray=\"2 3\"><title>{3}</title></line>\n",
                         x, f.y0, f.y1, htmlEscape(m.label));
    }
    for (const ChartSeries& e : c.series) {
        if (e.dots) {
            for (const ChartPoint& p : e.points)
                s += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"2.5\" fill=\"{}\" "
                                 "fill-opacity=\"0.7\"/>\n",
                                 f.px(p.x), f.py(p.y), e.colour);
            continue;
        }
        std::string pts;
        for (const ChartPoint& p : e.points)
            pts += fmt::format("{:.1f},{:.1f} ", f.px(p.x), f.py(std::clamp(p.y, yMin, yMax)));
        s += fmt::format(
            "<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\"{}/>\n", pts,
            e.colour, e.dashed ? " stroke-dasharray=\"5 3\"" : "");
    }
    return s + "</svg>\n";
}

std::string histogramSvg(const std::vector<double>& edges, const std::vector<double>& counts,
                         const std::string& xLabel, const std::string& yLabel, int width,
                         int height) {
    double top = 1.0;
    for (double v : counts) top = std::max(top, v);
    const std::vector<double> yTicks = niceTicks(0.0, top * 1.05);
    std::vector<std::string> yLabels;
    for (double t : yTicks) yLabels.push_back(tickText(t));
    const Frame f = makeFrame(width, height, edges.front(), edges.back(), 0.0,
                              std::max(top * 1.05, yTicks.back()), yLabels, 0);
    std::string s = svgOpen(width, height);
    s += axes(f, niceTicks(edges.front(), edges.back(), 6), false, yTicks, xLabel, yLabel, height);
    for (size_t i = 0; i + 1 < edges.size() && i < counts.size(); ++i) {
        const double x0 = f.px(edges[i]), x1 = f.px(edges[i + 1]), y = f.py(counts[i]);
        s += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" "
                         "fill=\"#0072B2\"/>\n",
                         x0 + 0.5, y, std::max(0.5, x1 - x0 - 1.0), f.y1 - y);
    }
    return s + "</svg>\n";
}

std::string colourBarSvg(const std::function<vec3(double)>& colour,
                         const std::vector<ColourTick>& ticks, const std::string& label,
                         int width) {
    double half = 0.0; // room for the first and last tick labels to centre on the ends
    for (const ColourTick& t : ticks) half = std::max(half, textWidthEstimate(t.label) / 2);
    const double x0 = 4.0 + half, x1 = width - 4.0 - half;
    const int height = 62;
    std::string s = svgOpen(width, height);
    const int steps = 64;
    for (int i = 0; i < steps; ++i) {
        const double t = (i + 0.5) / steps;
        s +=
            fmt::format("<rect x=\"{:.2f}\" y=\"4\" width=\"{:.2f}\" height=\"16\" fill=\"{}\"/>\n",
                        x0 + (x1 - x0) * i / steps, (x1 - x0) / steps + 0.3, cssColour(colour(t)));
    }
    for (const ColourTick& t : ticks) {
        const double x = x0 + (x1 - x0) * t.t;
        s += fmt::format(
            "<line x1=\"{0:.1f}\" y1=\"20\" x2=\"{0:.1f}\" y2=\"25\" stroke=\"#333\"/>\n", x);
        s += text(x, 37, t.label, "middle");
    }
    s += text(width / 2.0, 55, label, "middle");
    return s + "</svg>\n";
}

std::string colourStripSvg(const std::vector<double>& hours, const std::vector<ColourRow>& rows,
                           const std::vector<ChartMarker>& markers, int width) {
    double labelW = 0.0;
    for (const ColourRow& r : rows) labelW = std::max(labelW, textWidthEstimate(r.label));
    const double x0 = labelW + 10.0, x1 = width - 24.0, band = 20.0, gap = 4.0;
    const int height = int(rows.size() * (band + gap) + 30);
    std::string s = svgOpen(width, height);
    auto px = [&](double h) { return x0 + h / 24.0 * (x1 - x0); };
    for (size_t r = 0; r < rows.size(); ++r) {
        const double y = r * (band + gap);
        s += text(x0 - 6, y + 14, rows[r].label, "end");
        for (size_t i = 0; i < hours.size() && i < rows[r].colours.size(); ++i) {
            const double a = px(hours[i]), b = i + 1 < hours.size() ? px(hours[i + 1]) : x1;
            s += fmt::format("<rect x=\"{:.2f}\" y=\"{:.1f}\" width=\"{:.2f}\" height=\"{}\" "
                             "fill=\"{}\"/>\n",
                             a, y, std::max(0.5, b - a + 0.3), band, cssColour(rows[r].colours[i]));
        }
    }
    const double bottom = rows.size() * (band + gap);
    for (const ChartMarker& m : markers)
        s += fmt::format("<line x1=\"{0:.1f}\" y1=\"0\" x2=\"{0:.1f}\" y2=\"{1:.1f}\" "
                         "stroke=\"#000\" stroke-width=\"1\"><title>{2}</title></line>\n",
                         px(m.x), bottom, htmlEscape(m.label));
    for (int h = 0; h <= 24; h += 3) s += text(px(h), bottom + 16, hourText(h), "middle");
    return s + "</svg>\n";
}

} // namespace meridian::app
