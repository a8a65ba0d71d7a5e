// Shared main for every test executable: makes the output folder and runs GoogleTest.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

int main(int argc, char** argv) {
    if (const char* out = std::getenv("MERIDIAN_TEST_OUT")) {
        std::error_code ec;
        std::filesystem::create_directories(out, ec);
    }
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
