// Weather presets: curve evaluation and wrapping, the shipped presets, and malformed files.
#include "core/colour.h"
#include "core/error.h"
#include "core/file.h"
#include "core/sun.h"
#include "core/weather.h"
#include "support/cli.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <functional>

namespace meridian {
namespace {

using nlohmann::json;

TEST(Curve, PiecewiseLinearAndWrapsAtMidnight) {
    ScalarCurve c;
    c.keys = {{6.0, 1.0f}, {18.0, 3.0f}};
    EXPECT_FLOAT_EQ(c.evaluate(6.0), 1.0f);
    EXPECT_FLOAT_EQ(c.evaluate(12.0), 2.0f);
    EXPECT_FLOAT_EQ(c.evaluate(18.0), 3.0f);
    // 18 -> 30 (= 6 next day) goes from 3 back to 1.
    EXPECT_FLOAT_EQ(c.evaluate(21.0), 2.5f);
    EXPECT_FLOAT_EQ(c.evaluate(0.0), 2.0f);
    EXPECT_FLOAT_EQ(c.evaluate(3.0), 1.5f);
    EXPECT_FLOAT_EQ(c.evaluate(24.0), c.evaluate(0.0));
    EXPECT_FLOAT_EQ(c.evaluate(-3.0), c.evaluate(21.0));
    EXPECT_FLOAT_EQ(c.evaluate(27.0), c.evaluate(3.0));
    // Continuous across midnight.
    EXPECT_NEAR(c.evaluate(23.9999), c.evaluate(0.0), 1e-4f);

    ColourCurve k;
    k.keys = {{0.0, vec3(0.0f, 1.0f, 2.0f)}, {12.0, vec3(2.0f, 1.0f, 0.0f)}};
    EXPECT_EQ(k.evaluate(6.0), vec3(1.0f, 1.0f, 1.0f));
    EXPECT_EQ(k.evaluate(18.0), vec3(1.0f, 1.0f, 1.0f));

    ScalarCurve one;
    one.keys = {{5.0, 7.0f}};
    EXPECT_FLOAT_EQ(one.evaluate(17.0), 7.0f);
    EXPECT_FLOAT_EQ(ScalarCurve{}.evaluate(3.0), 0.0f);
}

TEST(AmbientCube, AxisNormalsGetTheirFace) {
    AmbientCube cube;
    for (int f = 0; f < 6; ++f) cube.faces[f] = vec3(float(f + 1));
    EXPECT_EQ(cube.evaluate({1, 0, 0}), vec3(1.0f));
    EXPECT_EQ(cube.evaluate({-1, 0, 0}), vec3(2.0f));
    EXPECT_EQ(cube.evaluate({0, 1, 0}), vec3(3.0f));
    EXPECT_EQ(cube.evaluate({0, -1, 0}), vec3(4.0f));
    EXPECT_EQ(cube.evaluate({0, 0, 1}), vec3(5.0f));
    EXPECT_EQ(cube.evaluate({0, 0, -1}), vec3(6.0f));
    vec3 n = glm::normalize(vec3(1, 0, 1));
    EXPECT_NEAR(cube.evaluate(n).x, 0.5f * 1.0f + 0.5f * 5.0f, 1e-6f);
}

TEST(Weather, EveryShippedPresetLoadsAndIsSane) {
    std::vector<std::string> names = weatherPresetNames();
    EXPECT_EQ(names, (std::vector<std::string>{"clear", "fog", "overcast", "rain"}));
    for (const std::string& name : names) {
        WeatherPreset p = loadWeather(name);
        EXPECT_EQ(p.name, name);
        EXPECT_FALSE(p.description.empty());
        // Every shipped preset follows the sun (version 2): light and sky from the atmosphere.
        EXPECT_EQ(p.version, 2) << name;
        for (double e = -90.0; e <= 90.0; e += 2.5) {
            WeatherState s = evaluate(p, 12.0, e);
            EXPECT_TRUE(s.physicalSky);
            for (int c = 0; c < 3; ++c) {
                EXPECT_GE(s.fog.scattering[c], 0.0f);
                EXPECT_GE(s.fog.absorption[c], 0.0f);
                EXPECT_GE(s.atmosphere.groundAlbedo[c], 0.0f);
                EXPECT_LE(s.atmosphere.groundAlbedo[c], 1.0f);
            }
            EXPECT_GT(s.fog.anisotropy, -1.0f);
            EXPECT_LT(s.fog.anisotropy, 1.0f);
            EXPECT_GE(s.rain, 0.0f);
            EXPECT_LE(s.wetness, 1.0f);
            EXPECT_GE(s.clouds.cover, 0.0f);
            EXPECT_LE(s.clouds.cover, 1.0f);
            EXPECT_GE(s.atmosphere.turbidity, 0.0f);
        }
        // Night needs more exposure than noon; the curves do not depend on the clock.
        EXPECT_GT(evaluate(p, 0.0, -20.0).exposureEv, evaluate(p, 0.0, 70.0).exposureEv) << name;
        EXPECT_EQ(evaluate(p, 3.0, 30.0).exposureEv, evaluate(p, 15.0, 30.0).exposureEv) << name;
    }
}

TEST(Weather, PresetsLookLikeTheirNames) {
    WeatherState clear = evaluate(loadWeather("clear"), 12.0, 70.0);
    WeatherState overcast = evaluate(loadWeather("overcast"), 12.0, 70.0);
    WeatherState rain = evaluate(loadWeather("rain"), 12.0, 70.0);
    WeatherPreset fogPreset = loadWeather("fog");

    // Clear: no cloud, the paper's Earth. Overcast: most of the sky cloud, hazier. Rain: full
    // cover, less direct light through it, rain 0.8, fully wet, homogeneous fog.
    EXPECT_EQ(clear.clouds.cover, 0.0f);
    EXPECT_FLOAT_EQ(clear.atmosphere.turbidity, 1.0f);
    EXPECT_EQ(clear.rain, 0.0f);
    EXPECT_GT(overcast.clouds.cover, 0.8f);
    EXPECT_GT(overcast.atmosphere.turbidity, clear.atmosphere.turbidity);
    EXPECT_FLOAT_EQ(rain.clouds.cover, 1.0f);
    EXPECT_LT(rain.clouds.transmittance, overcast.clouds.transmittance);
    EXPECT_FLOAT_EQ(rain.rain, 0.8f);
    EXPECT_FLOAT_EQ(rain.wetness, 1.0f);
    EXPECT_FLOAT_EQ(rain.fog.heightFalloff, 0.0f);
    // Fog: dense low fog while the sun is low that thins when it is high; forward scattering.
    WeatherState low = evaluate(fogPreset, 7.0, 3.0), high = evaluate(fogPreset, 13.0, 60.0);
    EXPECT_GT(low.fog.extinction().y, 10.0f * high.fog.extinction().y);
    EXPECT_GT(low.fog.extinction().y, 0.02f);                 // visibility 3.9 / σ < 200 m
    EXPECT_GT(low.fog.heightFalloff, high.fog.heightFalloff); // low-lying
    EXPECT_GT(low.fog.anisotropy, 0.5f);
    // Density form: σs + σa is the grey density, σs / σt = albedo * colour.
    const float density = fogPreset.fogDensity.evaluate(3.0);
    EXPECT_NEAR(low.fog.extinction().x, density, 1e-6f);
    EXPECT_NEAR(low.fog.scattering.y / density,
                fogPreset.fogAlbedo.evaluate(3.0) * fogPreset.fogColour.evaluate(3.0).y, 1e-5f);
}

// Version 1 (clock-keyed, hand-made light and sky) still loads; it is flagged far from where it
// was tuned.
TEST(Weather, VersionOnePresetsStillLoadAndWarnFarFromTheirPlace) {
    const std::string path = (test::testDataDir() / "weather" / "clear_v1.json").string();
    WeatherPreset p = loadWeather(path);
    EXPECT_EQ(p.version, 1);
    WeatherState noon = evaluate(p, 12.0, -30.0); // the elevation does not enter version 1
    EXPECT_FALSE(noon.physicalSky);
    EXPECT_NEAR(noon.mainLightIntensity, 3.0f, 0.01f);
    EXPECT_GT(noon.sky.faces[kPosZ].z, 1.5f * noon.sky.faces[kPosZ].x);
    EXPECT_EQ(clockKeyedWarning(p, GeoLocation{}), "");
    GeoLocation oslo{.latitudeDeg = 59.91,
                     .longitudeDeg = 10.75,
                     .year = 2026,
                     .month = 12,
                     .day = 21,
                     .timezoneHours = 1.0};
    const std::string w = clockKeyedWarning(p, oslo);
    EXPECT_NE(w.find("clock"), std::string::npos) << w;
    EXPECT_NE(w.find("59.9"), std::string::npos) << w;
    EXPECT_EQ(clockKeyedWarning(loadWeather("clear"), oslo), "");
}

TEST(Curve, ElevationKeysClampInsteadOfWrapping) {
    ScalarCurve c;
    c.wraps = false;
    c.keys = {{-6.0, 4.0f}, {10.0, 0.0f}};
    EXPECT_FLOAT_EQ(c.evaluate(-90.0), 4.0f);
    EXPECT_FLOAT_EQ(c.evaluate(2.0), 2.0f);
    EXPECT_FLOAT_EQ(c.evaluate(80.0), 0.0f);
}

TEST(Weather, MixBlendsEveryValue) {
    const std::string v1 = (test::testDataDir() / "weather" / "clear_v1.json").string();
    WeatherState a = evaluate(loadWeather(v1), 9.0), b = evaluate(loadWeather("rain"), 9.0);
    WeatherState m = mix(a, b, 0.25f);
    EXPECT_NEAR(m.mainLightIntensity, 0.75f * a.mainLightIntensity + 0.25f * b.mainLightIntensity,
                1e-5f);
    EXPECT_NEAR(m.rain, 0.2f, 1e-6f);
    EXPECT_NEAR(m.sky.faces[kPosZ].z, 0.75f * a.sky.faces[kPosZ].z + 0.25f * b.sky.faces[kPosZ].z,
                1e-5f);
    EXPECT_EQ(mix(a, b, 0.0f).mainLightColour, a.mainLightColour);
    EXPECT_FLOAT_EQ(a.exposureMultiplier(), std::exp2(a.exposureEv));
}

// A small valid preset; the malformed cases below each break one thing in it.
json validPreset() {
    return json::parse(R"({
      "version": 1, "name": "test",
      "main_light": {"colour": [[0, [1, 1, 1]], [12, [1, 0.9, 0.8]]],
                     "intensity": [[0, 0.05], [6, 1], [12, 3]]},
      "sky": {"up": [0.3, 0.4, 0.7], "horizon": [0.3, 0.3, 0.4], "ground": [0.1, 0.1, 0.1]},
      "fog": {"density": 0.01, "colour": [1, 1, 1], "albedo": 0.9, "height_falloff": 0.02,
              "anisotropy": 0.5},
      "rain": {"intensity": 0, "wetness": 0},
      "exposure_ev": 0
    })");
}

std::string parseError(const std::string& text, const std::string& source = "fog.json") {
    try {
        parseWeather(text, source);
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

std::string mutatedError(const std::function<void(json&)>& mutate) {
    json j = validPreset();
    mutate(j);
    return parseError(j.dump());
}

TEST(Weather, ValidTestPresetParses) {
    WeatherPreset p = parseWeather(validPreset().dump(), "test.json");
    EXPECT_FLOAT_EQ(p.mainLightIntensity.evaluate(3.0), 0.525f);
    WeatherState s = evaluate(p, 0.0);
    EXPECT_EQ(s.sky.faces[kPosX], vec3(0.3f, 0.3f, 0.4f)); // horizon expands to the 4 sides
    EXPECT_EQ(s.sky.faces[kNegY], vec3(0.3f, 0.3f, 0.4f));
    EXPECT_EQ(s.sky.faces[kPosZ], vec3(0.3f, 0.4f, 0.7f));
    EXPECT_EQ(s.sky.faces[kNegZ], vec3(0.1f));

    // The six-face sky and the coefficient fog are accepted too.
    json j = validPreset();
    j["sky"] = json::parse(R"({"+x": [1, 0, 0], "-x": [0, 1, 0], "+y": [0, 0, 1], "-y": [1, 1, 0],
                              "+z": [[0, [1, 1, 1]], [12, [2, 2, 2]]], "-z": [0, 0, 0]})");
    j["fog"] = {{"scattering", {0.01, 0.02, 0.03}},
                {"absorption", {0.001, 0.001, 0.001}},
                {"height_falloff", 0},
                {"anisotropy", 0.1}};
    WeatherPreset q = parseWeather(j.dump(), "six.json");
    WeatherState t = evaluate(q, 6.0);
    EXPECT_EQ(t.sky.faces[kPosX], vec3(1, 0, 0));
    EXPECT_EQ(t.sky.faces[kPosZ], vec3(1.5f));
    EXPECT_NEAR(t.fog.scattering.z, 0.03f, 1e-7f);
    EXPECT_NEAR(t.fog.extinction().x, 0.011f, 1e-7f);
}

TEST(Weather, MalformedPresetsNameTheFileAndTheField) {
    struct Case {
        std::function<void(json&)> mutate;
        std::string expected;
    };
    const std::vector<Case> cases = {
        {[](json& j) { j["main_light"]["intensity"][2][0] = 25; },
         "fog.json: main_light.intensity[2]: hour 25 outside [0, 24)"},
        {[](json& j) { j["main_light"]["intensity"][1][0] = -1; },
         "fog.json: main_light.intensity[1]: hour -1 outside [0, 24)"},
        {[](json& j) { j["main_light"]["intensity"][2][0] = 6; },
         "fog.json: main_light.intensity[2]: hour 6 is not after the previous key's 6"},
        {[](json& j) { j["main_light"]["intensity"][0][1] = -0.5; },
         "fog.json: main_light.intensity[0]: value -0.5 outside [0, inf)"},
        {[](json& j) { j["main_light"].erase("intensity"); },
         "fog.json: main_light: missing field 'intensity'"},
        {[](json& j) { j.erase("fog"); }, "fog.json: missing field 'fog'"},
        {[](json& j) { j["main_light"]["intensity"] = "bright"; },
         "fog.json: main_light.intensity: expected a constant or a non-empty array"},
        {[](json& j) { j["main_light"]["intensity"] = json::array(); },
         "fog.json: main_light.intensity: expected a constant or a non-empty array of [hour, "
         "value] keys, got an empty array"},
        {[](json& j) { j["main_light"]["intensity"][1] = {6}; },
         "fog.json: main_light.intensity[1]: expected a key [hour, value]"},
        {[](json& j) { j["main_light"]["intensity"][1][0] = "six"; },
         "fog.json: main_light.intensity[1]: hour: expected a number, got a string"},
        {[](json& j) {
             j["main_light"]["colour"][1][1] = {1, 0.9};
         },
         "fog.json: main_light.colour[1]: expected a colour [r, g, b], got an array of 2"},
        {[](json& j) {
             j["sky"]["up"] = {0.3, -0.1, 0.2};
         },
         "fog.json: sky.up[1]: component -0.1 outside [0, inf)"},
        {[](json& j) {
             j["fog"]["colour"] = {1.2, 1, 1};
         },
         "fog.json: fog.colour[0]: component 1.2 outside [0, 1]"},
        {[](json& j) { j["fog"]["anisotropy"] = 1; },
         "fog.json: fog.anisotropy: value 1 outside (-1, 1)"},
        {[](json& j) { j["fog"]["densty"] = 0.1; }, "fog.json: fog: unknown field 'densty'"},
        {[](json& j) { j["rain"]["intensity"] = 1.5; },
         "fog.json: rain.intensity: value 1.5 outside [0, 1]"},
        {[](json& j) { j["rain"] = 0.5; }, "fog.json: rain: expected an object, got a number"},
        {[](json& j) { j["exposure_ev"] = true; },
         "fog.json: exposure_ev: expected a constant or a non-empty array"},
        {[](json& j) { j["version"] = 3; }, "fog.json: version: unsupported version 3"},
        {[](json& j) { j["name"] = 3; }, "fog.json: name: expected a non-empty string"},
        {[](json& j) { j["sky"].erase("ground"); }, "fog.json: sky: missing field 'ground'"},
        {[](json& j) {
             j["sky"] = {{"+x", {1, 1, 1}}};
         },
         "fog.json: sky: missing field '-x'"},
    };
    for (const Case& c : cases) {
        std::string message = mutatedError(c.mutate);
        EXPECT_EQ(message.rfind(c.expected, 0), 0u) << "got: " << message;
    }
    EXPECT_EQ(parseError("{\"version\": 1,").rfind("fog.json: invalid JSON: parse error", 0), 0u)
        << parseError("{\"version\": 1,");
    EXPECT_EQ(parseError("[1, 2]").rfind("fog.json: expected an object, got an array", 0), 0u)
        << parseError("[1, 2]");
}

TEST(Weather, LoadByPathAndUnknownNames) {
    auto dir = test::testOutDir("weather_load");
    json j = validPreset();
    j["main_light"]["intensity"][2][0] = 25;
    writeFileAtomic(dir / "fog.json", j.dump(2));
    try {
        loadWeather((dir / "fog.json").string());
        FAIL() << "expected an error";
    } catch (const Error& e) {
        std::string m = e.what();
        EXPECT_NE(m.find("fog.json: main_light.intensity[2]: hour 25 outside [0, 24)"),
                  std::string::npos)
            << m;
    }
    writeFileAtomic(dir / "mine.json", validPreset().dump());
    EXPECT_EQ(loadWeather((dir / "mine.json").string()).name, "test");
    EXPECT_THROW(loadWeather((dir / "missing.json").string()), Error);
    try {
        loadWeather("sunny");
        FAIL() << "expected an error";
    } catch (const Error& e) {
        std::string m = e.what();
        EXPECT_NE(m.find("no such preset"), std::string::npos) << m;
        EXPECT_NE(m.find("clear"), std::string::npos) << m; // lists what there is
    }
    EXPECT_THROW(loadWeather("../weather/clear"), Error);
}

} // namespace
} // namespace meridian
