// `meridian probe` as an artist uses it (issue 19): how far the returned probe is (a warning
// beyond two spacings, a failure with --strict), values de-normalized for a weather, and every
// probe dumped as CSV or JSON, as many rows as `info` counts. On the example bake
// (tests/data/example/, docs/bake-format.md), so no test bakes anything.
#include "core/file.h"
#include "core/sun.h"
#include "core/weather.h"
#include "probes/bakefile.h"
#include "probes/lights.h"
#include "render/frame_lighting.h"
#include "support/cli.h"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <sstream>

namespace meridian::test {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

std::string example() {
    return (testDataDir() / "example" / "example.mbake").string();
}

// The command's stdout alone: what a script that parses the dump reads.
CommandResult runQuiet(const std::string& args) {
    return runMeridian(args, false);
}

TEST(ProbeCli, FarPointWarnsAndStrictFails) {
    // The example town spans about -20..20 m: (500, 500) is ~650 m from any probe.
    CommandResult r = runMeridian("probe --bake " + example() + " --at 500,500,1");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_THAT(r.output, HasSubstr("more than two probe spacings (8 m)"));
    r = runMeridian("probe --bake " + example() + " --at 500,500,1 --strict");
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_THAT(r.output, HasSubstr("example.mbake: the nearest probe to (500, 500, 1)"));

    r = runQuiet("probe --bake " + example() + " --at 500,500,1 --json");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const nlohmann::json j = nlohmann::json::parse(r.output);
    const float dx = j["position"][0].get<float>() - 500.0f,
                dy = j["position"][1].get<float>() - 500.0f,
                dz = j["position"][2].get<float>() - 1.0f;
    EXPECT_NEAR(j["distance"].get<float>(), std::sqrt(dx * dx + dy * dy + dz * dz), 1e-3f);
    EXPECT_GT(j["distance"].get<float>(), 600.0f);
}

TEST(ProbeCli, NearPointIsQuietAndReportsItsDistance) {
    // A probe of the example bake: the point 1 m below it is well within two spacings.
    CommandResult all = runQuiet("probe --bake " + example() + " --all --format json");
    ASSERT_EQ(all.exitCode, 0) << all.output;
    const nlohmann::json p = nlohmann::json::parse(all.output)["probes"][5];
    const float x = p["position"][0], y = p["position"][1], z = p["position"][2];
    CommandResult r = runMeridian(
        fmt::format("probe --bake {} --at {},{},{} --strict --json", example(), x, y, z - 1.0f));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_THAT(r.output, Not(HasSubstr("warning")));
    const nlohmann::json j = nlohmann::json::parse(r.output);
    EXPECT_NEAR(j["distance"].get<float>(), 1.0f, 1e-4f);
    EXPECT_EQ(j["position"], p["position"]);
}

TEST(ProbeCli, WeatherDeNormalizesByTheMainLight) {
    const double hour = 10.5;
    CommandResult r = runQuiet(
        fmt::format("probe --bake {} --at 0,0,2 --time {} --normal 0,0,1 --weather overcast --json",
                    example(), hour));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const nlohmann::json j = nlohmann::json::parse(r.output);
    // docs/bake-format.md, "Evaluating a probe", step 6: the irradiance the renderer lights the
    // frame with and de-normalizes its probes by (Renderer::lightingFor: the bake's light through
    // render::frameLighting, the weather evaluated at the bake's place). Overcast is a
    // physically based preset: the sun through the atmosphere, dimmed by the cloud layer.
    const probes::Bake b = probes::readBake(example());
    const WeatherPreset overcast = loadWeather("overcast");
    const WeatherState w = evaluate(overcast, hour, b.location);
    ASSERT_TRUE(w.physicalSky);
    const MainLight ml = probes::lightAtHour(b.lights, b.settings.times, b.location, hour);
    const vec3 L = render::frameLighting(ml, hour, w).lightIrradiance;
    // The cloud layer's share, from the preset's own numbers: 1 - cover (1 - transmittance).
    const float clouds = 1.0f - w.clouds.cover * (1.0f - w.clouds.transmittance);
    ASSERT_LT(clouds, 1.0f);
    const vec3 clear = render::physicalMainLight(ml, w.atmosphere).irradiance;
    ASSERT_EQ(j["weather"]["name"], "overcast");
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(j["weather"]["light_irradiance"][c].get<float>(), L[c], 1e-5f);
        EXPECT_NEAR(j["weather"]["light_irradiance"][c].get<float>(), clear[c] * clouds, 1e-5f);
        for (int i = 0; i < 4; ++i)
            EXPECT_NEAR(j["weather"]["irradiance"][i][c].get<float>(),
                        j["irradiance"][i][c].get<float>() * L[c], 1e-6f);
        EXPECT_NEAR(j["weather"]["normal_irradiance"][c].get<float>(),
                    j["normal_irradiance"][c].get<float>() * L[c], 1e-6f);
    }
    EXPECT_GT(j["weather"]["irradiance"][0][0].get<float>(), 0.0f);
    // The sky set (SKYS) and its de-normalization by the weather's ambient cube, and the sum the
    // ambient light is (docs/renderer.md, "The sky in the probes"). The down direction's is the
    // up face's irradiance times the set (D(-Z) = C[+Z] / 1); every sum is sun bounce + sky.
    ASSERT_TRUE(j["sky"].is_array()) << r.output;
    const nlohmann::json& sw = j["weather"];
    ASSERT_TRUE(sw["sky"].is_array()) << r.output;
    for (int c = 0; c < 3; ++c) {
        EXPECT_GT(sw["ambient_cube"][4][c].get<float>(), 0.0f);
        EXPECT_NEAR(sw["sky"][3][c].get<float>(),
                    j["sky"][3][c].get<float>() * sw["ambient_cube"][4][c].get<float>(), 1e-5f);
        for (int i = 0; i < 4; ++i) {
            EXPECT_GE(j["sky"][i][c].get<float>(), 0.0f);
            EXPECT_LE(j["sky"][i][c].get<float>(), 4.0f);
            EXPECT_NEAR(sw["sun_bounce"][i][c].get<float>(), sw["irradiance"][i][c].get<float>(),
                        1e-6f);
            EXPECT_NEAR(sw["total"][i][c].get<float>(),
                        sw["sun_bounce"][i][c].get<float>() + sw["sky"][i][c].get<float>(), 1e-5f);
        }
    }
    EXPECT_GT(j["sky"][0][0].get<float>(), 0.05f) << "an up direction of a street probe sees sky";
}

// One CSV line split at commas (the dump quotes nothing: its cells are numbers and words).
std::vector<std::string> cells(const std::string& line) {
    std::vector<std::string> out;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) out.push_back(c);
    return out;
}

TEST(ProbeCli, AllDumpsEveryProbeAsInfoCountsThem) {
    CommandResult info = runQuiet("info " + example() + " --json");
    ASSERT_EQ(info.exitCode, 0) << info.output;
    const nlohmann::json ij = nlohmann::json::parse(info.output);
    const size_t count =
        ij["probes"]["baked"].get<size_t>() + ij["probes"]["replaced"].get<size_t>();
    ASSERT_GT(count, 0u);

    CommandResult csv =
        runQuiet("probe --bake " + example() + " --all --format csv --weather clear");
    ASSERT_EQ(csv.exitCode, 0) << csv.output;
    std::vector<std::string> lines;
    std::stringstream ss(csv.output);
    for (std::string l; std::getline(ss, l);) lines.push_back(l);
    ASSERT_EQ(lines.size(), count + 1); // the header and one row per probe
    const std::vector<std::string> head = cells(lines[0]);
    for (const std::string& l : lines) EXPECT_EQ(cells(l).size(), head.size()) << l;
    // 5 position/sector/index/column/state groups (3 + 2 + 2 + 2 + 1 columns), then 3 hours x 4
    // basis directions x RGB, normalized and for the weather.
    EXPECT_EQ(head.size(), 10u + 2u * 3u * 4u * 3u);
    EXPECT_EQ(head[0], "position.0");
    EXPECT_EQ(head[9], "state");
    EXPECT_EQ(head[10], "irradiance.6.0.0");

    // Every row holds what the file holds: the decoded texels of that probe at each baked hour.
    const probes::Bake b = probes::readBake(example());
    size_t replaced = 0;
    for (size_t row = 1; row < lines.size(); ++row) {
        const std::vector<std::string> c = cells(lines[row]);
        const int si = std::stoi(c[3]), sj = std::stoi(c[4]);
        const uint32_t u = uint32_t(std::stoi(c[5])), v = uint32_t(std::stoi(c[6]));
        const int s = b.findSector(ivec2(si, sj));
        ASSERT_GE(s, 0);
        const probes::ProbeInfo& pi = b.sectors[size_t(s)].probes[v * 16 + u];
        EXPECT_NEAR(std::stof(c[2]), pi.z, 1e-4f);
        EXPECT_EQ(c[9], pi.state == probes::ProbeState::Baked ? "baked" : "replaced");
        replaced += c[9] == "replaced";
        for (uint32_t t = 0; t < 3; ++t) {
            const probes::ProbeIrradiance e =
                probes::decodeProbe(b.sectors[size_t(s)], 16, u, v, t);
            for (int i = 0; i < 4; ++i)
                for (int k = 0; k < 3; ++k)
                    EXPECT_NEAR(std::stof(c[10 + t * 12 + i * 3 + k]), e.basis[i][k], 1e-6f);
        }
    }
    EXPECT_EQ(replaced, ij["probes"]["replaced"].get<size_t>());

    CommandResult json = runQuiet("probe --bake " + example() + " --all --format json");
    ASSERT_EQ(json.exitCode, 0) << json.output;
    const nlohmann::json j = nlohmann::json::parse(json.output);
    EXPECT_EQ(j["count"].get<size_t>(), count);
    EXPECT_EQ(j["probes"].size(), count);
    EXPECT_EQ(j["probes"][0]["irradiance"].size(), 3u);
}

TEST(ProbeCli, ModesThatDoNotMixAreUsageErrors) {
    EXPECT_EQ(runMeridian("probe --bake " + example() + " --all --at 0,0,0").exitCode, 2);
    EXPECT_EQ(runMeridian("probe --bake " + example()).exitCode, 2);
    EXPECT_EQ(runMeridian("probe --bake " + example() + " --at 0,0,0 --format csv").exitCode, 2);
    EXPECT_EQ(runMeridian("probe --bake " + example() + " --all --format xml").exitCode, 2);
    EXPECT_EQ(runMeridian("probe --bake " + example() + " --at 0,0,0 --weather sunny").exitCode, 1);
}

} // namespace
} // namespace meridian::test
