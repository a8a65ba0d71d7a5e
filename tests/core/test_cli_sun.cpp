// `meridian sun` as a user runs it: JSON output, the readable line, bad values.
#include "support/cli.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

namespace meridian {
namespace {

TEST(CliSun, JsonForTheSpaExample) {
    // The SPA paper's place and time, at sea level: the geometric zenith is 90 - 39.8720°
    // (the paper's e0 at 1830 m differs by the parallax of the height: < 1e-5°).
    test::CommandResult r = test::runMeridian(
        "sun --lat 39.742476 --lon -105.1786 --date 2003-10-17 --time 12:30:30 --tz -7 --json");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    nlohmann::json j = nlohmann::json::parse(r.output);
    EXPECT_NEAR(j.at("zenith_deg").get<double>(), 90.0 - 39.872046, 1e-4);
    EXPECT_NEAR(j.at("azimuth_deg").get<double>(), 194.34024, 1e-4);
    EXPECT_NEAR(j.at("elevation_deg").get<double>(), 39.872046, 1e-4);
    const auto& d = j.at("direction");
    ASSERT_EQ(d.size(), 3u);
    const double x = d[0], y = d[1], z = d[2];
    EXPECT_NEAR(x * x + y * y + z * z, 1.0, 1e-5);
    EXPECT_NEAR(std::asin(z) * 180.0 / M_PI, 39.872046, 1e-3);
    // Azimuth 194°: south and a little west.
    EXPECT_LT(y, 0.0);
    EXPECT_LT(x, 0.0);
}

TEST(CliSun, DefaultsAndReadableLine) {
    test::CommandResult r = test::runMeridian("sun");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("2026-06-21 12:00"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("elevation"), std::string::npos) << r.output;
    test::CommandResult night = test::runMeridian("sun --time 01:00");
    ASSERT_EQ(night.exitCode, 0) << night.output;
    EXPECT_NE(night.output.find("below the horizon"), std::string::npos) << night.output;
}

TEST(CliSun, BadValuesGiveOneLineAndExit2) {
    const char* bad[] = {
        "sun --lat 95",          "sun --lat -90.5",       "sun --lon 200",
        "sun --date 2023-02-29", "sun --date 2023-13-01", "sun --date yesterday",
        "sun --time 24:00:00",   "sun --time 12:61",      "sun --time noon",
        "sun --tz 30",           "sun --lat north",
    };
    for (const char* args : bad) {
        test::CommandResult r = test::runMeridian(args);
        EXPECT_EQ(r.exitCode, 2) << args << ": " << r.output;
        EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1)
            << args << ": " << r.output;
        EXPECT_EQ(r.output.rfind("meridian: error: ", 0), 0u) << args << ": " << r.output;
    }
}

} // namespace
} // namespace meridian
