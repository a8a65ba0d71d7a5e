// Progress of a long job on stderr. On a terminal: one line redrawn in place, with a bar,
// done/total, the rate per second and the estimated time left. Otherwise (a log file, CI): a plain
// line every 10% of the work or every 5 seconds, whichever comes first. Quiet prints nothing.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>

namespace meridian {

class Progress {
  public:
    // `total` units of work; 0 means unknown (no bar, no time left). `quiet` suppresses all
    // output (the counter still counts). The output goes to `stream` (stderr unless a test asks
    // otherwise); `forceTerminal` overrides the isatty() check (-1 detect, 0 plain, 1 terminal).
    Progress(std::string label, uint64_t total, bool quiet = false, FILE* stream = stderr,
             int forceTerminal = -1);
    ~Progress(); // finishes if finish() was not called
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    // Adds n done units. Thread-safe; the counting is lock-free and the printing is throttled
    // (at most every 100 ms on a terminal), so it is cheap to call per item from many threads.
    void advance(uint64_t n = 1);

    // Prints the final line (total, elapsed time, mean rate). Idempotent.
    void finish();

    uint64_t done() const { return done_.load(std::memory_order_relaxed); }
    uint64_t total() const { return total_; }
    double elapsedSeconds() const;

    // The text of one status line (without the terminal's carriage return), for tests.
    std::string statusLine(uint64_t done, double elapsedSeconds) const;

  private:
    void print(uint64_t done, bool final);

    using Clock = std::chrono::steady_clock;
    std::string label_;
    uint64_t total_;
    bool quiet_;
    FILE* stream_;
    bool terminal_;
    Clock::time_point start_;
    std::atomic<uint64_t> done_{0};
    std::atomic<int64_t> nextPrintNs_{0}; // earliest time (since start_) of the next print
    std::mutex printMutex_;
    std::atomic<uint64_t> nextPlainDone_{0}; // plain mode: print when done reaches this
    bool finished_ = false;
};

// "1.2 s", "3 min 05 s", "2 h 03 min": a duration as people read it.
std::string formatDuration(double seconds);

} // namespace meridian
