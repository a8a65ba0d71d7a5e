// `meridian report` as a lighting artist opens it (issue 19): on the example bake
// (tests/data/example/), one self-contained page whose every picture is an embedded PNG, with the
// sections the issue lists; then the page in a real headless browser (Debian's chromium, a
// declared dependency: scripts/install-deps.sh): it loads with no console message and no missing
// picture, every SVG label lies inside its chart and overlaps no other, and a screenshot is taken.
#include "core/file.h"
#include "core/image.h"
#include "support/cli.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <regex>

namespace meridian::test {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

// What the browser runs on a copy of the page, after everything has loaded: every <img> decoded,
// every <text> of every <svg> inside that svg's box and clear of the other labels (screen
// rectangles, so rotated labels count as drawn). The result goes into the DOM, which
// chromium --dump-dom prints.
const char* kCheckScript = R"(<script>
window.addEventListener('load', () => {
  const problems = [];
  let images = 0, texts = 0;
  for (const img of document.images) {
    ++images;
    if (!(img.complete && img.naturalWidth > 0)) problems.push('missing image: ' + img.alt);
  }
  for (const svg of document.querySelectorAll('svg')) {
    const box = svg.getBoundingClientRect();
    const rects = [];
    for (const t of svg.querySelectorAll('text')) {
      ++texts;
      const r = t.getBoundingClientRect();
      if (r.left < box.left - 0.5 || r.right > box.right + 0.5 || r.top < box.top - 0.5 ||
          r.bottom > box.bottom + 0.5)
        problems.push('clipped: "' + t.textContent + '" [' + [r.left - box.left, r.right - box.left,
                      r.top - box.top, r.bottom - box.top].map(v => v.toFixed(1)) + '] in ' +
                      box.width + 'x' + box.height);
      for (const [o, s] of rects)
        if (Math.min(r.right, o.right) - Math.max(r.left, o.left) > 1 &&
            Math.min(r.bottom, o.bottom) - Math.max(r.top, o.top) > 1)
          problems.push('overlap: "' + t.textContent + '" and "' + s + '"');
      rects.push([r, t.textContent]);
    }
  }
  const pre = document.createElement('pre');
  pre.id = 'check-result';
  pre.textContent = JSON.stringify({images, texts, problems});
  document.body.appendChild(pre);
});
</script>
)";

// Headless chromium; the result holds its stdout and stderr.
CommandResult chromium(const std::string& args) {
    // --no-sandbox: CI runs the tests as root, where chromium's sandbox refuses to start.
    const std::string cmd = "timeout 120 chromium --headless --no-sandbox --disable-gpu "
                            "--hide-scrollbars --enable-logging=stderr --v=0 " +
                            args + " 2>&1";
    return runCommand(cmd);
}

// Console messages of the page (chromium logs them as "...:CONSOLE(line)] "text", source: ...").
std::vector<std::string> consoleLines(const std::string& log) {
    std::vector<std::string> out;
    std::stringstream ss(log);
    for (std::string line; std::getline(ss, line);)
        if (line.find(":CONSOLE") != std::string::npos) out.push_back(line);
    return out;
}

class ReportCli : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        dir_ = new fs::path(testOutDir("report"));
        const fs::path bake = testDataDir() / "example" / "example.mbake";
        result_ = new CommandResult(runMeridian(
            "report --bake " + bake.string() + " --weather clear,overcast --out " +
            (*dir_ / "page.html").string() + " --json " + (*dir_ / "page.json").string() +
            " --resolution 96x54 --mc-probes 4 --mc-samples 64 --validation"));
    }
    static void TearDownTestSuite() {
        delete dir_;
        delete result_;
    }
    static fs::path* dir_;
    static CommandResult* result_;
};
fs::path* ReportCli::dir_ = nullptr;
CommandResult* ReportCli::result_ = nullptr;

TEST_F(ReportCli, OnePageWithEverySectionAndOnlyEmbeddedPictures) {
    ASSERT_EQ(result_->exitCode, 0) << result_->output;
    // The page is the only file: the pictures' scratch folder is gone.
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(*dir_)) files.push_back(e.path().filename());
    EXPECT_THAT(files, ::testing::UnorderedElementsAre("page.html", "page.json"));
    const std::string html = readTextFile(*dir_ / "page.html");
    EXPECT_THAT(html, Not(HasSubstr("http://")));
    EXPECT_THAT(html, Not(HasSubstr("https://")));
    EXPECT_THAT(html, Not(HasSubstr("<script")));
    EXPECT_THAT(html, Not(HasSubstr("<a href=\"m")));
    for (const char* id :
         {"the-light-over-the-day", "baked-irradiance-top-down", "what-the-probes-add",
          "how-right-is-the-light", "bake-stages-and-memory"})
        EXPECT_THAT(html, HasSubstr(std::string("id=\"") + id + "\"")) << id;
    // Every <img> is an embedded PNG.
    size_t imgs = 0;
    for (size_t at = html.find("<img "); at != std::string::npos; at = html.find("<img ", at + 1)) {
        ++imgs;
        const std::string png = "<img src=\"data:image/png;base64,iVBORw0KG"; // the PNG magic
        EXPECT_EQ(html.compare(at, png.size(), png), 0) << html.substr(at, 60);
    }
    const nlohmann::json j = nlohmann::json::parse(readTextFile(*dir_ / "page.json"));
    EXPECT_EQ(j["embedded_images"].get<size_t>(), imgs);
    // The example bake has 3 baked hours: 3 x 4 irradiance maps, and 2 GI difference views.
    size_t maps = 0, diffs = 0;
    for (const auto& f : j["images"]) {
        maps += f.get<std::string>().rfind("maps/", 0) == 0;
        diffs += f.get<std::string>().rfind("gi-diff/", 0) == 0;
    }
    EXPECT_EQ(maps, 12u);
    EXPECT_EQ(diffs, 2u);
    EXPECT_EQ(imgs, 14u);
    // Each light chart marks the 3 baked hours (3 line charts of the day and two colour strips:
    // the main light's every quarter hour, the sky's every hour).
    size_t marks = 0;
    for (size_t at = html.find("<title>baked "); at != std::string::npos;
         at = html.find("<title>baked ", at + 1))
        ++marks;
    EXPECT_EQ(marks, 3u * 5u);
    // 4 probes x 3 hours x 4 basis directions against the reference; the 8-bit values of a good
    // bake are within a few per cent of it (64 samples: the reference itself is noisy).
    EXPECT_EQ(j["accuracy"]["values"].get<int>(), 48);
    EXPECT_LT(j["accuracy"]["median_abs_error"].get<double>(), 0.08);
    EXPECT_GT(j["accuracy"]["rays"].get<uint64_t>(), 0u);
    // Blended hours are named as such.
    EXPECT_THAT(html, HasSubstr("07:30 is blend 06:00 + 12:00 (25 %)"));
}

TEST_F(ReportCli, LoadsInABrowserCleanlyWithEveryLabelInsideItsChart) {
    ASSERT_EQ(result_->exitCode, 0) << result_->output;
    // The copy the check runs on: the page, eager images, the script at the end of the body.
    std::string html = readTextFile(*dir_ / "page.html");
    html = std::regex_replace(html, std::regex(" loading=\"lazy\""), "");
    const size_t end = html.rfind("</body>");
    ASSERT_NE(end, std::string::npos);
    html.insert(end, kCheckScript);
    const fs::path copy = *dir_ / "check" / "page.html";
    fs::create_directories(copy.parent_path());
    writeFileAtomic(copy, html);
    const CommandResult dom = chromium(
        "--window-size=1300,2000 --virtual-time-budget=10000 --dump-dom file://" + copy.string());
    ASSERT_EQ(dom.exitCode, 0) << dom.output.substr(0, 2000);
    EXPECT_THAT(consoleLines(dom.output), ::testing::IsEmpty());
    const size_t at = dom.output.find("<pre id=\"check-result\">");
    ASSERT_NE(at, std::string::npos) << "the check did not run: " << dom.output.substr(0, 2000);
    const size_t from = dom.output.find('>', at) + 1;
    std::string text = dom.output.substr(from, dom.output.find("</pre>", from) - from);
    text = std::regex_replace(text, std::regex("&quot;"), "\"");
    text = std::regex_replace(text, std::regex("&amp;"), "&");
    const nlohmann::json check = nlohmann::json::parse(text);
    EXPECT_EQ(check["images"].get<int>(), 14);
    EXPECT_GT(check["texts"].get<int>(), 100); // the charts' labels were found and measured
    EXPECT_THAT(check["problems"], ::testing::IsEmpty()) << check["problems"].dump(1);

    // The page itself (lazy images and all), as the artist opens it: a screenshot, no console
    // message.
    const fs::path shot = *dir_ / "check" / "screenshot.png";
    const CommandResult s = chromium("--window-size=1300,2400 --screenshot=" + shot.string() +
                                     " file://" + (*dir_ / "page.html").string());
    ASSERT_EQ(s.exitCode, 0) << s.output.substr(0, 2000);
    EXPECT_THAT(consoleLines(s.output), ::testing::IsEmpty());
    const Image8 img = readPng(shot);
    EXPECT_EQ(img.width, 1300u);
    // Not blank: the page's background, text, charts and pictures differ.
    double sum = 0.0, sum2 = 0.0;
    for (size_t i = 0; i < img.rgba.size(); i += 4) {
        sum += img.rgba[i];
        sum2 += double(img.rgba[i]) * img.rgba[i];
    }
    const double n = double(img.rgba.size() / 4), mean = sum / n;
    EXPECT_GT(sum2 / n - mean * mean, 100.0);
}

} // namespace
} // namespace meridian::test
