// `bake --light-dir` / `--light-from-file` (issue 14 item 5): an art-directed main light is baked
// with, stored in LITE as kind Other, and used by `probe` and `render` between the baked times;
// bad input is a usage error (exit 2) that writes nothing.
#include "core/file.h"
#include "probes/bakefile.h"
#include "support/cli.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

namespace meridian::test {
namespace {

namespace fs = std::filesystem;

constexpr const char* kTown =
    "bake --scene town --size 40 --seed 2 --spacing 4 --face-resolution 4 --threads 2 --quiet";

probes::Bake bakeTown(const fs::path& out, const std::string& extra) {
    auto r = runMeridian(fmt::format("{} {} --out {}", kTown, extra, out.string()));
    EXPECT_EQ(r.exitCode, 0) << r.output;
    return probes::readBake(out);
}

void expectNear(const nlohmann::json& a, vec3 b, float tol) {
    ASSERT_EQ(a.size(), 3u) << a.dump();
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(a[size_t(i)].get<float>(), b[i], tol) << a.dump();
}

// The sky model's own direction, given back as --light-dir, bakes the very same probes: the
// direction given is the one the bake lights with.
TEST(LightCli, TheSunsDirectionGivenBakesTheSameProbes) {
    const fs::path dir = testOutDir("light_cli");
    const probes::Bake sky = bakeTown(dir / "sky.mbake", "--times 12");
    ASSERT_EQ(sky.lights.size(), 1u);
    const vec3 d = sky.lights[0].direction;
    const probes::Bake given =
        bakeTown(dir / "given.mbake",
                 fmt::format("--times 12 --light-dir={:.9g},{:.9g},{:.9g}", d.x, d.y, d.z));
    ASSERT_EQ(given.sectors.size(), sky.sectors.size());
    ASSERT_FALSE(sky.sectors.empty());
    for (size_t i = 0; i < sky.sectors.size(); ++i)
        EXPECT_EQ(given.sectors[i].texture, sky.sectors[i].texture) << "sector " << i;
    // And another direction bakes other probes.
    const probes::Bake east = bakeTown(dir / "east.mbake", "--times 12 --light-dir=1,0,0.2");
    EXPECT_NE(east.sectors[0].texture, sky.sectors[0].texture);
}

// Directions pair with --times in the order given (the hours are then sorted), are stored
// normalized as kind Other, a light file says the same, and `probe` and `render` light with the
// normalized lerp of the two baked directions around the hour.
TEST(LightCli, StoredAsOtherAndUsedBetweenTheBakedTimes) {
    const fs::path dir = testOutDir("light_cli");
    const probes::Bake b =
        bakeTown(dir / "art.mbake", "--times 12,6 --light-dir=0,0,2 --light-dir=3,0,3");
    ASSERT_EQ(b.lights.size(), 2u);
    ASSERT_EQ(b.settings.times, (std::vector<float>{6.0f, 12.0f}));
    const float s = std::sqrt(0.5f);
    const vec3 at6(s, 0.0f, s), at12(0.0f, 0.0f, 1.0f);
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(b.lights[0].direction[i], at6[i], 1e-6f);
        EXPECT_NEAR(b.lights[1].direction[i], at12[i], 1e-6f);
    }
    for (const auto& l : b.lights) {
        EXPECT_EQ(l.kind, probes::LightKind::Other);
        EXPECT_EQ(l.intensityScale, 1.0f);
    }
    // The same light from a file (comments, blank lines, commas or spaces) gives the same bytes.
    writeFileAtomic(dir / "light.txt", "# hour  x y z\n\n12, 0, 0, 2\n6 3 0 3   # morning\n");
    auto r = runMeridian(fmt::format("{} --light-from-file {} --out {}", kTown,
                                     (dir / "light.txt").string(), (dir / "file.mbake").string()));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_EQ(readFile(dir / "file.mbake"), readFile(dir / "art.mbake"));
    // An update of the unchanged world relights with the file's directions: the same bytes.
    r = runMeridian(
        fmt::format("bake --update {} --region -20,-20,0,0 --out {} --threads 2 --quiet",
                    (dir / "art.mbake").string(), (dir / "upd.mbake").string()));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_EQ(readFile(dir / "upd.mbake"), readFile(dir / "art.mbake"));

    // 9 h is half-way: direction normalize((at6 + at12) / 2).
    const vec3 mid = glm::normalize(0.5f * (at6 + at12));
    // stdout alone: the point may be far from every probe, and that warning goes to stderr.
    r = runMeridian(
        fmt::format("probe --bake {} --at 0,0,1 --time 9 --json", (dir / "art.mbake").string()),
        false);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    expectNear(nlohmann::json::parse(r.output)["main_light"]["direction"], mid, 1e-5f);
    r = runMeridian(fmt::format("render --bake {} --time 9 --resolution 32x18 --out {} --stats {} "
                                "--validation",
                                (dir / "art.mbake").string(), (dir / "f.png").string(),
                                (dir / "f.json").string()));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const auto stats = nlohmann::json::parse(readTextFile(dir / "f.json"));
    expectNear(stats["main_light"]["direction"], mid, 1e-5f);
    // Full intensity: the weather's main light unscaled (kind Other has scale 1 at both times).
    EXPECT_GT(stats["main_light"]["irradiance"][0].get<float>(), 0.0f);
}

TEST(LightCli, BadLightsAreUsageErrorsAndWriteNothing) {
    const fs::path dir = testOutDir("light_cli_bad");
    const fs::path out = dir / "x.mbake";
    writeFileAtomic(dir / "zero.txt", "12 0 0 0\n");
    writeFileAtomic(dir / "short.txt", "12 0 0\n");
    writeFileAtomic(dir / "word.txt", "6 1 0 1\n12 0 up 1\n");
    writeFileAtomic(dir / "empty.txt", "# nothing\n");
    const std::string d = dir.string();
    const std::pair<std::string, std::string> cases[] = {
        {"--times 6,12 --light-dir=0,0,1", "1 light directions for 2 baked times"},
        {"--light-dir=0,0,1", "1 light directions for 8 baked times"},
        {"--times 12 --light-dir=0,0,0", "zero vector"},
        {"--times 12 --light-dir=nan,0,1", "not finite"},
        {"--times 12 --light-dir=inf,0,1", "not finite"},
        {"--times 12 --light-dir=1,2", "'1,2' is not X,Y,Z"},
        {"--light-from-file " + d + "/zero.txt", "zero vector"},
        {"--light-from-file " + d + "/short.txt", d + "/short.txt:1"},
        {"--light-from-file " + d + "/word.txt", d + "/word.txt:2: 'up' is not a number"},
        {"--light-from-file " + d + "/empty.txt", "holds no light"},
        {"--light-from-file " + d + "/none.txt", "cannot be read"},
        {"--times 12 --light-from-file " + d + "/zero.txt", "leave out --times"},
        {"--light-dir=0,0,1 --light-from-file " + d + "/zero.txt", "without --light-dir"},
    };
    for (const auto& [args, message] : cases) {
        auto r = runMeridian(fmt::format("{} {} --out {}", kTown, args, out.string()));
        EXPECT_EQ(r.exitCode, 2) << args << ": " << r.output;
        EXPECT_NE(r.output.find(message), std::string::npos) << args << ": " << r.output;
        EXPECT_FALSE(fs::exists(out)) << args;
    }
}

} // namespace
} // namespace meridian::test
