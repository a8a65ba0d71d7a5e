// Files: whole-file reads and atomic writes (temporary file in the same folder, then rename), so
// that no output is ever left half written.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace meridian {

// Reads a whole file; throws Error naming the path when it cannot.
std::vector<uint8_t> readFile(const std::filesystem::path& path);
std::string readTextFile(const std::filesystem::path& path);

// Writes bytes to `path` atomically: PATH.tmp.PID is written, flushed and renamed over PATH.
// On any failure the temporary is removed and Error names the path.
void writeFileAtomic(const std::filesystem::path& path, std::span<const uint8_t> bytes);
void writeFileAtomic(const std::filesystem::path& path, const std::string& text);

// Creates the parent folder of `path` if it does not exist.
void ensureParentDir(const std::filesystem::path& path);

// Finds a file shipped in data/ (weather presets, ...): $MERIDIAN_DATA_DIR, then
// <executable>/../data (build tree), <executable>/../share/meridian/data (installed tree), then the
// source tree. Throws Error when not found.
std::filesystem::path dataPath(const std::string& relative);

// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320), as zlib and PNG compute it.
uint32_t crc32(std::span<const uint8_t> bytes, uint32_t crc = 0);

// 64-bit FNV-1a, for content hashes (scene identity).
uint64_t fnv1a64(std::span<const uint8_t> bytes, uint64_t hash = 0xcbf29ce484222325ull);

} // namespace meridian
