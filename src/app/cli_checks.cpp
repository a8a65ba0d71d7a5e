#include "app/cli_checks.h"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

namespace meridian::app {

namespace fs = std::filesystem;

void hardenOptions(CLI::App& command) {
    for (CLI::Option* opt : command.get_options()) {
        if (opt->get_type_size() == 0) continue; // a flag: no value
        const bool isFloat = opt->get_type_name().rfind("FLOAT", 0) == 0;
        // An empty description keeps --help unchanged.
        opt->check(CLI::Validator(
            [isFloat](std::string& value) -> std::string {
                if (value.empty()) return "the value is empty";
                if (!isFloat) return "";
                errno = 0;
                char* end = nullptr;
                const double v = std::strtod(value.c_str(), &end);
                if (end != value.c_str() + value.size())
                    return fmt::format("'{}' is not a number", value);
                if (!std::isfinite(v) || errno == ERANGE)
                    return fmt::format("'{}' is not a finite number", value);
                return "";
            },
            "", "non-empty, finite"));
    }
}

namespace {

std::string parentOf(const fs::path& p) {
    const fs::path parent = p.parent_path();
    return parent.empty() ? std::string(".") : parent.string();
}

// Whether a new file can be created in `folder`: tried for real (access() says yes to root for a
// read-only mount or a folder like /proc).
bool canCreateIn(const std::string& folder) {
    std::string probe = folder + "/.meridian-write-test." + std::to_string(::getpid());
    const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
    if (fd < 0) return false;
    ::close(fd);
    ::unlink(probe.c_str());
    return true;
}

[[noreturn]] void bad(const std::string& option, const std::string& path, const std::string& what) {
    throw CLI::ValidationError(option, fmt::format("'{}': {}", path, what));
}

} // namespace

void checkOutputFile(const std::string& path, const std::string& option) {
    if (path.empty()) return;
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0) {
        if (S_ISDIR(st.st_mode)) bad(option, path, "is a folder, not a file");
        if (!S_ISREG(st.st_mode)) bad(option, path, "exists and is not a regular file");
    }
    const std::string parent = parentOf(path);
    if (::stat(parent.c_str(), &st) != 0)
        bad(option, path, fmt::format("the folder '{}' does not exist", parent));
    if (!S_ISDIR(st.st_mode)) bad(option, path, fmt::format("'{}' is not a folder", parent));
    if (!canCreateIn(parent))
        bad(option, path,
            fmt::format("cannot create a file in '{}': {}", parent, std::strerror(errno)));
}

void checkOutputFolder(const std::string& path, const std::string& option) {
    if (path.empty()) return;
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0) {
        if (!S_ISDIR(st.st_mode)) bad(option, path, "exists and is not a folder");
        if (!canCreateIn(path))
            bad(option, path, fmt::format("cannot create files in it: {}", std::strerror(errno)));
        return;
    }
    fs::path folder = fs::path(path).lexically_normal();
    if (!folder.has_filename()) folder = folder.parent_path(); // "layers/" is the folder layers
    const std::string parent = parentOf(folder);
    if (::stat(parent.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
        bad(option, path, fmt::format("the folder '{}' does not exist", parent));
    if (!canCreateIn(parent))
        bad(option, path,
            fmt::format("cannot create a folder in '{}': {}", parent, std::strerror(errno)));
}

namespace {

std::vector<uint32_t> parseSides(const std::string& text, const std::string& option, size_t count,
                                 uint32_t max, const char* shape) {
    std::vector<uint32_t> sides;
    size_t i = 0;
    while (true) {
        size_t start = i;
        uint64_t v = 0;
        while (i < text.size() && text[i] >= '0' && text[i] <= '9') {
            v = v * 10 + uint64_t(text[i] - '0');
            if (v > max) // stops the accumulation long before it can overflow
                throw CLI::ValidationError(option,
                                           fmt::format("'{}': each side must be 1..{}", text, max));
            ++i;
        }
        if (i == start) break;
        if (v < 1)
            throw CLI::ValidationError(option,
                                       fmt::format("'{}': each side must be 1..{}", text, max));
        sides.push_back(uint32_t(v));
        if (i < text.size() && (text[i] == 'x' || text[i] == 'X') && sides.size() < count) {
            ++i;
            continue;
        }
        break;
    }
    if (sides.size() != count || i != text.size())
        throw CLI::ValidationError(option, fmt::format("'{}' is not {}", text, shape));
    return sides;
}

} // namespace

std::pair<uint32_t, uint32_t> parseExtent2(const std::string& text, const std::string& option,
                                           uint32_t max) {
    const auto s = parseSides(text, option, 2, max, "WIDTHxHEIGHT");
    return {s[0], s[1]};
}

void parseExtent3(const std::string& text, const std::string& option, uint32_t max, uint32_t& x,
                  uint32_t& y, uint32_t& z) {
    const auto s = parseSides(text, option, 3, max, "WIDTHxHEIGHTxDEPTH");
    x = s[0];
    y = s[1];
    z = s[2];
}

double memoryLimitBytes(const std::string& text, const std::string& option) {
    if (text.empty()) {
        const double physical = double(::sysconf(_SC_PHYS_PAGES)) * double(::sysconf(_SC_PAGESIZE));
        return 0.5 * physical;
    }
    size_t used = 0;
    double v = 0.0;
    try {
        v = std::stod(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    double unit = 1.0;
    const std::string suffix = text.substr(used);
    if (suffix == "K" || suffix == "k")
        unit = 1024.0;
    else if (suffix == "M" || suffix == "m")
        unit = 1024.0 * 1024.0;
    else if (suffix == "G" || suffix == "g")
        unit = 1024.0 * 1024.0 * 1024.0;
    else if (!suffix.empty() || used == 0)
        throw CLI::ValidationError(
            option, fmt::format("'{}' is not BYTES, or a number with K, M or G", text));
    if (!std::isfinite(v) || !(v > 0.0))
        throw CLI::ValidationError(option, fmt::format("'{}' must be > 0", text));
    return v * unit;
}

} // namespace meridian::app
