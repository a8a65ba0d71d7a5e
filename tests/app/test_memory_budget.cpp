// Bounded memory beyond the town's full bake (docs/renderer.md "Memory budget", docs/baker.md
// "Memory budget"): `render` and `view` refuse a froxel volume or a resolution over
// --memory-limit before they read the bake or open a window; `bake --update` is estimated
// before its world is loaded, and a glTF bake once its area is known, before any probe work.
// Each refusal exits 1 with one line that names the figures and writes nothing.
#include "support/cli.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>

namespace meridian::test {
namespace {

namespace fs = std::filesystem;

// Runs `args`; expects a refusal: exit 1, `lines` lines (the refusal last) holding each of
// `parts`, within `seconds`.
void expectRefused(const std::string& args, const std::vector<std::string>& parts,
                   double seconds = 2.0, size_t lines = 1) {
    const auto t0 = std::chrono::steady_clock::now();
    const CommandResult r = runMeridian(args);
    const double took =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.exitCode, 1) << args << "\n" << r.output;
    EXPECT_EQ(lineCount(r.output), lines) << args << "\n" << r.output;
    for (const std::string& p : parts)
        EXPECT_NE(r.output.find(p), std::string::npos) << "no '" << p << "' in\n" << r.output;
    EXPECT_LT(took, seconds) << args << ": the refusal came after work was done";
}

TEST(MemoryBudget, RenderRefusesFroxelsAndResolutionsOverTheBudget) {
    const fs::path dir = testOutDir("memory_budget_render");
    const std::string out = (dir / "f.png").string();
    // The bake does not exist: the refusal comes before it is opened. 512^3 froxels of 26
    // bytes (r16f density, three rgba16f volumes) are 3.25 GiB.
    const std::string base = "render --bake " + (dir / "none.mbake").string() + " --time 12 ";
    expectRefused(base + "--fog-froxels 512x512x512 --memory-limit 1G --out " + out,
                  {"render: refused", "3.25 GiB", "512x512x512 froxels 3.25 GiB", "--fog-froxels",
                   "over the memory limit 1.00 GiB"});
    // 8192 x 8192 pixels of ~150 bytes of targets each: over 8 GiB.
    expectRefused(base + "--resolution 8192x8192 --memory-limit 4G --out " + out,
                  {"render: refused", "8192x8192 pixels", "--resolution", "4.00 GiB"});
    expectRefused(base + "--shadow-map-size 8192 --memory-limit 512M --out " + out,
                  {"render: refused", "shadow maps 1.00 GiB", "--shadow-map-size 8192"});
    EXPECT_FALSE(fs::exists(out));
    // Under the limit the same options get as far as the missing bake.
    const CommandResult r =
        runMeridian(base + "--fog-froxels 512x512x512 --memory-limit 8G --out " + out);
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_NE(r.output.find("none.mbake"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("refused"), std::string::npos) << r.output;
}

TEST(MemoryBudget, ViewRefusesFroxelsAndResolutionsOverTheBudget) {
    const fs::path dir = testOutDir("memory_budget_view");
    // No display is needed: the refusal comes before the window opens.
    const std::string base = "view --bake " + (dir / "none.mbake").string() + " ";
    expectRefused(base + "--fog-froxels 512x512x512 --memory-limit 1G",
                  {"view: refused", "512x512x512 froxels 3.25 GiB", "1.00 GiB"});
    expectRefused(base + "--resolution 8192x8192 --memory-limit 4G",
                  {"view: refused", "8192x8192 pixels"});
    expectRefused(base + "--resize-at 3:8192x8192 --memory-limit 4G",
                  {"view (--resize-at 3): refused", "8192x8192 pixels"});
}

TEST(MemoryBudget, BakeUpdateAndGltfBakesAreEstimatedBeforeTheProbes) {
    const fs::path dir = testOutDir("memory_budget_bake");
    const std::string file = (dir / "b.mbake").string();
    CommandResult r = runMeridian("bake --scene town --size 80 --spacing 8 --face-resolution 4 "
                                  "--times 12 --threads 2 --out " +
                                  file);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const auto before = fs::last_write_time(file);
    const uintmax_t bytes = fs::file_size(file);
    expectRefused("bake --update " + file + " --region=-10,-10,10,10 --memory-limit 1M",
                  {"bake --update " + file + ": refused", "the file", "1.0 MiB"});
    EXPECT_EQ(fs::last_write_time(file), before);
    EXPECT_EQ(fs::file_size(file), bytes);
    r = runMeridian("bake --update " + file + " --region=-10,-10,10,10 --threads 2");
    EXPECT_EQ(r.exitCode, 0) << r.output;

    // The courtyard (39 KB of glTF) passes the estimate before loading (32.6 MiB) but not once
    // its area is known: 0.5 m columns need a capture batch of the full 256 MiB budget. The
    // world's line comes first (it was loaded), then the refusal, and no probe work.
    const std::string glb = (testDataDir() / "courtyard" / "courtyard.glb").string();
    const std::string out = (dir / "c.mbake").string();
    expectRefused("bake --scene " + glb + " --spacing 0.5 --memory-limit 100M --out " + out,
                  {"bake " + glb + ": refused", "capture batches 256.0 MiB", "100.0 MiB"}, 20.0, 2);
    EXPECT_FALSE(fs::exists(out));
}

} // namespace
} // namespace meridian::test
