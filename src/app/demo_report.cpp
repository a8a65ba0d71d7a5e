#include "app/demo_report.h"

#include "core/error.h"
#include "core/file.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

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
    const int rowH = 22, labelW = 190, valueW = 150, top = 6;
    const int barW = std::max(60, width - labelW - valueW);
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
    if (bytes <= embedLimit_) {
        src = "data:image/png;base64," + base64Encode(readFile(file));
        ++embedded_;
    } else {
        src = htmlEscape(rel);
    }
    const std::string style =
        displayWidth > 0 ? fmt::format(" style=\"width:{}px\"", displayWidth) : std::string();
    std::string s = "<figure" + style + "><a href=\"" + htmlEscape(rel) + "\"><img src=\"" + src +
                    "\" alt=\"" + htmlEscape(caption) + "\" loading=\"lazy\"></a>";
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

} // namespace meridian::app
