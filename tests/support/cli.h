// Helpers for tests that run the `meridian` command line as a user would.
#pragma once

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <gtest/gtest.h>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace meridian::test {

struct CommandResult {
    int exitCode = -1;
    std::string output; // stdout and stderr together
};

// The built `meridian` binary (set by CTest), or "meridian" from PATH.
inline std::string meridianBin() {
    const char* bin = std::getenv("MERIDIAN_BIN");
    return bin ? bin : "meridian";
}

// A fresh folder under the test output folder, named for the test. CTest runs every test case in
// its own process, several at once, and a suite's SetUpTestSuite runs in each of them: the folder
// gets the running test's name (or the process id in suite set-up) so that one process never
// deletes another's files.
inline std::filesystem::path testOutDir(const std::string& name) {
    const char* root = std::getenv("MERIDIAN_TEST_OUT");
    std::string leaf;
    if (const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info())
        leaf = std::string(info->test_suite_name()) + "." + info->name();
    else
        leaf = "suite-" + std::to_string(::getpid());
    std::filesystem::path dir =
        std::filesystem::path(root ? root : "/tmp/meridian-test-out") / name / leaf;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

inline std::filesystem::path testDataDir() {
    const char* root = std::getenv("MERIDIAN_TEST_DATA");
    return root ? root : "tests/data";
}

// Runs a shell command line and captures its output and exit code (a signal: 128 + its number).
inline CommandResult runCommand(const std::string& cmd) {
    CommandResult result;
    FILE* pipe = popen(cmd.c_str(), "r");
    if (!pipe) return result;
    std::array<char, 4096> buf{};
    size_t n = 0;
    while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) result.output.append(buf.data(), n);
    int status = pclose(pipe);
    result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return result;
}

// Runs `meridian ARGS` through the shell and captures its output and exit code; `stderrToo` false
// keeps stdout alone (what a script parsing the command's JSON reads; warnings go to stderr).
inline CommandResult runMeridian(const std::string& args, bool stderrToo = true) {
    return runCommand(meridianBin() + " " + args + (stderrToo ? " 2>&1" : " 2>/dev/null"));
}

// Lines of a command's output (a last line without its newline counts).
inline size_t lineCount(const std::string& s) {
    size_t n = 0;
    for (char c : s) n += c == '\n';
    return n + (!s.empty() && s.back() != '\n');
}

} // namespace meridian::test
