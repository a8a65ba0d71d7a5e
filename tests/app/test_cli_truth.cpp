// The command line tells the truth: --help's ranges are the enforced ones, every usage error
// (range, NaN, empty value, overflow) exits 2 with one line, and output targets are checked
// before any work starts.
#include "support/cli.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>

namespace meridian::test {
namespace {

namespace fs = std::filesystem;

// A usage error: exit 2, one line naming `option`, and fast (nothing was loaded or baked).
void expectUsage(const std::string& args, const std::string& option) {
    const auto t0 = std::chrono::steady_clock::now();
    const CommandResult r = runMeridian(args);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.exitCode, 2) << args << "\n" << r.output;
    EXPECT_EQ(lineCount(r.output), 1u) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(option), std::string::npos) << args << "\n" << r.output;
    EXPECT_LT(seconds, 5.0) << args << ": the error came after work was done";
}

TEST(CliTruth, NumbersThatAreNotNumbers) {
    const fs::path dir = testOutDir("cli_truth");
    const std::string out = (dir / "b.mbake").string();
    // "" became 0 (the equator); nan passed CLI11's Range (every comparison with NaN is false).
    expectUsage("bake --scene town --size 80 --lat \"\" --out " + out, "--lat");
    expectUsage("bake --scene town --size nan --out " + out, "--size");
    expectUsage("bake --scene town --size 80 --spacing inf --out " + out, "--spacing");
    expectUsage("bake --scene town --size 80 --ambient 1e999 --out " + out, "--ambient");
    expectUsage("probe --bake x.mbake --at 0,0,0 --time nan", "--time");
    expectUsage("render --bake x.mbake --time nan --out " + (dir / "f.png").string(), "--time");
    expectUsage("render --bake x.mbake --time 12 --camera nan,0,0:1,1,1 --out " +
                    (dir / "f.png").string(),
                "--camera");
    // 4294967297 wrapped to 1 through %u.
    expectUsage("render --bake x.mbake --time 12 --resolution 4294967297x1 --out " +
                    (dir / "f.png").string(),
                "--resolution");
    expectUsage("render --bake x.mbake --time 12 --resolution 64x-36 --out " +
                    (dir / "f.png").string(),
                "--resolution");
    expectUsage("render --bake x.mbake --time 12 --fog-froxels 4294967300x2x2 --out " +
                    (dir / "f.png").string(),
                "--fog-froxels");
    expectUsage("bake --scene town --size 80 --threads 4294967297 --out " + out, "--threads");
    EXPECT_FALSE(fs::exists(out));
}

TEST(CliTruth, HelpRangesAreTheEnforcedRanges) {
    const CommandResult help = runMeridian("bake --help");
    ASSERT_EQ(help.exitCode, 0) << help.output;
    // --size 20 was inside --help's [20 - 10000] but the town takes 40..5000.
    EXPECT_NE(help.output.find("[40 - 5000]"), std::string::npos) << help.output;
    const fs::path dir = testOutDir("cli_truth_help");
    const std::string out = (dir / "b.mbake").string();
    expectUsage("bake --scene town --size 39.9 --out " + out, "--size");
    expectUsage("bake --scene town --size 5001 --out " + out, "--size");
    // The ends of the range are accepted by the parser: 40 bakes (a tiny town).
    const CommandResult ok =
        runMeridian("bake --scene town --size 40 --spacing 8 --face-resolution 4 --times 12 "
                    "--threads 2 --out " +
                    out);
    EXPECT_EQ(ok.exitCode, 0) << ok.output;
}

TEST(CliTruth, OutputTargetsAreCheckedBeforeAnyWork) {
    const fs::path dir = testOutDir("cli_truth_out");
    const std::string bake = "bake --scene town --size 400 --threads 2 ";
    fs::create_directories(dir / "folder");
    std::ofstream(dir / "file") << "x";
    // A folder, a missing parent (was created silently), a file as parent, an unwritable folder.
    expectUsage(bake + "--out " + (dir / "folder").string(), "--out");
    expectUsage(bake + "--out " + (dir / "missing" / "b.mbake").string(), "--out");
    expectUsage(bake + "--out " + (dir / "file" / "b.mbake").string(), "--out");
    expectUsage(bake + "--out /proc/self/b.mbake", "--out");
    // --stats into a folder failed after the .mbake was written.
    expectUsage(bake + "--out " + (dir / "b.mbake").string() + " --stats " +
                    (dir / "folder").string(),
                "--stats");
    EXPECT_FALSE(fs::exists(dir / "b.mbake"));
    expectUsage("render --bake x.mbake --time 12 --out " + (dir / "folder").string(), "--out");
    expectUsage("render --bake x.mbake --time 12 --out " + (dir / "f.png").string() + " --layers " +
                    (dir / "file").string(),
                "--layers");
    expectUsage("render --bake x.mbake --time 12 --out " + (dir / "f.png").string() + " --layers " +
                    (dir / "missing" / "layers").string(),
                "--layers");
    expectUsage("render --bake x.mbake --time 12 --out " + (dir / "f.png").string() + " --stats " +
                    (dir / "missing" / "s.json").string(),
                "--stats");
    // No probe file was left behind by the checks.
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().filename().string().find(".meridian-write-test"), std::string::npos);
}

// Bounded memory (docs/baker.md "Memory budget"): the 5000 m town grew to 8.7 GB within a minute
// before it logged anything, and was never refused. Now the estimate refuses it at once.
TEST(CliTruth, ABakeOverTheMemoryBudgetIsRefusedUpFront) {
    const fs::path dir = testOutDir("cli_truth_memory");
    const std::string out = (dir / "b.mbake").string();
    const auto t0 = std::chrono::steady_clock::now();
    CommandResult r = runMeridian("bake --scene town --size 5000 --memory-limit 8G --out " + out);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_LT(seconds, 1.0) << r.output;
    EXPECT_NE(r.output.find("bake town 5000 m: refused: the estimated peak memory"),
              std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("over the memory limit 8.00 GiB"), std::string::npos) << r.output;
    EXPECT_EQ(lineCount(r.output), 1u) << r.output;
    EXPECT_FALSE(fs::exists(out));
    // A small town under a tiny limit is refused too; under a normal one it bakes.
    const std::string small =
        "bake --scene town --size 80 --spacing 8 --face-resolution 4 --times 12 --threads 2 ";
    r = runMeridian(small + "--memory-limit 1M --out " + out);
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_NE(r.output.find("over the memory limit 1.0 MiB"), std::string::npos) << r.output;
    r = runMeridian(small + "--memory-limit 2G --out " + out);
    EXPECT_EQ(r.exitCode, 0) << r.output;
    expectUsage(small + "--memory-limit 12X --out " + out, "--memory-limit");
    expectUsage(small + "--memory-limit -1G --out " + out, "--memory-limit");
}

} // namespace
} // namespace meridian::test
