// `meridian sky`: the sky map an outside renderer is lit by (docs/sky.md, "The sky for an outside
// renderer"). The map is integrated here, by the documented lat-long mapping, into the six faces
// of an ambient cube and compared with the cube the command prints, which the GPU sky pass
// computed from its own LUTs: two independent evaluations of the same atmosphere.
#include "core/image.h"
#include "support/cli.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>

namespace meridian::test {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string example() {
    return (testDataDir() / "example" / "example.mbake").string();
}

TEST(SkyCli, MapIntegratesToTheRenderersAmbientCube) {
    const fs::path out = testOutDir("sky_cli") / "sky.exr";
    const CommandResult r =
        runMeridian("sky --bake " + example() +
                        " --weather clear --time 9 --width 128 --json --out " + out.string(),
                    false);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const nlohmann::json j = nlohmann::json::parse(r.output);
    const ImageF map = readExr(out);
    ASSERT_EQ(map.width, 128u);
    ASSERT_EQ(map.height, 64u);
    const double kPiD = 3.14159265358979323846;
    const int W = int(map.width), H = int(map.height);
    const double normals[5][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
    double E[5][3] = {};
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const double phi = 2.0 * kPiD * (x + 0.5) / W;
            const double el = 0.5 * kPiD - kPiD * (y + 0.5) / H;
            const double d[3] = {std::cos(el) * std::cos(phi), std::cos(el) * std::sin(phi),
                                 std::sin(el)};
            const double omega = (2.0 * kPiD / W) * (kPiD / H) * std::cos(el);
            const float* px = &map.rgba[(size_t(y) * W + size_t(x)) * 4];
            if (y >= H / 2) {
                // Below the horizon the map is black (the world's ground is geometry).
                EXPECT_EQ(px[0] + px[1] + px[2], 0.0f) << "pixel " << x << ", " << y;
                continue;
            }
            for (int f = 0; f < 5; ++f) {
                const double c = normals[f][0] * d[0] + normals[f][1] * d[1] + normals[f][2] * d[2];
                if (c > 0.0)
                    for (int k = 0; k < 3; ++k) E[f][k] += px[k] * c * omega;
            }
        }
    for (int f = 0; f < 5; ++f)
        for (int k = 0; k < 3; ++k) {
            const double want = j["ambient_cube"][f][k].get<double>();
            ASSERT_GT(want, 0.0);
            // The LUT's error against the reference (tests/render/sky_test.cpp) plus the
            // 128 x 64 map's midpoint rule.
            EXPECT_NEAR(E[f][k], want, 0.02 * want) << "face " << f << " channel " << k;
        }
    // The sun is up at 9 h and the map is brighter towards it than away from it.
    const double sx = j["main_light"]["direction"][0].get<double>();
    EXPECT_GT(sx > 0.0 ? E[0][2] : E[1][2], sx > 0.0 ? E[1][2] : E[0][2]);
    EXPECT_TRUE(j["main_light"]["is_sun"].get<bool>());
}

TEST(SkyCli, RefusesAHandMadeWeatherAndBadWidths) {
    const fs::path dir = testOutDir("sky_cli");
    const std::string v1 = (testDataDir() / "weather" / "clear_v1.json").string();
    CommandResult r = runMeridian("sky --bake " + example() + " --weather " + v1 + " --out " +
                                  (dir / "v1.exr").string());
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_THAT(r.output, HasSubstr("version-1 preset"));
    EXPECT_FALSE(fs::exists(dir / "v1.exr"));
    r = runMeridian("sky --bake " + example() + " --weather clear --width 10 --out " +
                    (dir / "w.exr").string());
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_THAT(r.output, HasSubstr("--width"));
    r = runMeridian("sky --bake " + example() + " --weather clear --out " + dir.string());
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_THAT(r.output, HasSubstr("--out"));
}

} // namespace
} // namespace meridian::test
