// Golden images: small frames of the harbour town under two weathers at two hours, and the fog
// preset's morning mist, compared with tests/data/golden/*.png within a tolerance. On failure
// the actual image and a difference image (|actual - golden| x 8) are written to the test output
// folder. A golden changes only through the explicit update command: MERIDIAN_UPDATE_GOLDEN=1
// (see docs/renderer.md, "Golden images").
//
// The cases are five frames in a row on one renderer (each after the previous ones' SSAO and fog
// histories, as the goldens were made), so the test renders more than the 3 frames a frame test
// needs for synchronization validation to see cross-frame hazards.
//
// The probes are synthetic (a closed-form ground bounce per baked hour, below), so the images test
// the renderer alone and do not move when the baker changes.
#include "core/file.h"
#include "core/image.h"
#include "core/weather.h"
#include "render/frame.h"
#include "render/frame_lighting.h"
#include "render/probe_gi.h"
#include "scene/town.h"
#include "shaders/shared/basis.h"

#include "gfx/testing.h"
#include "support/cli.h"
#include "test_scenes.h"

#include <gtest/gtest.h>

#include <cstdlib>

using namespace meridian;
using namespace meridian::render;
using scene::generateTownWithInfo;
using scene::Town;
using scene::TownInfo;
using scene::TownParams;

namespace {

class Golden : public gfx::testing::GpuTest {};

struct Case {
    const char* name;
    const char* weather;
    double hour;
};

// Tolerance: rasterizers may differ at triangle edges and in the last bit of filtering, so a
// few pixels may differ a lot and the rest a little.
constexpr double kMaxMeanAbs = 1.5;      // mean |difference| over all channels, in 8-bit steps
constexpr double kMaxBadFraction = 0.01; // share of pixels with a channel off by more than 24

struct Comparison {
    double meanAbs = 0.0;
    double badFraction = 0.0;
    Image8 diff;
};

Comparison compare(const Image8& a, const Image8& b) {
    Comparison c;
    c.diff = makeImage8(a.width, a.height);
    size_t bad = 0;
    double sum = 0.0;
    for (uint32_t y = 0; y < a.height; ++y)
        for (uint32_t x = 0; x < a.width; ++x) {
            int worst = 0;
            for (int ch = 0; ch < 3; ++ch) {
                int d = std::abs(int(a.pixel(x, y)[ch]) - int(b.pixel(x, y)[ch]));
                sum += d;
                worst = std::max(worst, d);
                c.diff.pixel(x, y)[ch] = uint8_t(std::min(255, d * 8));
            }
            if (worst > 24) ++bad;
        }
    c.meanAbs = sum / (3.0 * a.width * a.height);
    c.badFraction = double(bad) / (double(a.width) * a.height);
    return c;
}

} // namespace

TEST_F(Golden, TownUnderTwoWeathers) {
    const Town town = generateTownWithInfo(TownParams{3, 96.0f});
    const World& world = town.world;
    const FlatScene flat = flatten(world);
    const TownInfo& info = town.info;

    const uint32_t n = 16;
    const probes::Bake b = test::townSyntheticBake(town);

    FrameSettings settings;
    settings.cascades.mapSize = 512;
    FrameRenderer renderer = test::frameRenderer(ctx(), world, flat, n, b.timeCount(), settings);
    Camera cam;
    cam.position = vec3(-18.0f, -30.0f, 16.0f);
    cam.target = vec3(0.0f, 0.0f, info.groundHeight(0.0f) + 2.0f);
    const SlotTags tags = test::residentWindow(renderer.atlas(), b, cam.position);

    const Case cases[] = {{"town_clear_10h", "clear", 10.0},
                          {"town_clear_17h30", "clear", 17.5},
                          {"town_overcast_10h", "overcast", 10.0},
                          {"town_overcast_17h30", "overcast", 17.5},
                          // Morning harbour mist with sun shafts (the volumetric fog).
                          {"town_fog_6h30", "fog", 6.5}};
    const bool update = std::getenv("MERIDIAN_UPDATE_GOLDEN") != nullptr &&
                        std::string(std::getenv("MERIDIAN_UPDATE_GOLDEN")) == "1";
    // $MERIDIAN_TEST_DATA (the shared test main sets it to the source tree's tests/data).
    const auto goldenDir = test::testDataDir() / "golden";
    const auto outDir = test::testOutDir("Golden.TownUnderTwoWeathers");
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        const WeatherState weather = evaluate(loadWeather(c.weather), c.hour, world.location);
        const FrameLighting lighting = frameLighting(world.location, c.hour, weather);
        const shared::ProbeGiConstants constants = makeProbeGiConstants(
            ProbeGiSettings{}, b.settings, b.grid, tags,
            probes::blendTimes(b.settings.times, c.hour), cam.position, lighting.lightIrradiance);
        renderer.render(cam, {160, 90}, lighting, constants);
        const Image8 actual = renderer.readFinal();
        const auto golden = goldenDir / (std::string(c.name) + ".png");
        if (update) {
            writePng(golden, actual);
            continue;
        }
        ASSERT_TRUE(std::filesystem::exists(golden))
            << golden << " is missing; create it with MERIDIAN_UPDATE_GOLDEN=1 (docs/renderer.md)";
        const Image8 expected = readPng(golden);
        ASSERT_EQ(expected.width, actual.width);
        ASSERT_EQ(expected.height, actual.height);
        const Comparison cmp = compare(actual, expected);
        const bool ok = cmp.meanAbs <= kMaxMeanAbs && cmp.badFraction <= kMaxBadFraction;
        if (!ok) {
            writePng(outDir / (std::string(c.name) + ".actual.png"), actual);
            writePng(outDir / (std::string(c.name) + ".diff.png"), cmp.diff);
        }
        EXPECT_TRUE(ok) << c.name << ": mean |diff| " << cmp.meanAbs << " (max " << kMaxMeanAbs
                        << "), pixels off by > 24: " << 100.0 * cmp.badFraction << "% (max "
                        << 100.0 * kMaxBadFraction << "%); actual and diff images in " << outDir;
    }
    // Writing the goldens compared nothing: report it as skipped, never as a pass.
    if (update)
        GTEST_SKIP() << "MERIDIAN_UPDATE_GOLDEN=1: wrote " << std::size(cases) << " goldens to "
                     << goldenDir << ", compared none";
}
