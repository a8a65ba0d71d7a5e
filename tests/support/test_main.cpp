// Shared main for every test executable: sets the paths the tests use (unless the environment
// already gives them), makes the output folder and runs GoogleTest.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

int main(int argc, char** argv) {
    setenv("MERIDIAN_BIN", MERIDIAN_TEST_BIN, 0);
    setenv("MERIDIAN_TEST_DATA", MERIDIAN_TEST_DATA_DIR, 0);
    setenv("MERIDIAN_TEST_OUT", MERIDIAN_TEST_OUT_DIR, 0);
    std::error_code ec;
    std::filesystem::create_directories(std::getenv("MERIDIAN_TEST_OUT"), ec);
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
