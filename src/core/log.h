// Logging to stderr. Quiet mode silences info; warnings and errors always print.
#pragma once

#include <fmt/format.h>

#include <cstdio>
#include <string_view>

namespace meridian {

enum class LogLevel { Debug, Info, Warn, Error };

void setLogLevel(LogLevel level);
LogLevel logLevel();
void logMessage(LogLevel level, std::string_view message);

template <typename... Args>
void logInfo(fmt::format_string<Args...> format, Args&&... args) {
    if (logLevel() <= LogLevel::Info)
        logMessage(LogLevel::Info, fmt::format(format, std::forward<Args>(args)...));
}
template <typename... Args>
void logDebug(fmt::format_string<Args...> format, Args&&... args) {
    if (logLevel() <= LogLevel::Debug)
        logMessage(LogLevel::Debug, fmt::format(format, std::forward<Args>(args)...));
}
template <typename... Args>
void logWarn(fmt::format_string<Args...> format, Args&&... args) {
    logMessage(LogLevel::Warn, fmt::format(format, std::forward<Args>(args)...));
}

} // namespace meridian
