// The demo's HTML report (docs/demo.md): one self-contained page, DIR/index.html, that opens from
// its folder with no server and no external assets. Small images are embedded as base64 data URIs;
// larger ones are referenced by a path relative to DIR (they are written there); every picture
// links to its full-size PNG. Charts are inline SVG. No scripts, no web fonts, no network.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace meridian::app {

// RFC 4648 base64 (standard alphabet, '=' padding).
std::string base64Encode(std::span<const uint8_t> bytes);

// Escapes &, <, >, " and ' for HTML text and attribute values.
std::string htmlEscape(std::string_view text);

struct Bar {
    std::string label;
    double value = 0.0;
    std::string note; // printed after the value ("" for none)
};

// A horizontal bar chart as an inline <svg>: one row per bar, the label on the left, the value
// (formatted with `unit`, e.g. "s") at the end of the bar. Bars scale to the largest value.
std::string barChartSvg(const std::vector<Bar>& bars, const std::string& unit, int width = 640);

class HtmlReport {
  public:
    // `dir` is the folder the page is written into; image paths are relative to it. Images whose
    // file is at most `embedLimitBytes` are embedded.
    HtmlReport(std::filesystem::path dir, std::string title, uintmax_t embedLimitBytes = 96 * 1024);
    // Every image embedded and none linked: one file that holds everything (`meridian report`),
    // whose picture files may be deleted once html() is made.
    void embedEverything() { inlineOnly_ = true; }

    // A heading (text escaped). Level-2 headings get an id (from the text) and a line in the
    // table of contents, which contents() places.
    void heading(const std::string& text, int level = 2);
    void contents(); // where the table of contents goes (filled in by html())
    void paragraph(const std::string& html); // raw HTML (callers escape)
    void raw(const std::string& html);
    // A table: the first row is the header; cells are raw HTML.
    void table(const std::vector<std::vector<std::string>>& rows, const std::string& cssClass = "");

    // An <img> for DIR/relative (which must exist), linked to that file, with a caption under it.
    // `displayWidth` (CSS pixels, 0 = natural size up to the page width) sets how large it shows.
    // Returns the markup instead of appending it, so callers can place it in grids and tables.
    std::string figure(const std::filesystem::path& relative, const std::string& caption,
                       int displayWidth = 0);

    // Every image the page shows, as paths relative to DIR, in order.
    const std::vector<std::string>& images() const { return images_; }
    size_t embeddedCount() const { return embedded_; }

    // The whole page.
    std::string html() const;

  private:
    std::filesystem::path dir_;
    std::string title_;
    uintmax_t embedLimit_;
    std::string body_;
    std::vector<std::string> images_;
    std::vector<std::pair<std::string, std::string>> toc_; // id, text
    size_t embedded_ = 0;
    bool inlineOnly_ = false;
};

} // namespace meridian::app
