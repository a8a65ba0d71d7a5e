// Golden compatibility of the bake file (docs/bake-format.md, "The example bake"): the example in
// tests/data/example/ is re-made by the same command and must come out byte for byte, and the
// engine reader (include/meridian/mbake.h, without glm) must give the values the document lists.
// A code change that alters either without a new format version fails here.
#include "core/file.h"
#include "meridian/mbake.h"
#include "probes/bakefile.h"
#include "support/cli.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

namespace meridian {
namespace {

// The command that made tests/data/example/example.mbake (docs/bake-format.md lists it too). One
// height layer: the file has the bytes it had before height layers existed.
const char* kExampleArgs =
    "bake --scene town --size 40 --seed 2 --spacing 4 --times 6,12,18 --face-resolution 8 "
    "--threads 2 --quiet --layers 1";

std::filesystem::path examplePath() {
    return test::testDataDir() / "example" / "example.mbake";
}

TEST(ExampleBake, RebakingGivesTheSameBytes) {
    const auto dir = test::testOutDir("example_bake");
    const auto out = dir / "example.mbake";
    const test::CommandResult r =
        test::runMeridian(std::string(kExampleArgs) + " --out " + out.string());
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const char* update = std::getenv("MERIDIAN_UPDATE_GOLDEN");
    if (update && std::string(update) == "1") {
        std::filesystem::create_directories(examplePath().parent_path());
        std::filesystem::copy_file(out, examplePath(),
                                   std::filesystem::copy_options::overwrite_existing);
        GTEST_SKIP() << "update mode: wrote " << examplePath() << " (compares nothing)";
    }
    const std::vector<uint8_t> made = readFile(out), golden = readFile(examplePath());
    EXPECT_EQ(probes::kBakeVersion, 2u) << "a new format version needs a new example";
    ASSERT_EQ(made.size(), golden.size()) << "the example's size changed without a version change";
    size_t first = 0;
    while (first < made.size() && made[first] == golden[first]) ++first;
    EXPECT_EQ(first, made.size()) << "first differing byte at offset " << first
                                  << ": the bake changed without a format version change";
}

// The default height layers (bake::kDefaultLayers) keep the town's result: its streets have no
// second walkable level, so every sector's layer 0 is the example's, byte for byte, and LAYR
// holds no block (docs/baker.md, "Height layers").
TEST(ExampleBake, DefaultLayersKeepTheTownsProbes) {
    const auto dir = test::testOutDir("example_bake_layers");
    const auto out = dir / "layers.mbake";
    std::string args = kExampleArgs;
    args.resize(args.size() - std::string(" --layers 1").size());
    const test::CommandResult r = test::runMeridian(args + " --out " + out.string());
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const probes::Bake made = probes::readBake(out), golden = probes::readBake(examplePath());
    EXPECT_GT(made.settings.layers, 1u);
    EXPECT_EQ(golden.settings.layers, 1u);
    ASSERT_EQ(made.sectors.size(), golden.sectors.size());
    size_t layerProbes = 0;
    for (size_t i = 0; i < made.sectors.size(); ++i) {
        const probes::Sector &a = made.sectors[i], &b = golden.sectors[i];
        EXPECT_EQ(a.index, b.index);
        EXPECT_EQ(a.texture, b.texture);
        EXPECT_EQ(a.scales, b.scales);
        for (size_t p = 0; p < a.probes.size(); ++p) {
            EXPECT_EQ(a.probes[p].z, b.probes[p].z);
            EXPECT_EQ(a.probes[p].state, b.probes[p].state);
        }
        for (const probes::Sector& l : a.layers)
            for (const probes::ProbeInfo& p : l.probes)
                layerProbes += p.state != probes::ProbeState::Empty;
    }
    EXPECT_EQ(layerProbes, 0u) << "a second walkable level in the 40 m town";
    // Exit 2, nothing written, for K out of 1..8.
    for (const char* k : {"0", "9"}) {
        const auto bad = dir / (std::string("bad") + k + ".mbake");
        const test::CommandResult e =
            test::runMeridian(args + " --layers " + k + " --out " + bad.string(), true);
        EXPECT_EQ(e.exitCode, 2) << e.output;
        EXPECT_NE(e.output.find("--layers"), std::string::npos) << e.output;
        EXPECT_FALSE(std::filesystem::exists(bad));
    }
}

// The values docs/bake-format.md lists for the example (normalized irradiance for the normal at
// the point and hour): what an engine's reader must give.
struct Expected {
    float p[3], hour, n[3], e[3];
};
const Expected kExpected[] = {
    {{-5.2f, -9.1f, 1.7f}, 9.5f, {1.0f, 0.0f, 0.0f}, {0.0199676938f, 0.0233609173f, 0.0240189731f}},
    {{17.1f, 6.9f, 2.8f}, 14.0f, {0.0f, 1.0f, 0.0f}, {0.0959389731f, 0.0846498162f, 0.0754915923f}},
    {{-10.6f, 17.3f, 3.5f},
     17.25f,
     {0.0f, -1.0f, 0.0f},
     {0.0743148178f, 0.101663575f, 0.0835259408f}},
    {{18.0f, 6.0f, 2.5998497f},
     3.0f,
     {0.0f, 0.0f, -1.0f},
     {0.0884771049f, 0.0405240133f, 0.0238337461f}},
};

TEST(ExampleBake, EngineReaderGivesTheDocumentedValues) {
    const mbake::File file = mbake::File::open(examplePath().string());
    EXPECT_EQ(file.header().version, 2u);
    EXPECT_EQ(file.header().timeCount(), 3u);
    const mbake::Sampler sampler(file);
    for (const Expected& x : kExpected) {
        const mbake::Sample s = sampler.sample(x.p, x.hour, x.n);
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(s.normalized[c], x.e[c], 1e-6f)
                << "at (" << x.p[0] << ", " << x.p[1] << ", " << x.p[2] << ") hour " << x.hour;
    }
}

} // namespace
} // namespace meridian
