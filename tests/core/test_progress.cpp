// Progress: the counter under many threads, the plain-line cadence, the status text.
#include "core/progress.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <thread>
#include <vector>

namespace meridian {
namespace {

std::string readAll(FILE* f) {
    std::fflush(f);
    std::rewind(f);
    std::string text;
    char buf[512];
    size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
    return text;
}

int countLines(const std::string& s) {
    int n = 0;
    for (char c : s) n += c == '\n';
    return n;
}

TEST(Progress, CountsExactlyFromManyThreads) {
    FILE* f = std::tmpfile();
    ASSERT_NE(f, nullptr);
    {
        Progress progress("work", 40000, false, f, 0);
        std::vector<std::thread> threads;
        for (int t = 0; t < 4; ++t)
            threads.emplace_back([&] {
                for (int i = 0; i < 10000; ++i) progress.advance();
            });
        for (auto& t : threads) t.join();
        EXPECT_EQ(progress.done(), 40000u);
        progress.finish();
        progress.finish(); // idempotent
    }
    std::string text = readAll(f);
    std::fclose(f);
    // Plain mode: about one line per 10% (the final 100% line may coincide with a step) plus
    // the "done" line; never one line per advance.
    EXPECT_GE(countLines(text), 2);
    EXPECT_LE(countLines(text), 12);
    EXPECT_NE(text.find("work 40000/40000 done"), std::string::npos) << text;
    EXPECT_EQ(text.find('\r'), std::string::npos); // no terminal control in a log
}

TEST(Progress, QuietPrintsNothing) {
    FILE* f = std::tmpfile();
    ASSERT_NE(f, nullptr);
    {
        Progress progress("quiet", 10, true, f, 0);
        for (int i = 0; i < 10; ++i) progress.advance();
        EXPECT_EQ(progress.done(), 10u);
    }
    EXPECT_TRUE(readAll(f).empty());
    std::fclose(f);
}

TEST(Progress, TerminalStatusLineHasBarRateAndTimeLeft) {
    FILE* f = std::tmpfile();
    ASSERT_NE(f, nullptr);
    Progress progress("bake", 200, false, f, 1);
    std::string line = progress.statusLine(50, 10.0);
    // 50 of 200 in 10 s: 5/s, 150 left -> 30 s.
    EXPECT_NE(line.find("[#######"), std::string::npos) << line;
    EXPECT_NE(line.find("50/200 (25%)"), std::string::npos) << line;
    EXPECT_NE(line.find("5.0/s"), std::string::npos) << line;
    EXPECT_NE(line.find("30.0 s left"), std::string::npos) << line;
    progress.advance(200);
    progress.finish();
    std::string text = readAll(f);
    EXPECT_NE(text.find('\r'), std::string::npos);
    EXPECT_NE(text.find("bake 200/200 done"), std::string::npos) << text;
    std::fclose(f);
}

TEST(Progress, FormatDuration) {
    EXPECT_EQ(formatDuration(1.25), "1.2 s");
    EXPECT_EQ(formatDuration(185.0), "3 min 05 s");
    EXPECT_EQ(formatDuration(7380.0), "2 h 03 min");
    EXPECT_EQ(formatDuration(-1.0), "?");
}

} // namespace
} // namespace meridian
