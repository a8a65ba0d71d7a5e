// Soak: no memory growth per frame. `render --frames N` and `view --frames N` (under Xvfb) with
// every pass on (SSAO, SSR, fog, rain: the rain preset) run 50 and 300 frames; the peak resident
// set of the 300-frame run must be within 5 MB of the 50-frame run's. Every frame kept ~2.8 MB
// (at 64x36) until exit while lavapipe compiled a new copy of each shader whose uniforms steer a
// branch (docs/gfx.md "lavapipe and uniform inlining"); the last of them, the rain streak
// geometry shader, made ~0.9 MB a frame (250 frames: ~220 MB over the 5 MB). The froxel volume
// and the shadow maps are small (16x9x16, 64 texels) so that 350 frames stay cheap on lavapipe:
// the passes, their pipelines and their per-frame descriptors are the same at any size.
//
// Not built under the sanitizers (MERIDIAN_SANITIZED, tests/CMakeLists.txt): there the peak
// resident set is ASan's quarantine of freed blocks and its shadow memory, not the program's; the
// release suite (`make test`) runs these, and LeakSanitizer covers leaks in the ASan suite.
#if !defined(MERIDIAN_SANITIZED)
#include "support/cli.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>

namespace meridian::test {
namespace {

namespace fs = std::filesystem;

constexpr long kAllowedGrowthKiB = 5 * 1024;
// Every pass on (the rain preset has fog and rain; SSAO and SSR are on by default), small volumes.
constexpr const char* kSmall = "--fog-froxels 16x9x16 --shadow-map-size 64";

// Runs `prefix meridian args` under /usr/bin/time and returns the peak RSS in KiB (-1 on error).
long peakRssKiB(const std::string& prefix, const std::string& args, const fs::path& log) {
    const std::string cmd =
        fmt::format("{}/usr/bin/time -f 'peak-rss-kib %M' -o {} {} {} > {} 2>&1", prefix,
                    (log.string() + ".rss"), meridianBin(), args, log.string());
    const int status = std::system(cmd.c_str());
    if (status != 0) {
        ADD_FAILURE() << cmd << " exited with " << status;
        return -1;
    }
    FILE* f = std::fopen((log.string() + ".rss").c_str(), "r");
    if (!f) {
        ADD_FAILURE() << "no /usr/bin/time output for " << cmd;
        return -1;
    }
    long kib = -1;
    if (std::fscanf(f, "peak-rss-kib %ld", &kib) != 1) kib = -1;
    std::fclose(f);
    EXPECT_GT(kib, 0) << cmd;
    return kib;
}

class Soak : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        dir_ = new fs::path(testOutDir("soak"));
        const CommandResult r = runMeridian(fmt::format(
            "bake --scene town --size 80 --seed 3 --spacing 4 --face-resolution 6 --threads 2 "
            "--out {}",
            (*dir_ / "t.mbake").string()));
        bakeExit_ = r.exitCode;
        bakeOutput_ = new std::string(r.output);
    }
    static void TearDownTestSuite() {
        delete dir_;
        delete bakeOutput_;
    }
    static fs::path* dir_;
    static int bakeExit_;
    static std::string* bakeOutput_;
};
fs::path* Soak::dir_ = nullptr;
int Soak::bakeExit_ = -1;
std::string* Soak::bakeOutput_ = nullptr;

TEST_F(Soak, RenderDoesNotGrowPerFrame) {
    ASSERT_EQ(bakeExit_, 0) << *bakeOutput_;
    auto args = [&](int frames) {
        return fmt::format("render --bake {} --time 17.5 --weather rain --resolution 64x36 {} "
                           "--frames {} --out {}",
                           (*dir_ / "t.mbake").string(), kSmall, frames,
                           (*dir_ / fmt::format("r{}.png", frames)).string());
    };
    const long at50 = peakRssKiB("", args(50), *dir_ / "render50.log");
    const long at300 = peakRssKiB("", args(300), *dir_ / "render300.log");
    ASSERT_GT(at50, 0);
    ASSERT_GT(at300, 0);
    std::cout << "render peak RSS: 50 frames " << at50 << " KiB, 300 frames " << at300 << " KiB\n";
    EXPECT_LE(at300 - at50, kAllowedGrowthKiB)
        << "render grew by " << (at300 - at50) << " KiB over 250 frames";
}

TEST_F(Soak, ViewerDoesNotGrowPerFrame) {
    ASSERT_EQ(bakeExit_, 0) << *bakeOutput_;
    ASSERT_EQ(std::system("command -v xvfb-run >/dev/null 2>&1"), 0)
        << "xvfb-run is not installed (Debian: xvfb xauth; scripts/install-deps.sh)";
    auto args = [&](int frames) {
        return fmt::format("view --bake {} --time 17.5 --weather rain --resolution 64x36 {} "
                           "--frames {}",
                           (*dir_ / "t.mbake").string(), kSmall, frames);
    };
    const long at50 = peakRssKiB("xvfb-run -a ", args(50), *dir_ / "view50.log");
    const long at300 = peakRssKiB("xvfb-run -a ", args(300), *dir_ / "view300.log");
    ASSERT_GT(at50, 0);
    ASSERT_GT(at300, 0);
    std::cout << "view peak RSS: 50 frames " << at50 << " KiB, 300 frames " << at300 << " KiB\n";
    EXPECT_LE(at300 - at50, kAllowedGrowthKiB)
        << "the viewer grew by " << (at300 - at50) << " KiB over 250 frames";
}

} // namespace
} // namespace meridian::test

#endif // !MERIDIAN_SANITIZED
