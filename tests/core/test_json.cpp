// The strict JSON front end (core/json.h) and the weather loader on hostile input: documents that
// used to crash it, dump themselves into the message, or pass values a float cannot hold.
#include "core/error.h"
#include "core/file.h"
#include "core/json.h"
#include "core/weather.h"
#include "support/cli.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <string>

namespace meridian {
namespace {

using nlohmann::json;

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    } catch (const std::exception& e) {
        return std::string("(not a meridian::Error) ") + e.what();
    }
    return "(no error)";
}

// A version-1 preset as text (the shipped presets are version 2, docs/sky.md), to mutate as a
// user editing a copy would.
std::string clearText() {
    return readTextFile(test::testDataDir() / "weather" / "clear_v1.json");
}

// The shipped clear preset (version 2: atmosphere and clouds, keyed by the sun's elevation).
std::string clearV2Text() {
    return readTextFile(dataPath("weather/clear.json"));
}

std::string weatherError(const std::string& text) {
    return errorOf([&] { parseWeather(text, "w.json"); });
}

// Replaces the first occurrence of `from` in clear.json.
std::string clearWith(const std::string& from, const std::string& to) {
    std::string t = clearText();
    const size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) t.replace(at, from.size(), to);
    return t;
}

TEST(StrictJson, DeepNestingIsRefusedWithAShortMessage) {
    // 100,000 levels crashed the loader (SIGSEGV) when the message dumped the value.
    const std::string deep = std::string(100000, '[') + std::string(100000, ']');
    const std::string m = weatherError(clearWith("\"version\": 1", "\"version\": " + deep));
    EXPECT_EQ(m.rfind("w.json: version", 0), 0u) << m.substr(0, 300);
    EXPECT_NE(m.find("nested deeper than 32 levels"), std::string::npos) << m.substr(0, 300);
    EXPECT_LT(m.size(), 200u);
    // At the limit it parses (and the weather loader then names the wrong type).
    const std::string ok = std::string(31, '[') + std::string(31, ']');
    EXPECT_NO_THROW(parseJsonStrict("{\"a\": " + ok + "}", "x.json"));
    EXPECT_THROW(parseJsonStrict("{\"a\": [" + ok + "]}", "x.json"), Error);
}

TEST(StrictJson, DuplicateKeysAreRejectedWithTheirPath) {
    std::string t = clearText();
    const size_t fog = t.find("\"fog\"");
    ASSERT_NE(fog, std::string::npos);
    t.insert(fog, "\"fog\": {}, ");
    EXPECT_EQ(weatherError(t).rfind("w.json: fog: duplicate key", 0), 0u) << weatherError(t);
    const std::string m =
        errorOf([] { parseJsonStrict(R"({"a": [1, {"b": 1, "c": 2, "b": 3}]})", "x.json"); });
    EXPECT_EQ(m, "x.json: a[1].b: duplicate key (each field may be given once)");
    // The same key in different objects is fine.
    EXPECT_NO_THROW(parseJsonStrict(R"({"a": {"b": 1}, "c": {"b": 2}})", "x.json"));
}

TEST(StrictJson, MessagesNeverQuoteTheDocument) {
    // An unterminated string: nlohmann's "last read" would be the rest of the file.
    const std::string big(200000, 'x');
    std::string m = errorOf([&] { parseJsonStrict("{\"a\": \"" + big, "x.json"); });
    EXPECT_EQ(m.rfind("x.json: invalid JSON: parse error", 0), 0u) << m.substr(0, 300);
    EXPECT_LT(m.size(), 400u) << m.substr(0, 300);
    // A huge unknown key is cut short too.
    m = weatherError(clearWith("\"version\": 1", "\"" + big + "\": 1, \"version\": 1"));
    EXPECT_NE(m.find("unknown field 'xxxx"), std::string::npos) << m.substr(0, 300);
    EXPECT_LT(m.size(), 400u);
    // A control byte in a key does not break the one-line message.
    EXPECT_EQ(quoteShort("a\nb"), "'a\\x0ab'");
    // A version that is not a number is named by its type, never dumped.
    m = weatherError(clearWith("\"version\": 1", "\"version\": {\"k\": \"" + big + "\"}"));
    EXPECT_EQ(m,
              "w.json: version: unsupported version an object (this build reads versions 1 and 2)");
}

TEST(StrictJson, NumbersAreCheckedAsTheFloatsTheyBecome) {
    // 1e300 is a finite double: it passed as [0, inf) and rendered a black frame.
    std::string m = weatherError(clearWith("[12, 3]", "[12, 1e300]"));
    EXPECT_EQ(
        m.rfind("w.json: main_light.intensity[6]: value 1e+300 outside [0, inf) (as a float)", 0),
        0u)
        << m;
    // 1e999 overflows the double: a raw nlohmann exception before.
    m = weatherError(clearWith("[12, 3]", "[12, 1e999]"));
    EXPECT_EQ(m, "w.json: main_light.intensity[6][1]: number '1e999' is out of range (not a "
                 "finite double)")
        << m;
    EXPECT_EQ(m.find("json.exception"), std::string::npos);
    float f = 0.0f;
    EXPECT_TRUE(toFiniteFloat(3.0e38, f));
    EXPECT_FALSE(toFiniteFloat(3.5e38, f));
    EXPECT_FALSE(toFiniteFloat(-1e300, f));
}

TEST(StrictJson, AMissingSkyBandIsNamed) {
    std::string t = clearText();
    const json j = json::parse(t);
    ASSERT_TRUE(j["sky"].contains("up"));
    json k = j;
    k["sky"].erase("up");
    EXPECT_EQ(weatherError(k.dump()).rfind("w.json: sky: missing field 'up'", 0), 0u)
        << weatherError(k.dump());
}

TEST(StrictJson, VersionTwoFieldsAreCheckedLikeTheOthers) {
    const json clear = json::parse(clearV2Text());
    ASSERT_EQ(clear["version"], 2);
    // A duplicate key inside the atmosphere is named with its path.
    std::string t = clearV2Text();
    const size_t at = t.find("\"turbidity\"");
    ASSERT_NE(at, std::string::npos);
    t.insert(at, "\"ozone\": 1, ");
    EXPECT_EQ(weatherError(t).rfind("w.json: atmosphere.ozone: duplicate key", 0), 0u)
        << weatherError(t);
    // Ranges, as floats, with the field's path.
    json j = clear;
    j["atmosphere"]["turbidity"] = 51;
    EXPECT_EQ(weatherError(j.dump()),
              "w.json: atmosphere.turbidity: value 51 outside [0, 50] (as a float)");
    j = clear;
    j["clouds"]["cover"] = json::array({json::array({-5, 0.5}), json::array({10, 1e300})});
    EXPECT_EQ(
        weatherError(j.dump()).rfind("w.json: clouds.cover[1]: value 1e+300 outside [0, 1]", 0), 0u)
        << weatherError(j.dump());
    // Elevation keys are degrees in [-90, 90], increasing; a version-1 field is unknown.
    j = clear;
    j["clouds"]["cover"] = json::array({json::array({-95, 0.5})});
    EXPECT_EQ(weatherError(j.dump()),
              "w.json: clouds.cover[0]: elevation -95 outside [-90, 90] degrees");
    j = clear;
    j["main_light"] = json::object();
    EXPECT_EQ(weatherError(j.dump()).rfind("w.json: unknown field 'main_light'", 0), 0u)
        << weatherError(j.dump());
}

TEST(StrictJson, FilesThatAreNotConfigFiles) {
    const auto dir = test::testOutDir("strict_json");
    // A folder named like a preset gave std::bad_alloc.
    std::filesystem::create_directories(dir / "x.json");
    std::string m = errorOf([&] { loadWeather((dir / "x.json").string()); });
    EXPECT_EQ(m, (dir / "x.json").string() + ": not a regular file");
    // Too big: refused by its size before it is read.
    writeFileAtomic(dir / "big.json", std::string((size_t(1) << 20) + 1, ' '));
    m = errorOf([&] { loadWeather((dir / "big.json").string()); });
    EXPECT_EQ(m, (dir / "big.json").string() + ": 1048577 bytes is over the 1048576 bytes a JSON "
                                               "file may have");
    m = errorOf([&] { loadWeather((dir / "none.json").string()); });
    EXPECT_EQ(m.rfind((dir / "none.json").string() + ": cannot open", 0), 0u) << m;
    // The shipped presets still load through the strict path.
    for (const std::string& name : weatherPresetNames()) EXPECT_NO_THROW(loadWeather(name));
}

} // namespace
} // namespace meridian
