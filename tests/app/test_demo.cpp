// `meridian demo` as a user runs it (--quick: a small town, a few hours, thumbnails): it writes a
// self-contained report whose every picture is embedded or present in the folder, reuses its
// cached bake on the next run (the file is not rewritten), rebakes a damaged cache instead of
// rendering from it, and refuses nonsense options with a usage error.
#include "core/file.h"
#include "core/image.h"
#include "support/cli.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

namespace meridian {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

std::vector<uint8_t> base64Decode(const std::string& text) {
    auto value = [](char c) -> int {
        if (c >= 'A' && c <= 'Z') return c - 'A';
        if (c >= 'a' && c <= 'z') return c - 'a' + 26;
        if (c >= '0' && c <= '9') return c - '0' + 52;
        if (c == '+') return 62;
        if (c == '/') return 63;
        return -1;
    };
    std::vector<uint8_t> out;
    uint32_t acc = 0;
    int bits = 0;
    for (char c : text) {
        if (c == '=') break;
        const int v = value(c);
        if (v < 0) ADD_FAILURE() << "base64: unexpected character '" << c << "'";
        acc = (acc << 6) | uint32_t(v);
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out.push_back(uint8_t(acc >> bits));
        }
    }
    return out;
}

bool isPng(const std::vector<uint8_t>& bytes) {
    static const uint8_t kMagic[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    return bytes.size() > 8 && std::equal(kMagic, kMagic + 8, bytes.begin());
}

// Every value of attribute `attr` ("src", "href") in the page, in order. A plain scan: std::regex
// recurses per character and overflows the stack on a data URI of a few hundred kilobytes.
std::vector<std::string> attributeValues(const std::string& html, const std::string& tag,
                                         const std::string& attr) {
    std::vector<std::string> out;
    const std::string open = "<" + tag + " ", key = attr + "=\"";
    for (size_t at = html.find(open); at != std::string::npos; at = html.find(open, at + 1)) {
        const size_t end = html.find('>', at);
        const size_t k = html.find(key, at);
        if (k == std::string::npos || k > end) continue;
        const size_t from = k + key.size();
        out.push_back(html.substr(from, html.find('"', from) - from));
    }
    return out;
}

nlohmann::json readJson(const fs::path& path) {
    return nlohmann::json::parse(readTextFile(path));
}

// Every <img> is a PNG data URI or a PNG in the folder, every link points into the folder, and
// nothing is fetched from elsewhere. Returns the number of <img> tags.
size_t checkReport(const fs::path& dir) {
    const std::string html = readTextFile(dir / "index.html");
    EXPECT_THAT(html, Not(HasSubstr("http://")));
    EXPECT_THAT(html, Not(HasSubstr("https://")));
    EXPECT_THAT(html, Not(HasSubstr("<script")));
    const std::vector<std::string> srcs = attributeValues(html, "img", "src");
    for (const std::string& src : srcs) {
        const std::string prefix = "data:image/png;base64,";
        if (src.rfind("data:", 0) == 0) {
            EXPECT_EQ(src.rfind(prefix, 0), 0u) << src.substr(0, 40);
            if (src.rfind(prefix, 0) != 0) continue;
            EXPECT_TRUE(isPng(base64Decode(src.substr(prefix.size())))) << "embedded image";
        } else {
            EXPECT_FALSE(src.empty());
            if (src.empty()) continue;
            EXPECT_NE(src[0], '/') << src << ": not relative to the report";
            EXPECT_TRUE(isPng(readFile(dir / src))) << src;
        }
    }
    for (const std::string& href : attributeValues(html, "a", "href")) {
        if (!href.empty() && href[0] == '#') { // a section of the page
            EXPECT_THAT(html, HasSubstr("id=\"" + href.substr(1) + "\"")) << href;
            continue;
        }
        EXPECT_TRUE(!href.empty() && href[0] != '/') << "'" << href << "'";
        EXPECT_TRUE(fs::is_regular_file(dir / href)) << href << " is linked but missing";
    }
    // The summary lists the same pictures, each written and each shown by the page.
    const nlohmann::json report = readJson(dir / "report.json");
    std::set<std::string> linked;
    for (const std::string& href : attributeValues(html, "a", "href"))
        if (href[0] != '#') linked.insert(href);
    EXPECT_EQ(report["images"].size(), srcs.size());
    for (const auto& image : report["images"]) {
        const std::string file = image.get<std::string>();
        EXPECT_TRUE(linked.count(file)) << file << " is listed but not shown";
        const Image8 img = readPng(dir / file);
        EXPECT_GT(img.width, 0u);
    }
    return srcs.size();
}

// Mean sRGB value of an image: a rendered frame of a lit town is neither black nor blown out.
double meanValue(const Image8& img) {
    double sum = 0;
    for (size_t i = 0; i < img.rgba.size(); i += 4)
        sum += img.rgba[i] + img.rgba[i + 1] + img.rgba[i + 2];
    return sum / (3.0 * double(img.width) * img.height);
}

double meanAbsDifference(const Image8& a, const Image8& b) {
    EXPECT_EQ(a.rgba.size(), b.rgba.size());
    double sum = 0;
    for (size_t i = 0; i < std::min(a.rgba.size(), b.rgba.size()); ++i)
        if (i % 4 != 3) sum += std::abs(int(a.rgba[i]) - int(b.rgba[i]));
    return sum / (3.0 * double(a.width) * a.height);
}

// One bounce against N (docs/demo.md): the pictures exist, the N-bounce ambient is brighter than
// the one-bounce ambient (the further bounces only add light) and never darker by more than the
// probes' 8-bit encoding noise, and the printed shares of the ambient add up.
void checkBouncePair(const fs::path& dir, const nlohmann::json& report, const std::string& log) {
    const nlohmann::json& b = report["bounces"];
    const uint32_t n = b["n"].get<uint32_t>();
    EXPECT_GE(n, 2u);
    ASSERT_EQ(b["views"].size(), 1u) << "the quick run has one GI view";
    const nlohmann::json& v = b["views"][0];
    EXPECT_TRUE(fs::is_regular_file(dir / v["one_bounce"].get<std::string>()));
    const Image8 one = readPng(dir / v["ambient_one_bounce"].get<std::string>());
    const Image8 multi = readPng(dir / v["ambient"].get<std::string>());
    ASSERT_EQ(one.width, multi.width);
    ASSERT_EQ(one.height, multi.height);
    size_t darker = 0, brighter = 0;
    int worstDarker = 0;
    for (size_t i = 0; i < one.rgba.size(); ++i) {
        if (i % 4 == 3) continue;
        const int d = int(multi.rgba[i]) - int(one.rgba[i]);
        worstDarker = std::max(worstDarker, -d);
        darker += d < -2;
        brighter += d > 2;
    }
    const size_t values = 3 * size_t(one.width) * one.height;
    // Both are tone mapped at the same exposure: the tone curve keeps the order of the radiances.
    EXPECT_GT(meanValue(multi), meanValue(one) + 2.0);
    EXPECT_GT(brighter, values / 4) << "the further bounces brighten the ambient on most pixels";
    EXPECT_LT(darker, values / 200) << "worst " << worstDarker << " / 255 darker";
    EXPECT_LE(worstDarker, 6);
    std::printf("one bounce against %u: ambient mean %.2f -> %.2f / 255, %.1f %% of the values "
                "brighter by > 2, %.2f %% darker by > 2, worst %d darker\n",
                n, meanValue(one), meanValue(multi), 100.0 * double(brighter) / double(values),
                100.0 * double(darker) / double(values), worstDarker);
    // The four shares of the N-bounce ambient add up; bounces 2..N carry a real part of it.
    const double sunOne = v["sun_bounce_1"], sunMore = v["sun_bounces_2_n"],
                 skyOne = v["sky_direct_1"], skyMore = v["sky_surfaces_2_n"];
    EXPECT_NEAR(sunOne + sunMore + skyOne + skyMore, 1.0, 1e-9);
    EXPECT_GT(sunMore, 0.02);
    EXPECT_GT(skyMore, 0.0);
    EXPECT_GT(sunOne, 0.0);
    EXPECT_GT(skyOne, 0.0);
    // The printed line: its four percentages add up to 100 within their rounding, and the share
    // of bounces 2..N is the sum of its two.
    const size_t at = log.find("bounce pair ");
    ASSERT_NE(at, std::string::npos) << log;
    const std::string line = log.substr(at, log.find('\n', at) - at);
    double p[5] = {};
    unsigned n1 = 0, n2 = 0, n3 = 0;
    ASSERT_EQ(std::sscanf(line.c_str() + line.find(": of") + 2,
                          "of the ambient light, sun bounce 1 %lf %%, sun bounces 2..%u %lf %%, "
                          "sky direct + 1 surface %lf %%, sky surfaces 2..%u %lf %%; bounces "
                          "2..%u carry %lf %%",
                          &p[0], &n1, &p[1], &p[2], &n2, &p[3], &n3, &p[4]),
              8)
        << line;
    EXPECT_EQ(n1, n);
    EXPECT_NEAR(p[0] + p[1] + p[2] + p[3], 100.0, 0.2) << line;
    EXPECT_NEAR(p[1] + p[3], p[4], 0.1) << line;
    EXPECT_NEAR(p[4], 100.0 * (sunMore + skyMore), 0.05) << line;
}

TEST(Demo, QuickRunWritesReportAndReusesItsBake) {
    const fs::path dir = test::testOutDir("demo_quick");
    const test::CommandResult first =
        test::runMeridian("demo --quick --validation --out " + dir.string());
    ASSERT_EQ(first.exitCode, 0) << first.output;
    EXPECT_THAT(first.output, HasSubstr("validation messages: 0"));
    EXPECT_THAT(first.output, HasSubstr("baking (no cached bake)"));
    ASSERT_TRUE(fs::is_regular_file(dir / "index.html"));
    ASSERT_TRUE(fs::is_regular_file(dir / "town.mbake"));
    // The one-bounce probes come from the same run: no second bake.
    ASSERT_TRUE(fs::is_regular_file(dir / "town-1bounce.mbake"));
    EXPECT_THAT(first.output, Not(HasSubstr("baking the one-bounce probes alone")));

    // Views (4 cameras x 3 hours x 2 weathers), the decomposition, GI pairs, the strip, the map,
    // the sky at two places, one bounce against N (3 pictures and a difference image).
    EXPECT_GE(checkReport(dir), 24u + 8u + 3u + 1u + 1u + 8u + 4u);
    const nlohmann::json report = readJson(dir / "report.json");
    checkBouncePair(dir, report, first.output);
    EXPECT_EQ(report["bake"]["one_bounce"]["reason"].get<std::string>(), "from the same run");
    EXPECT_FALSE(report["bake"]["reused"].get<bool>());
    EXPECT_EQ(report["bake"]["file_bytes"].get<uint64_t>(), fs::file_size(dir / "town.mbake"));
    // The placement counts add up: every grid probe is kept, trimmed or replaced.
    const nlohmann::json& pl = report["placement"];
    EXPECT_GT(pl["kept"].get<uint64_t>(), 0u);
    EXPECT_GT(pl["trimmed"].get<uint64_t>(), 0u);
    EXPECT_EQ(pl["kept"].get<uint64_t>() + pl["trimmed"].get<uint64_t>() +
                  pl["replaced"].get<uint64_t>(),
              pl["grid"].get<uint64_t>());
    // 25 slots of 48 x (8 + 1) 16 texels: 8 baked times and the sky sets (SKYS).
    EXPECT_EQ(report["memory"]["gpu_resident_sector_texture_bytes"].get<uint64_t>(),
              25u * 48u * 144u * 4u);

    const Image8 noon = readPng(dir / "views/street_clear_1200.png");
    EXPECT_EQ(noon.width, 160u);
    EXPECT_EQ(noon.height, 90u);
    const double noonMean = meanValue(noon);
    EXPECT_GT(noonMean, 20.0);
    EXPECT_LT(noonMean, 240.0);
    // Each view is its own frame: the hour and the weather change the picture (exposure follows
    // the weather's curve, so night is not simply darker; docs/sun-and-weather.md).
    EXPECT_GT(meanAbsDifference(noon, readPng(dir / "views/street_clear_1930.png")), 2.0);
    EXPECT_GT(meanAbsDifference(noon, readPng(dir / "views/street_overcast_1200.png")), 2.0);
    const Image8 strip = readPng(dir / "timelapse.png");
    EXPECT_EQ(strip.height, 72u);
    EXPECT_EQ(strip.width, 6u * 128u + 5u * 2u);
    // The sky at two places (docs/demo.md): 4 hours at the town's place and 4 in Oslo in
    // December, the latter from its own small bake; its winter noon is another picture.
    ASSERT_TRUE(fs::is_regular_file(dir / "north.mbake"));
    const Image8 homeNoon = readPng(dir / "sky/home_noon.png");
    const Image8 northNoon = readPng(dir / "sky/north_noon.png");
    EXPECT_EQ(northNoon.width, 160u);
    EXPECT_GT(meanAbsDifference(homeNoon, northNoon), 2.0);
    for (const char* f : {"sky/home_sunrise.png", "sky/home_sunset.png", "sky/home_night.png",
                          "sky/north_sunrise.png", "sky/north_sunset.png", "sky/north_night.png"})
        EXPECT_TRUE(fs::is_regular_file(dir / f)) << f;

    const auto mtime = fs::last_write_time(dir / "town.mbake");
    const auto mtimeOne = fs::last_write_time(dir / "town-1bounce.mbake");
    const test::CommandResult second = test::runMeridian("demo --quick --out " + dir.string());
    ASSERT_EQ(second.exitCode, 0) << second.output;
    EXPECT_THAT(second.output, HasSubstr("bake reused"));
    EXPECT_EQ(fs::last_write_time(dir / "town.mbake"), mtime) << "the cached bake was rewritten";
    EXPECT_EQ(fs::last_write_time(dir / "town-1bounce.mbake"), mtimeOne)
        << "the cached one-bounce bake was rewritten";
    const nlohmann::json again = readJson(dir / "report.json");
    EXPECT_TRUE(again["bake"]["reused"].get<bool>());
    EXPECT_EQ(again["bake"]["reason"].get<std::string>(), "reused");
    EXPECT_EQ(again["bake"]["one_bounce"]["reason"].get<std::string>(), "reused");
    // The stage times of the original bake survive the reuse (town.bake.json).
    EXPECT_EQ(again["bake"]["stats"]["seconds"], report["bake"]["stats"]["seconds"]);
    EXPECT_THAT(readTextFile(dir / "index.html"), HasSubstr("<b>reused</b>"));
    checkReport(dir);
}

TEST(Demo, DamagedCacheIsRebaked) {
    const fs::path dir = test::testOutDir("demo_damaged");
    const test::CommandResult first = test::runMeridian("demo --quick --out " + dir.string());
    ASSERT_EQ(first.exitCode, 0) << first.output;
    // Flip one byte near the end of the file: inside the last sector's data, so only its CRC
    // can tell.
    const fs::path file = dir / "town.mbake";
    std::vector<uint8_t> bytes = readFile(file);
    ASSERT_GT(bytes.size(), 100u);
    bytes[bytes.size() - 20] ^= 0x5a;
    writeFileAtomic(file, bytes);

    const test::CommandResult second = test::runMeridian("demo --quick --out " + dir.string());
    ASSERT_EQ(second.exitCode, 0) << second.output;
    EXPECT_THAT(second.output, HasSubstr("cached bake unreadable"));
    const nlohmann::json report = readJson(dir / "report.json");
    EXPECT_FALSE(report["bake"]["reused"].get<bool>());
    EXPECT_NE(readFile(file), bytes) << "the damaged file was not replaced";
}

TEST(Demo, NonsenseOptionsAreUsageErrors) {
    const fs::path dir = test::testOutDir("demo_usage");
    for (const char* args : {"--frobnicate", "--resolution 12xfoo", "--resolution 8x8",
                             "--resolution 640", "--quick extra-argument"}) {
        const test::CommandResult r =
            test::runMeridian(std::string("demo --out ") + dir.string() + " " + args);
        EXPECT_EQ(r.exitCode, 2) << args << "\n" << r.output;
        EXPECT_THAT(r.output, HasSubstr("error")) << args;
    }
    const test::CommandResult w =
        test::runMeridian("demo --quick --weather sunny-ish --out " + dir.string());
    EXPECT_EQ(w.exitCode, 1) << w.output;
    EXPECT_THAT(w.output, HasSubstr("sunny-ish"));
    EXPECT_FALSE(fs::exists(dir / "index.html")) << "a failed run wrote a report";
}

} // namespace
} // namespace meridian
