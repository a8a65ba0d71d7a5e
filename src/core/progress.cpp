#include "core/progress.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <unistd.h>

namespace meridian {

namespace {
constexpr int64_t kTerminalIntervalNs = 100'000'000;  // redraw at most 10 times a second
constexpr int64_t kPlainIntervalNs = 5'000'000'000ll; // a plain line at least every 5 s
constexpr int kBarWidth = 30;
} // namespace

std::string formatDuration(double seconds) {
    if (!std::isfinite(seconds) || seconds < 0.0) return "?";
    if (seconds < 60.0) return fmt::format("{:.1f} s", seconds);
    auto whole = static_cast<long long>(std::llround(seconds));
    if (whole < 3600) return fmt::format("{} min {:02} s", whole / 60, whole % 60);
    return fmt::format("{} h {:02} min", whole / 3600, (whole % 3600) / 60);
}

Progress::Progress(std::string label, uint64_t total, bool quiet, FILE* stream, int forceTerminal)
    : label_(std::move(label)), total_(total), quiet_(quiet || !stream), stream_(stream),
      terminal_(forceTerminal < 0 ? (stream && ::isatty(::fileno(stream)) != 0)
                                  : forceTerminal > 0),
      start_(Clock::now()) {
    nextPlainDone_ = total_ > 0 ? std::max<uint64_t>(1, total_ / 10) : UINT64_MAX;
    nextPrintNs_ = terminal_ ? 0 : kPlainIntervalNs;
}

Progress::~Progress() {
    finish();
}

double Progress::elapsedSeconds() const {
    return std::chrono::duration<double>(Clock::now() - start_).count();
}

std::string Progress::statusLine(uint64_t done, double elapsed) const {
    const double rate = elapsed > 0.0 ? double(done) / elapsed : 0.0;
    std::string line = fmt::format("{} ", label_);
    if (total_ > 0) {
        const double fraction = std::min(1.0, double(done) / double(total_));
        if (terminal_) {
            const int filled = static_cast<int>(fraction * kBarWidth);
            line += fmt::format("[{:#<{}}{:.<{}}] ", "", filled, "", kBarWidth - filled);
        }
        line += fmt::format("{}/{} ({:.0f}%)", done, total_, fraction * 100.0);
    } else {
        line += fmt::format("{}", done);
    }
    line += fmt::format(", {:.1f}/s", rate);
    if (total_ > 0 && done < total_ && rate > 0.0)
        line += fmt::format(", {} left", formatDuration(double(total_ - done) / rate));
    return line;
}

void Progress::advance(uint64_t n) {
    const uint64_t done = done_.fetch_add(n, std::memory_order_relaxed) + n;
    if (quiet_) return;
    const int64_t now =
        std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - start_).count();
    const bool dueByTime = now >= nextPrintNs_.load(std::memory_order_relaxed);
    // Both thresholds are read without the lock; print() checks them again under it.
    const bool dueByCount = !terminal_ && done >= nextPlainDone_.load(std::memory_order_relaxed);
    if (!dueByTime && !dueByCount) return;
    print(done, false);
}

void Progress::print(uint64_t done, bool final) {
    std::lock_guard lock(printMutex_);
    if (finished_) return;
    const double elapsed = elapsedSeconds();
    const int64_t nowNs = static_cast<int64_t>(elapsed * 1e9);
    if (!final) {
        // Another thread may have printed meanwhile; re-check under the lock.
        const bool dueByCount = !terminal_ && done >= nextPlainDone_.load();
        if (nowNs < nextPrintNs_.load(std::memory_order_relaxed) && !dueByCount) return;
        // A thread that read `done` earlier must not print an older count than the last line.
        done = std::max(done, done_.load(std::memory_order_relaxed));
    }
    nextPrintNs_ = nowNs + (terminal_ ? kTerminalIntervalNs : kPlainIntervalNs);
    if (!terminal_ && total_ > 0) {
        const uint64_t step = std::max<uint64_t>(1, total_ / 10);
        uint64_t next = nextPlainDone_.load();
        while (next <= done) next += step;
        nextPlainDone_ = next;
    }
    std::string line;
    if (final) {
        finished_ = true;
        const double rate = elapsed > 0.0 ? double(done) / elapsed : 0.0;
        line = total_ > 0 ? fmt::format("{} {}/{} done", label_, done, total_)
                          : fmt::format("{} {} done", label_, done);
        line += fmt::format(" in {} ({:.1f}/s)", formatDuration(elapsed), rate);
    } else {
        line = statusLine(done, elapsed);
    }
    if (terminal_) {
        // \r and "clear to end of line" redraw in place; the final line ends with a newline.
        fmt::print(stream_, "\r{}\x1b[K{}", line, final ? "\n" : "");
    } else {
        fmt::print(stream_, "{}\n", line);
    }
    std::fflush(stream_);
}

void Progress::finish() {
    if (quiet_) {
        std::lock_guard lock(printMutex_);
        finished_ = true;
        return;
    }
    print(done_.load(std::memory_order_relaxed), true);
}

} // namespace meridian
