// `meridian render` as a user runs it: a bake file alone rebuilds its world; outputs, layers and
// stats are written; a --scene that is not the bake's world and bad options are refused with one
// clear line and the right exit code, and no output is left behind.
#include "core/file.h"
#include "core/image.h"
#include "probes/bakefile.h"
#include "scene/town.h"

#include "support/cli.h"
#include "test_scenes.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace meridian;
namespace fs = std::filesystem;

namespace {

// One synthetic bake of the 96 m town (seed 3), written once per test binary run.
fs::path townBake() {
    static fs::path path = [] {
        const fs::path dir = test::testOutDir("CliRender.bake");
        const scene::Town town = scene::generateTownWithInfo(scene::TownParams{3, 96.0f});
        const fs::path p = dir / "town96.mbake";
        probes::writeBake(p, test::townSyntheticBake(town));
        return p;
    }();
    return path;
}

} // namespace

TEST(CliRender, WritesImageLayersAndStats) {
    const fs::path dir = test::testOutDir("CliRender.WritesImageLayersAndStats");
    const auto r = test::runMeridian(
        "render --bake " + townBake().string() +
        " --time 9.5 --weather overcast --resolution 128x72 --frames 3" + " --out " +
        (dir / "frame.png").string() + " --exr " + (dir / "frame.exr").string() + " --layers " +
        (dir / "layers").string() + " --stats " + (dir / "stats.json").string() + " --validation");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const Image8 png = readPng(dir / "frame.png");
    EXPECT_EQ(png.width, 128u);
    EXPECT_EQ(png.height, 72u);
    const ImageF exr = readExr(dir / "frame.exr");
    EXPECT_EQ(exr.width, 128u);
    for (const char* name : {"direct", "sky_worldao", "indirect", "combined", "combined_ssao",
                             "ssao", "ssr", "final", "albedo", "normal"}) {
        EXPECT_TRUE(fs::exists(dir / "layers" / (std::string(name) + ".png"))) << name;
        EXPECT_TRUE(fs::exists(dir / "layers" / (std::string(name) + ".exr"))) << name;
    }
    EXPECT_TRUE(fs::exists(dir / "layers" / "distance.exr"));
    const Image8 sheet = readPng(dir / "layers" / "sheet.png");
    EXPECT_GT(sheet.width, 4u * 128u / 2u);
    // combined_ssao = direct + SSAO x (sky + indirect) wherever there is geometry (distance > 0):
    // SSAO darkens the ambient terms only (compose's output read back against the layers).
    const ImageF direct = readExr(dir / "layers" / "direct.exr");
    const ImageF sky = readExr(dir / "layers" / "sky_worldao.exr");
    const ImageF indirect = readExr(dir / "layers" / "indirect.exr");
    const ImageF combined = readExr(dir / "layers" / "combined_ssao.exr");
    const ImageF ssao = readExr(dir / "layers" / "ssao.exr");
    int occluded = 0;
    const ImageF distance = readExr(dir / "layers" / "distance.exr");
    int geometry = 0;
    for (size_t i = 0; i < size_t(128) * 72; ++i) {
        if (distance.rgba[i * 4] <= 0.0f) continue;
        ++geometry;
        const float ao = ssao.rgba[i * 4];
        EXPECT_GE(ao, 0.0f);
        EXPECT_LE(ao, 1.0f);
        occluded += ao < 0.9f ? 1 : 0;
        for (int c = 0; c < 3; ++c) {
            const float sum =
                direct.rgba[i * 4 + c] + ao * (sky.rgba[i * 4 + c] + indirect.rgba[i * 4 + c]);
            EXPECT_NEAR(combined.rgba[i * 4 + c], sum, 2e-3f * std::max(1.0f, sum));
        }
    }
    EXPECT_GT(geometry, 128 * 72 / 2);
    EXPECT_GT(occluded, 0) << "the town has corners: SSAO must darken some pixels";

    const auto stats = nlohmann::json::parse(readTextFile(dir / "stats.json"));
    EXPECT_EQ(stats["resolution"]["width"], 128);
    EXPECT_FALSE(stats["device"].get<std::string>().empty());
    for (const char* pass : {"gbuffer", "shadows", "lighting", "ssao", "ssr", "compose", "tonemap"})
        EXPECT_GE(stats["gpu_ms"][pass].get<double>(), 0.0) << pass;
    EXPECT_GT(stats["sectors"]["resident"].get<int>(), 0);
    // Three frames of a still camera (frame tests render at least 3, so that cross-frame hazards
    // show under synchronization validation): the first streamed every resident sector in, the
    // last (the one reported) uploads none again.
    EXPECT_EQ(stats["frames"], 3);
    EXPECT_EQ(stats["sectors"]["uploaded"], 0);
    EXPECT_GE(stats["runtime_update_cpu_ms"].get<double>(), 0.0);
    // The sky's LUTs are amortized (docs/sky.md): the first frame computed them, the reported
    // third frame of a still sun did not, so it times no sky pass.
    for (const char* pass : {"sky transmittance", "sky multiscatter", "sky view", "sky ambient"})
        EXPECT_FALSE(stats["gpu_ms"].contains(pass)) << pass;
    EXPECT_EQ(stats["gpu_ms_sky"].get<double>(), 0.0);
    // The air beyond the fog's range (the aerial-perspective volume, docs/sky.md) depends on the
    // view: every frame times it, in its own scope and figure.
    EXPECT_GT(stats["gpu_ms"]["sky aerial"].get<double>(), 0.0);
    EXPECT_EQ(stats["gpu_ms_air"].get<double>(), stats["gpu_ms"]["sky aerial"].get<double>());
    // A single frame computes them and times each pass.
    const auto one = test::runMeridian("render --bake " + townBake().string() +
                                       " --time 9.5 --weather overcast --resolution 32x18 --out " +
                                       (dir / "one.png").string() + " --stats " +
                                       (dir / "one.json").string() + " --validation");
    ASSERT_EQ(one.exitCode, 0) << one.output;
    const auto first = nlohmann::json::parse(readTextFile(dir / "one.json"));
    for (const char* pass : {"sky transmittance", "sky multiscatter", "sky view", "sky ambient"})
        EXPECT_GT(first["gpu_ms"][pass].get<double>(), 0.0) << pass;
    EXPECT_GT(first["gpu_ms_sky"].get<double>(), 0.0);
    // 9.5 h lies between the baked 9 h (index 3) and 12 h (index 4).
    EXPECT_EQ(stats["time_blend"]["lo"], 3);
    EXPECT_EQ(stats["time_blend"]["hi"], 4);
}

TEST(CliRender, RefusesASceneThatIsNotTheBakesWorld) {
    const fs::path dir = test::testOutDir("CliRender.RefusesASceneThatIsNotTheBakesWorld");
    const auto r = test::runMeridian("render --bake " + townBake().string() +
                                     " --time 12 --scene town --size 120 --seed 3 --out " +
                                     (dir / "x.png").string());
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_NE(r.output.find("is not the world of this bake"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("size 96"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "x.png"));
    // The right world named explicitly is accepted.
    const auto ok = test::runMeridian("render --bake " + townBake().string() +
                                      " --time 12 --scene town --size 96 --seed 3 "
                                      "--resolution 32x18 --out " +
                                      (dir / "y.png").string());
    EXPECT_EQ(ok.exitCode, 0) << ok.output;
}

TEST(CliRender, BadInputGetsOneClearLine) {
    const fs::path dir = test::testOutDir("CliRender.BadInputGetsOneClearLine");
    const std::string out = " --out " + (dir / "x.png").string();
    auto r =
        test::runMeridian("render --bake " + (dir / "missing.mbake").string() + " --time 3" + out);
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_NE(r.output.find("missing.mbake"), std::string::npos) << r.output;
    r = test::runMeridian("render --bake " + townBake().string() + " --time 3 --resolution 12by7" +
                          out);
    EXPECT_EQ(r.exitCode, 2) << r.output;
    r = test::runMeridian("render --bake " + townBake().string() + " --time 25" + out);
    EXPECT_EQ(r.exitCode, 2) << r.output;
    r = test::runMeridian("render --bake " + townBake().string() + " --time 3 --camera 1,2,3" +
                          out);
    EXPECT_EQ(r.exitCode, 2) << r.output; // a malformed option is a usage error
    EXPECT_NE(r.output.find("X,Y,Z:TX,TY,TZ"), std::string::npos) << r.output;
    r = test::runMeridian("render --bake " + townBake().string() + " --time 3 --weather nosuch" +
                          out);
    EXPECT_EQ(r.exitCode, 1) << r.output;
    // A truncated bake file.
    const auto bytes = readFile(townBake());
    writeFileAtomic(dir / "cut.mbake", std::span(bytes.data(), bytes.size() / 2));
    r = test::runMeridian("render --bake " + (dir / "cut.mbake").string() + " --time 3" + out);
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_FALSE(fs::exists(dir / "x.png"));
}
