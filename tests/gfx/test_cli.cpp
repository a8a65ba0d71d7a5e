// `meridian gpu` and `meridian --version` name the device; a forced device that does not exist
// is one error line and exit code 1.
#include "support/cli.h"

#include <algorithm>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace meridian::gfx {
namespace {

using ::testing::HasSubstr;

TEST(GpuCommand, PrintsChosenDeviceAndList) {
    test::CommandResult r = test::runMeridian("gpu --validation");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_THAT(r.output, HasSubstr("device: "));
    EXPECT_THAT(r.output, HasSubstr("api version: 1."));
    EXPECT_THAT(r.output, HasSubstr("all devices ("));
    EXPECT_THAT(r.output, HasSubstr("validation messages: 0"));
    EXPECT_THAT(r.output, HasSubstr("* ")); // the chosen one is marked in the list
}

TEST(GpuCommand, UnknownForcedDeviceIsOneErrorLine) {
    setenv("MERIDIAN_DEVICE", "no-such-gpu-anywhere", 1);
    test::CommandResult r = test::runMeridian("gpu");
    unsetenv("MERIDIAN_DEVICE");
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_THAT(r.output, HasSubstr("meridian: error: gfx: no device name contains "
                                    "'no-such-gpu-anywhere'"));
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
}

TEST(GpuCommand, VersionNamesTheDevice) {
    test::CommandResult r = test::runMeridian("--version");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_THAT(r.output, HasSubstr("meridian "));
    EXPECT_THAT(r.output, HasSubstr("vulkan device: "));
}

} // namespace
} // namespace meridian::gfx
