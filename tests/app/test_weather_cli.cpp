// `render` and `view` with a version-1 (clock-keyed) weather preset (docs/sun-and-weather.md,
// issue 17 item 2): used far from where such presets were tuned (Oslo on 21 December) they warn,
// naming the preset and the place; at the harbour in June, or with a version-2 preset, they do
// not. Tiny bakes and images: the warning is what is under test.
#include "support/cli.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdlib>

namespace meridian::test {
namespace {

namespace fs = std::filesystem;

constexpr const char* kTown =
    "bake --scene town --size 40 --seed 2 --spacing 8 --face-resolution 4 --times 12 "
    "--threads 2 --quiet";
constexpr const char* kWarning = "is a version-1 preset keyed by the clock hour";

std::string v1Preset() {
    return (testDataDir() / "weather" / "clear_v1.json").string();
}

CommandResult renderWith(const fs::path& bake, const std::string& weather, const fs::path& out) {
    return runMeridian(fmt::format("render --bake {} --time 8 --weather {} --resolution 32x18 "
                                   "--validation --out {}",
                                   bake.string(), weather, out.string()));
}

TEST(WeatherCli, RenderAndViewWarnWhenAClockKeyedPresetIsUsedFarFromItsTuning) {
    const fs::path dir = testOutDir("weather_cli");
    const fs::path oslo = dir / "oslo.mbake", harbour = dir / "harbour.mbake";
    CommandResult b = runMeridian(fmt::format(
        "{} --lat 59.91 --lon 10.75 --tz 1 --date 2026-12-21 --out {}", kTown, oslo.string()));
    ASSERT_EQ(b.exitCode, 0) << b.output;
    b = runMeridian(fmt::format("{} --out {}", kTown, harbour.string()));
    ASSERT_EQ(b.exitCode, 0) << b.output;

    // Oslo in December with the clock-keyed preset: one warning naming the preset and the place.
    const CommandResult far = renderWith(oslo, v1Preset(), dir / "far.png");
    ASSERT_EQ(far.exitCode, 0) << far.output;
    EXPECT_NE(far.output.find(kWarning), std::string::npos) << far.output;
    EXPECT_NE(far.output.find("clear_v1.json"), std::string::npos) << far.output;
    EXPECT_NE(far.output.find("latitude 59.9 on 2026-12-21"), std::string::npos) << far.output;
    // The same place with a version-2 preset, and the harbour with the version-1 one: silent.
    const CommandResult v2 = renderWith(oslo, "clear", dir / "v2.png");
    ASSERT_EQ(v2.exitCode, 0) << v2.output;
    EXPECT_EQ(v2.output.find(kWarning), std::string::npos) << v2.output;
    const CommandResult near = renderWith(harbour, v1Preset(), dir / "near.png");
    ASSERT_EQ(near.exitCode, 0) << near.output;
    EXPECT_EQ(near.output.find(kWarning), std::string::npos) << near.output;

    // The viewer says the same on its terminal (one frame under Xvfb, no panel).
    ASSERT_EQ(std::system("command -v xvfb-run >/dev/null 2>&1"), 0)
        << "xvfb-run is not installed (Debian: xvfb xauth; scripts/install-deps.sh)";
    const CommandResult view = runCommand(fmt::format(
        "xvfb-run -a {} view --bake {} --time 8 --weather {} --resolution 32x18 --frames 1 "
        "--no-ui --validation --screenshot {} 2>&1",
        meridianBin(), oslo.string(), v1Preset(), (dir / "view.png").string()));
    ASSERT_EQ(view.exitCode, 0) << view.output;
    EXPECT_NE(view.output.find(kWarning), std::string::npos) << view.output;
}

} // namespace
} // namespace meridian::test
