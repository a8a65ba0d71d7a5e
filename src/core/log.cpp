#include "core/log.h"

#include <atomic>
#include <mutex>

namespace meridian {

namespace {
std::atomic<LogLevel> gLevel{LogLevel::Info};
std::mutex gMutex;
} // namespace

void setLogLevel(LogLevel level) { gLevel = level; }
LogLevel logLevel() { return gLevel; }

void logMessage(LogLevel level, std::string_view message) {
    if (level < gLevel) return;
    const char* prefix = "";
    switch (level) {
    case LogLevel::Debug: prefix = "debug: "; break;
    case LogLevel::Info: break;
    case LogLevel::Warn: prefix = "warning: "; break;
    case LogLevel::Error: prefix = "error: "; break;
    }
    std::lock_guard lock(gMutex);
    fmt::print(stderr, "meridian: {}{}\n", prefix, message);
}

} // namespace meridian
