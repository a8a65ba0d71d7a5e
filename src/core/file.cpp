#include "core/file.h"

#include "meridian/mbake.h"

#include "core/error.h"

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <unistd.h>

namespace meridian {

namespace fs = std::filesystem;

std::vector<uint8_t> readFile(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) fail("{}: cannot open: {}", path.string(), std::strerror(errno));
    in.seekg(0, std::ios::end);
    std::streamoff size = in.tellg();
    if (size < 0) fail("{}: cannot read (not a regular file?)", path.string());
    in.seekg(0);
    std::vector<uint8_t> bytes(static_cast<size_t>(size));
    if (size > 0 && !in.read(reinterpret_cast<char*>(bytes.data()), size))
        fail("{}: read error", path.string());
    return bytes;
}

std::string readTextFile(const fs::path& path) {
    std::vector<uint8_t> bytes = readFile(path);
    return std::string(bytes.begin(), bytes.end());
}

void ensureParentDir(const fs::path& path) {
    fs::path parent = path.parent_path();
    if (parent.empty()) return;
    std::error_code ec;
    fs::create_directories(parent, ec);
    if (ec) fail("{}: cannot create folder: {}", parent.string(), ec.message());
}

void writeFileAtomic(const fs::path& path, std::span<const uint8_t> bytes) {
    ensureParentDir(path);
    fs::path tmp = path;
    tmp += ".tmp." + std::to_string(::getpid());
    FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) fail("{}: cannot write: {}", path.string(), std::strerror(errno));
    bool ok = bytes.empty() || std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    ok = (std::fflush(f) == 0) && ok;
    ok = (::fsync(::fileno(f)) == 0) && ok;
    ok = (std::fclose(f) == 0) && ok;
    if (!ok) {
        int err = errno;
        std::remove(tmp.c_str());
        fail("{}: write failed: {}", path.string(), std::strerror(err));
    }
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) {
        std::remove(tmp.c_str());
        fail("{}: cannot rename temporary file into place: {}", path.string(), ec.message());
    }
}

void writeFileAtomic(const fs::path& path, const std::string& text) {
    writeFileAtomic(
        path, std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
}

fs::path dataPath(const std::string& relative) {
    std::vector<fs::path> roots;
    if (const char* env = std::getenv("MERIDIAN_DATA_DIR")) roots.emplace_back(env);
    std::error_code ec;
    fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        roots.push_back(exe.parent_path().parent_path() / "data"); // build tree
        roots.push_back(exe.parent_path().parent_path() / "share" / "meridian" / "data"); // install
    }
    roots.push_back(fs::path(MERIDIAN_SOURCE_DIR) / "data");
    for (const fs::path& root : roots) {
        fs::path candidate = root / relative;
        if (fs::exists(candidate, ec)) return candidate;
    }
    fail("data file '{}' not found (looked in $MERIDIAN_DATA_DIR, <bin>/../data, "
         "<bin>/../share/meridian/data and {}/data)",
         relative, MERIDIAN_SOURCE_DIR);
}

uint32_t crc32(std::span<const uint8_t> bytes, uint32_t crc) {
    // One CRC-32 for the program and the engine reader (include/meridian/mbake.h).
    return mbake::crc32(bytes.data(), bytes.size(), crc);
}

uint64_t fnv1a64(std::span<const uint8_t> bytes, uint64_t hash) {
    for (uint8_t b : bytes) {
        hash ^= b;
        hash *= 0x100000001b3ull;
    }
    return hash;
}

} // namespace meridian
