// Charts as inline SVG for the reports (docs/report.md, "Charts"): line charts over the day,
// scatter plots, histograms, colour bars and colour strips. Every label is placed from an
// estimate of its width that is never smaller than what a browser draws (textWidthEstimate), and
// the margins grow to hold the widest label, so no text is clipped; tests/app/test_report.cpp
// checks every <text> against its <svg> in a real browser.
#pragma once

#include "core/math.h"

#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace meridian::app {

// Width in pixels of `text` at `px` pixels in the page's sans-serif font, over-estimated: per
// glyph class the advance of DejaVu Sans (Debian's default sans, one of the widest), rounded up.
double textWidthEstimate(std::string_view text, double px = 12.0);

struct ChartPoint {
    double x = 0.0, y = 0.0;
};

struct ChartSeries {
    std::string label;
    std::string colour; // CSS colour
    std::vector<ChartPoint> points;
    bool dots = false;   // points as dots (scatter), not a line
    bool dashed = false; // a dashed line
};

// A labelled vertical line (a baked hour).
struct ChartMarker {
    double x = 0.0;
    std::string label;
};

struct LineChart {
    std::string xLabel, yLabel;
    std::vector<ChartSeries> series;
    std::vector<ChartMarker> markers;
    std::vector<double> xTicks;    // empty: 5 or so nice ticks
    double xMin = 0.0, xMax = 0.0; // equal: from the data
    double yMin = 0.0, yMax = 0.0; // equal: from the data (0 included)
    bool hours = false;            // x is an hour: ticks read 00:00, 06:00, ...
    int width = 640, height = 240;
};

std::string lineChartSvg(const LineChart& chart);

// Bars of a histogram: bin i covers [edges[i], edges[i + 1]).
std::string histogramSvg(const std::vector<double>& edges, const std::vector<double>& counts,
                         const std::string& xLabel, const std::string& yLabel, int width = 640,
                         int height = 220);

// A horizontal colour bar: `colour(t)` for t in [0, 1] (sRGB bytes), ticks at positions t with
// labels, and the quantity with its unit under it.
struct ColourTick {
    double t = 0.0;
    std::string label;
};
std::string colourBarSvg(const std::function<vec3(double)>& colour,
                         const std::vector<ColourTick>& ticks, const std::string& label,
                         int width = 480);

// Rows of colour over the day: one band per row, `colours[row][i]` sRGB in [0, 1] at hour
// hours[i], each band labelled on the left; hour ticks below, markers as thin lines.
struct ColourRow {
    std::string label;
    std::vector<vec3> colours;
};
std::string colourStripSvg(const std::vector<double>& hours, const std::vector<ColourRow>& rows,
                           const std::vector<ChartMarker>& markers, int width = 640);

// "06:00", "07:30".
std::string hourText(double hour);
// A CSS colour for sRGB components in [0, 1].
std::string cssColour(vec3 srgb);

} // namespace meridian::app
