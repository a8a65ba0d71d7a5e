// mbake.h — the reader of Meridian's .mbake bake files (format version 2), for engines.
//
// Header-only C++17, no dependencies beyond the standard library: no Embree, TBB, Vulkan, fmt, JSON
// or glm. It includes Meridian's shared formula headers (shaders/shared/*.h: the 8-bit encoding,
// the time blend, the basis and the probe-GI interpolation), which the renderer's GLSL shaders
// compile too, so an engine evaluates a probe with the very formulas the shaders run. Without glm
// those headers use the small vector types of shaders/shared/minivec.h.
//
// docs/bake-format.md documents every byte this file reads; this header is the one reader of the
// format: the `meridian` program reads bakes through it too (src/probes/bakefile.cpp).
//
// Use:
//   auto file = meridian::mbake::File::open("town.mbake");       // header + tables, validated
//   const meridian::mbake::Header& h = file.header();
//   meridian::mbake::SectorData s = file.readSector(0);         // one sector, CRC-checked
//   meridian::mbake::Sampler sampler(file);                     // keeps 16 sectors (LRU)
//   meridian::mbake::Sample e = sampler.sample({x, y, z}, 17.5f, {0, 0, 1});
//   // e.normalized: normalized irradiance for that normal; e.irradiance(light) de-normalizes it.
//
// Error contract: every function that reads or validates throws meridian::mbake::Error whose
// what() is "NAME: what is wrong" (NAME: the file's path, or the name given to openMemory); a
// reader never reads outside the file, allocates at most the limits below for the header, and
// never reads a sector it is not asked for.
#ifndef MERIDIAN_MBAKE_H
#define MERIDIAN_MBAKE_H

#ifndef MERIDIAN_MBAKE_WITH_GLM
#define MERIDIAN_SHARED_NO_GLM 1 // the shared headers use minivec.h (no glm)
#endif
#include "shaders/shared/probe_gi.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace meridian::mbake {

// ---- Constants (docs/bake-format.md, "Reader limits") ----

inline constexpr char kMagic[8] = {'M', 'R', 'D', 'N', 'B', 'A', 'K', 'E'};
inline constexpr uint32_t kVersion = 2;
inline constexpr size_t kFixedHeaderBytes = 32;
inline constexpr size_t kSectionEntryBytes = 32;
inline constexpr size_t kInfoFixedBytes = 148;
inline constexpr size_t kLightRecordBytes = 32;
inline constexpr size_t kSectorEntryBytes = 24;
inline constexpr size_t kProbeRecordBytes = 8;
inline constexpr size_t kGridHeaderBytes = 32;
inline constexpr uint32_t kMaxSections = 64;
inline constexpr uint32_t kMaxSectorProbes = 64;
inline constexpr uint32_t kMaxTimes = 24;
inline constexpr uint32_t kMaxStringBytes = 4096;
inline constexpr uint32_t kMaxSectorsPerSide = 65536;
inline constexpr uint64_t kMaxSectors = uint64_t(1) << 24;
inline constexpr uint32_t kMaxGridSide = 16384;
inline constexpr uint64_t kMaxGridTexels = uint64_t(1) << 26;
inline constexpr uint32_t kEncodingSquare = 1;     // the seed's E = 2 (q / 255)^2: no longer read
inline constexpr uint32_t kEncodingScaledCube = 2; // E = M (q / 255)^3, M per probe in PSCL
inline constexpr float kIrradianceMax = 2.0f;
inline constexpr float kSkyScaleMax = 4.0f;          // SKYS: the largest sky-set scale (encoding.h)
inline constexpr double kMaxAbsCoordinate = 1.0e7;   // metres: grid origins and map origins
inline constexpr uint32_t kDefaultCacheSectors = 16; // Sampler: decoded sectors kept (LRU)
inline constexpr uint32_t kMaxLayers = 8;            // probes per column (LAYR K)
inline constexpr size_t kLayerHeaderBytes = 16;      // LAYR: K, S_L, B, table CRC
inline constexpr size_t kLayerEntryBytes = 16;       // LAYR table: i, j, layers, first block

// Section tags: four ASCII characters, stored as the u32 whose little-endian bytes spell them.
constexpr uint32_t tag(const char (&s)[5]) {
    return uint32_t(uint8_t(s[0])) | uint32_t(uint8_t(s[1])) << 8 | uint32_t(uint8_t(s[2])) << 16 |
           uint32_t(uint8_t(s[3])) << 24;
}
inline constexpr uint32_t kTagInfo = tag("INFO");    // world, place and date, settings, grid
inline constexpr uint32_t kTagLights = tag("LITE");  // the main light of each baked time
inline constexpr uint32_t kTagSectors = tag("STAB"); // the sector table
inline constexpr uint32_t kTagData = tag("SDAT");    // the sector blocks
inline constexpr uint32_t kTagWorldAo = tag("WAOM"); // world-AO height maps (blurred, top)
inline constexpr uint32_t kTagRain = tag("RAIN");    // rain-occlusion height map
inline constexpr uint32_t kTagScales = tag("PSCL");  // per-probe encoding scales, per sector
inline constexpr uint32_t kTagLayers = tag("LAYR");  // height layers: further probes per column
inline constexpr uint32_t kTagSky = tag("SKYS");     // per-probe sky sets, per sector (optional)
inline constexpr uint32_t kSectionRequired = 1u;     // flag: a reader must understand it

inline std::string tagName(uint32_t t) {
    std::string s(4, ' ');
    for (int i = 0; i < 4; ++i) {
        char c = char((t >> (8 * i)) & 0xFF);
        s[size_t(i)] = (c >= 32 && c < 127) ? c : '?';
    }
    return s;
}

struct Error : std::runtime_error {
    using std::runtime_error::runtime_error;
};

namespace detail {

template <typename... Parts>
[[noreturn]] void fail(const std::string& name, const Parts&... parts) {
    std::string message = name + ": ";
    (message.append(parts), ...);
    throw Error(message);
}
inline std::string num(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.9g", v);
    return b;
}
inline std::string num(uint64_t v) {
    return std::to_string(v);
}
inline std::string num(int64_t v) {
    return std::to_string(v);
}
inline std::string num(uint32_t v) {
    return std::to_string(v);
}
inline std::string num(int v) {
    return std::to_string(v);
}

} // namespace detail

// The zlib / PNG CRC-32 (reflected polynomial 0xEDB88320, initial and final XOR 0xFFFFFFFF).
inline uint32_t crc32(const uint8_t* data, size_t size, uint32_t crc = 0) {
    static const std::array<uint32_t, 256> table = [] {
        std::array<uint32_t, 256> t{};
        for (uint32_t i = 0; i < 256; ++i) {
            uint32_t c = i;
            for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
            t[i] = c;
        }
        return t;
    }();
    crc = ~crc;
    for (size_t i = 0; i < size; ++i) crc = table[(crc ^ data[i]) & 0xFF] ^ (crc >> 8);
    return ~crc;
}

// ---- What a file holds ----

enum class Placement : uint32_t { Navmesh = 0, Grid = 1 };
enum class ProbeState : uint8_t { Empty = 0, Baked = 1, Replaced = 2 };
enum class LightKind : uint32_t { Sun = 0, Moon = 1, StandIn = 2, Other = 3 };

struct Settings {
    Placement placement = Placement::Navmesh;
    float spacing = 2.0f;
    uint32_t sectorProbes = 16; // N
    float probeHeight = 1.5f;
    uint32_t faceResolution = 32;
    float captureDistance = 56.0f; // < 1 % of the far field lost (docs/baker.md)
    float shadowTexel = 0.25f;
    float ambient = 0.0f;
    float irradianceMax = kIrradianceMax;
    uint32_t encodingCurve = kEncodingScaledCube;
    uint32_t bounces = 1;
    uint32_t basis = 0;       // 0 seed, 1 SH L1 (shaders/shared/basis.h kBasisSeed, kBasisSh1)
    std::vector<float> times; // T baked hours, sorted, distinct, in [0, 24)
    // K: probes per column at most, on different walkable levels (docs/bake-format.md, "LAYR";
    // stored in LAYR, which a bake with K = 1 does not have).
    uint32_t layers = 1;
};

struct World {
    std::string kind = "town"; // "town" or "gltf"
    std::string path;          // gltf: the file as given to `bake`
    uint32_t seed = 1;         // town
    float size = 200.0f;       // town: side in metres
    uint64_t contentHash = 0;
};

struct Location {
    double latitudeDeg = 0.0, longitudeDeg = 0.0, timezoneHours = 0.0;
    int32_t year = 2026, month = 6, day = 21;
};

struct Grid {
    float originX = 0.0f, originY = 0.0f; // world XY of the grid's south-west corner
    uint32_t sectorsX = 0, sectorsY = 0;
};

// The main light of one baked time (docs/bake-format.md, "LITE").
struct TimeLight {
    float hour = 0.0f;
    float direction[3] = {0.0f, 0.0f, 1.0f}; // unit, towards the light
    LightKind kind = LightKind::Sun;
    float intensityScale = 1.0f; // the renderer's de-normalization factor at this hour (0..1)
    float sunWeight = 1.0f;      // 1: sun .. 0: night light
};

struct Section {
    uint32_t tag = 0, flags = 0;
    uint64_t offset = 0, bytes = 0;
    uint32_t crc = 0;
};

struct SectorEntry {
    int32_t i = 0, j = 0;
    uint64_t offset = 0;
    uint32_t bytes = 0, crc = 0;
};

// A sector's height layers in LAYR: extra layers 1..layers, blocks first..first + layers - 1.
struct LayerEntry {
    int32_t i = 0, j = 0;
    uint32_t layers = 0, first = 0;
};

struct Header {
    uint32_t version = kVersion;
    uint64_t fileBytes = 0;
    uint32_t headerBytes = 0;
    Settings settings;
    World world;
    Location location;
    Grid grid;
    std::vector<TimeLight> lights; // one per baked time
    std::vector<Section> sections;
    std::vector<SectorEntry> sectors;     // sorted by (j, i)
    std::vector<LayerEntry> layerSectors; // LAYR's table, sorted by (j, i); empty without LAYR
    uint64_t layerDataOffset = 0;         // where LAYR's first layer block is

    uint32_t timeCount() const { return uint32_t(settings.times.size()); }
    float sectorSize() const { return settings.spacing * float(settings.sectorProbes); }
    size_t sectorTextureBytes() const {
        return size_t(3) * settings.sectorProbes * settings.sectorProbes * timeCount() * 4;
    }
    size_t sectorBytes() const {
        return sectorTextureBytes() +
               size_t(settings.sectorProbes) * settings.sectorProbes * kProbeRecordBytes;
    }
    // One sector's block in PSCL: N * N f32 scales, then the CRC-32 of those bytes.
    size_t scaleBlockBytes() const {
        return size_t(settings.sectorProbes) * settings.sectorProbes * 4 + 4;
    }
    // One layer block in LAYR: a sector block (texture + records), N * N scales, a CRC-32.
    size_t layerBlockBytes() const {
        return sectorBytes() + size_t(settings.sectorProbes) * settings.sectorProbes * 4 + 4;
    }
    // Index into `layerSectors`, or -1 when sector (i, j) has no extra layer.
    int findLayers(int32_t i, int32_t j) const {
        auto less = [](const LayerEntry& e, std::pair<int32_t, int32_t> v) {
            return e.j != v.second ? e.j < v.second : e.i < v.first;
        };
        auto it =
            std::lower_bound(layerSectors.begin(), layerSectors.end(), std::make_pair(i, j), less);
        if (it == layerSectors.end() || it->i != i || it->j != j) return -1;
        return int(it - layerSectors.begin());
    }
    // One sector's block in SKYS: N * N f32 sky scales, the (3N) x N RGBA8 sky texels, then the
    // CRC-32 of those bytes (docs/bake-format.md, "SKYS").
    size_t skyTextureBytes() const {
        return size_t(3) * settings.sectorProbes * settings.sectorProbes * 4;
    }
    size_t skyBlockBytes() const {
        return size_t(settings.sectorProbes) * settings.sectorProbes * 4 + skyTextureBytes() + 4;
    }
    // Whether the file holds the probes' sky sets (the optional SKYS section).
    bool hasSky() const { return section(kTagSky) != nullptr; }
    const Section* section(uint32_t t) const {
        for (const Section& s : sections)
            if (s.tag == t) return &s;
        return nullptr;
    }
    // Index into `sectors`, or -1.
    int findSector(int32_t i, int32_t j) const {
        auto less = [](const SectorEntry& e, std::pair<int32_t, int32_t> v) {
            return e.j != v.second ? e.j < v.second : e.i < v.first;
        };
        auto it = std::lower_bound(sectors.begin(), sectors.end(), std::make_pair(i, j), less);
        if (it == sectors.end() || it->i != i || it->j != j) return -1;
        return int(it - sectors.begin());
    }
};

struct ProbeRecord {
    float z = 0.0f;
    ProbeState state = ProbeState::Empty;
    int8_t linkDx = 0, linkDy = 0;
};

struct SectorData {
    int32_t i = 0, j = 0;
    std::vector<uint8_t> texture;    // (3N) x (T N) RGBA8, docs/bake-format.md "SDAT"
    std::vector<ProbeRecord> probes; // N * N, probes[v * N + u]
    std::vector<float> scales;       // N * N: each probe's encoding scale M (PSCL), 0 when empty
    // The extra height layers 1, 2, ... of this sector (LAYR), each laid out as layer 0 above;
    // a column's layers are ordered from the highest probe down (docs/bake-format.md, "LAYR").
    std::vector<SectorData> layers;
    // The sky set (SKYS; both empty when the file has none): per probe the irradiance in the 4
    // basis directions from a sky of unit radiance, divided by pi, one set for every hour;
    // texels laid out as one baked time of `texture` (x = u * 3 + channel, y = v), decoded with
    // the probe's sky scale.
    std::vector<float> skyScales;    // N * N, 0 when empty
    std::vector<uint8_t> skyTexture; // (3N) x N RGBA8
    bool hasSky() const { return !skyScales.empty(); }
};

// A height map (WAOM, RAIN): texel (x, y) covers [origin + x * texel, origin + (x + 1) * texel)
// in X and likewise in Y; row 0 is the south edge; `channels` floats per texel, interleaved.
struct HeightGrid {
    uint32_t width = 0, height = 0, channels = 0;
    float originX = 0.0f, originY = 0.0f, texelSize = 1.0f, minZ = 0.0f;
    std::vector<float> values;
};

// Byte offset of the texel (probe u, v; colour channel c; time t) in a sector texture.
inline size_t sectorTexelOffset(uint32_t n, uint32_t u, uint32_t v, uint32_t c, uint32_t t) {
    return (size_t(t * n + v) * (3 * n) + u * 3 + c) * 4;
}

// ---- Byte sources ----

class Source {
  public:
    virtual ~Source() = default;
    virtual uint64_t size() const = 0;
    // Reads exactly n bytes at offset (the caller has checked the range); throws on an I/O error.
    virtual void read(uint64_t offset, void* dst, size_t n) const = 0;
    const std::string& name() const { return name_; }

  protected:
    explicit Source(std::string name) : name_(std::move(name)) {}

  private:
    std::string name_;
};

class MemorySource final : public Source {
  public:
    MemorySource(const void* data, size_t size, std::string name)
        : Source(std::move(name)), data_(static_cast<const uint8_t*>(data)), size_(size) {}
    uint64_t size() const override { return size_; }
    void read(uint64_t offset, void* dst, size_t n) const override {
        if (offset > size_ || n > size_ - offset)
            detail::fail(name(), "read past the end (", detail::num(uint64_t(n)), " bytes at ",
                         detail::num(offset), ")");
        if (n) std::memcpy(dst, data_ + offset, n);
    }

  private:
    const uint8_t* data_;
    size_t size_;
};

class FileSource final : public Source {
  public:
    explicit FileSource(const std::string& path) : Source(path) {
        file_ = std::fopen(path.c_str(), "rb");
        if (!file_) detail::fail(path, "cannot open");
        // A folder opens on some systems; seeking to its end or reading it fails.
        if (std::fseek(file_, 0, SEEK_END) != 0)
            close(), detail::fail(path, "cannot read (not a regular file?)");
        long long end = tell();
        if (end < 0) close(), detail::fail(path, "cannot read (not a regular file?)");
        size_ = uint64_t(end);
        unsigned char probe;
        if (size_ == 0 && std::fseek(file_, 0, SEEK_SET) == 0 &&
            std::fread(&probe, 1, 1, file_) == 0 && std::ferror(file_))
            close(), detail::fail(path, "cannot read (not a regular file?)");
    }
    ~FileSource() override { close(); }
    FileSource(const FileSource&) = delete;
    FileSource& operator=(const FileSource&) = delete;
    uint64_t size() const override { return size_; }
    void read(uint64_t offset, void* dst, size_t n) const override {
        if (offset > size_ || n > size_ - offset)
            detail::fail(name(), "read past the end (", detail::num(uint64_t(n)), " bytes at ",
                         detail::num(offset), ")");
        if (!seek(offset) || std::fread(dst, 1, n, file_) != n)
            detail::fail(name(), "read error at offset ", detail::num(offset));
    }

  private:
    void close() {
        if (file_) std::fclose(file_);
        file_ = nullptr;
    }
    long long tell() const {
#if defined(_WIN32)
        return _ftelli64(file_);
#else
        return (long long)ftello(file_);
#endif
    }
    bool seek(uint64_t offset) const {
#if defined(_WIN32)
        return _fseeki64(file_, (long long)offset, SEEK_SET) == 0;
#else
        return fseeko(file_, off_t(offset), SEEK_SET) == 0;
#endif
    }
    std::FILE* file_ = nullptr;
    uint64_t size_ = 0;
};

namespace detail {

// Little-endian reads over a byte range; every read is bounds-checked and names the field.
class Bytes {
  public:
    Bytes(const uint8_t* data, size_t size, const std::string& name, uint64_t base)
        : data_(data), size_(size), name_(name), base_(base) {}
    size_t pos() const { return pos_; }
    size_t left() const { return size_ - pos_; }
    void need(size_t n, const char* field) const {
        if (size_ - pos_ < n)
            fail(name_, "truncated: ", field, " needs ", num(uint64_t(n)), " bytes at offset ",
                 num(base_ + pos_), ", only ", num(uint64_t(size_ - pos_)), " there");
    }
    uint8_t u8(const char* f) {
        need(1, f);
        return data_[pos_++];
    }
    uint32_t u32(const char* f) {
        need(4, f);
        uint32_t v = 0;
        for (int i = 0; i < 4; ++i) v |= uint32_t(data_[pos_ + i]) << (8 * i);
        pos_ += 4;
        return v;
    }
    int32_t i32(const char* f) { return int32_t(u32(f)); }
    uint64_t u64(const char* f) {
        need(8, f);
        uint64_t v = 0;
        for (int i = 0; i < 8; ++i) v |= uint64_t(data_[pos_ + i]) << (8 * i);
        pos_ += 8;
        return v;
    }
    float f32(const char* f) {
        uint32_t u = u32(f);
        float v;
        std::memcpy(&v, &u, 4);
        return v;
    }
    double f64(const char* f) {
        uint64_t u = u64(f);
        double v;
        std::memcpy(&v, &u, 8);
        return v;
    }
    std::string str(size_t n, const char* f) {
        need(n, f);
        std::string s(reinterpret_cast<const char*>(data_ + pos_), n);
        pos_ += n;
        return s;
    }

  private:
    const uint8_t* data_;
    size_t size_;
    const std::string& name_;
    uint64_t base_;
    size_t pos_ = 0;
};

inline bool isLeapYear(int32_t y) {
    return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
}
inline int32_t daysInMonth(int32_t y, int32_t m) {
    static const int32_t d[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    return m == 2 && isLeapYear(y) ? 29 : d[m - 1];
}

inline void checkRange(const std::string& name, const char* field, double v, double lo, double hi,
                       const char* unit = "") {
    if (!(v >= lo && v <= hi))
        fail(name, field, " ", num(v), " is out of range [", num(lo), ", ", num(hi), "]", unit);
}

} // namespace detail

// Checks the settings by range and consistency (also used by the writer). Throws Error naming
// `name` and the field.
inline void validateSettings(const Settings& s, const std::string& name) {
    using detail::checkRange;
    using detail::fail;
    using detail::num;
    if (!(s.spacing > 0.0f) || !(s.spacing <= 1000.0f))
        fail(name, "spacing ", num(s.spacing), " is out of range (0, 1000] m");
    checkRange(name, "probes per sector side", s.sectorProbes, 1, kMaxSectorProbes);
    checkRange(name, "probe height", s.probeHeight, 0.0, 100.0, " m");
    checkRange(name, "face resolution", s.faceResolution, 1, 256);
    if (!(s.captureDistance > 0.0f) || !std::isfinite(s.captureDistance))
        fail(name, "capture distance ", num(s.captureDistance),
             " must be a positive number of metres");
    if (!(s.shadowTexel > 0.0f) || !std::isfinite(s.shadowTexel))
        fail(name, "shadow texel ", num(s.shadowTexel), " must be a positive number of metres");
    if (!std::isfinite(s.ambient) || s.ambient < 0.0f)
        fail(name, "ambient ", num(s.ambient), " must be a number >= 0");
    if (s.irradianceMax != kIrradianceMax || s.encodingCurve != kEncodingScaledCube)
        fail(name, "unsupported irradiance encoding (range ", num(s.irradianceMax), ", curve ",
             num(s.encodingCurve), "); this reader reads range 2, curve 2");
    checkRange(name, "bounces", s.bounces, 1, 16);
    if (s.basis > 1) fail(name, "unknown basis ", num(s.basis), " (0 seed, 1 SH L1)");
    checkRange(name, "layers per column", s.layers, 1, kMaxLayers);
    if (s.times.empty()) fail(name, "no baked times");
    if (s.times.size() > kMaxTimes)
        fail(name, num(uint64_t(s.times.size())), " baked times, at most ", num(kMaxTimes));
    for (size_t i = 0; i < s.times.size(); ++i) {
        float t = s.times[i];
        if (!(t >= 0.0f && t < 24.0f))
            fail(name, "baked time ", num(t), " is outside [0, 24) hours");
        if (i > 0 && !(t > s.times[i - 1]))
            fail(name, "baked times must be sorted and distinct (", num(t), " after ",
                 num(s.times[i - 1]), ")");
    }
}

// Checks the world's identity, place and date, and the grid.
inline void validateIdentity(const World& w, const Location& l, const Grid& g, const Settings& s,
                             const std::string& name) {
    using detail::checkRange;
    using detail::fail;
    if (w.kind != "town" && w.kind != "gltf") fail(name, "unknown world kind '", w.kind, "'");
    if (w.kind == "town") {
        checkRange(name, "town size", w.size, 1.0, 100000.0, " m");
        if (!w.path.empty()) fail(name, "a town has no world path");
    } else if (w.path.empty()) {
        fail(name, "a glTF world needs its path");
    }
    checkRange(name, "latitude", l.latitudeDeg, -90.0, 90.0, " degrees");
    checkRange(name, "longitude", l.longitudeDeg, -180.0, 180.0, " degrees");
    checkRange(name, "time zone", l.timezoneHours, -14.0, 14.0, " hours");
    checkRange(name, "year", l.year, 1, 9999);
    checkRange(name, "month", l.month, 1, 12);
    checkRange(name, "day", l.day, 1, detail::daysInMonth(l.year, l.month));
    checkRange(name, "grid origin x", g.originX, -kMaxAbsCoordinate, kMaxAbsCoordinate, " m");
    checkRange(name, "grid origin y", g.originY, -kMaxAbsCoordinate, kMaxAbsCoordinate, " m");
    checkRange(name, "sectors in x", g.sectorsX, 1, kMaxSectorsPerSide);
    checkRange(name, "sectors in y", g.sectorsY, 1, kMaxSectorsPerSide);
    const double extent = double(std::max(g.sectorsX, g.sectorsY)) * s.sectorProbes * s.spacing;
    checkRange(name, "grid extent", extent, 0.0, 2.0 * kMaxAbsCoordinate, " m");
}

inline void validateLight(const TimeLight& l, float hour, const std::string& name) {
    using detail::fail;
    using detail::num;
    if (l.hour != hour)
        fail(name, "main light of ", num(hour), " h is recorded for ", num(l.hour), " h");
    double len2 = double(l.direction[0]) * l.direction[0] +
                  double(l.direction[1]) * l.direction[1] + double(l.direction[2]) * l.direction[2];
    if (!(std::fabs(len2 - 1.0) < 1e-3))
        fail(name, "main light of ", num(hour), " h: direction is not a unit vector");
    if (uint32_t(l.kind) > uint32_t(LightKind::Other))
        fail(name, "main light of ", num(hour), " h: unknown kind ", num(uint32_t(l.kind)));
    detail::checkRange(name, "main light intensity scale", l.intensityScale, 0.0, 1.0);
    detail::checkRange(name, "main light sun weight", l.sunWeight, 0.0, 1.0);
}

// ---- The file ----

class File {
  public:
    static File open(const std::string& path) { return File(std::make_unique<FileSource>(path)); }
    // The bytes must outlive the File.
    static File openMemory(const void* data, size_t size, const std::string& name) {
        return File(std::make_unique<MemorySource>(data, size, name));
    }
    explicit File(std::unique_ptr<Source> source) : source_(std::move(source)) { parse(); }

    const Header& header() const { return header_; }
    const std::string& name() const { return source_->name(); }

    // One sector (index into header().sectors), CRC-checked and validated.
    SectorData readSector(size_t index) const {
        const std::string& nm = name();
        if (index >= header_.sectors.size())
            detail::fail(nm, "sector ", detail::num(uint64_t(index)), " does not exist (",
                         detail::num(uint64_t(header_.sectors.size())), " sectors)");
        const SectorEntry& e = header_.sectors[index];
        std::vector<uint8_t> bytes(e.bytes);
        source_->read(e.offset, bytes.data(), bytes.size());
        SectorData out = decodeSector(bytes.data(), bytes.size(), index);
        readScales(index, &out);
        if (header_.hasSky()) readSky(index, &out);
        readLayers(&out);
        return out;
    }
    // Checks every sector's CRC without keeping them (memory: one sector at a time).
    void verifyAllSectors() const {
        for (size_t i = 0; i < header_.sectors.size(); ++i) (void)readSector(i);
    }
    // A height map section (kTagWorldAo, kTagRain); false when the file has none.
    bool readGrid(uint32_t t, HeightGrid* out) const {
        const Section* s = header_.section(t);
        if (!s) return false;
        std::vector<uint8_t> bytes(size_t(s->bytes));
        source_->read(s->offset, bytes.data(), bytes.size());
        checkSectionCrc(*s, bytes);
        const std::string what = name() + ": section " + tagName(t);
        detail::Bytes r(bytes.data(), bytes.size(), what, s->offset);
        HeightGrid& g = *out;
        g.width = r.u32("width");
        g.height = r.u32("height");
        g.channels = r.u32("channels");
        g.originX = r.f32("origin x");
        g.originY = r.f32("origin y");
        g.texelSize = r.f32("texel size");
        g.minZ = r.f32("minimum height");
        r.u32("reserved");
        detail::checkRange(what, "width", g.width, 1, kMaxGridSide);
        detail::checkRange(what, "height", g.height, 1, kMaxGridSide);
        detail::checkRange(what, "channels", g.channels, 1, 4);
        detail::checkRange(what, "origin x", g.originX, -kMaxAbsCoordinate, kMaxAbsCoordinate);
        detail::checkRange(what, "origin y", g.originY, -kMaxAbsCoordinate, kMaxAbsCoordinate);
        detail::checkRange(what, "texel size", g.texelSize, 1e-3, 1e4, " m");
        detail::checkRange(what, "minimum height", g.minZ, -kMaxAbsCoordinate, kMaxAbsCoordinate);
        const uint64_t count = uint64_t(g.width) * g.height * g.channels;
        if (count > kMaxGridTexels) detail::fail(what, "too many texels");
        if (r.left() != count * 4)
            detail::fail(what, "holds ", detail::num(uint64_t(r.left())), " bytes of values, ",
                         detail::num(count * 4), " expected");
        g.values.resize(size_t(count));
        for (size_t i = 0; i < g.values.size(); ++i) {
            g.values[i] = r.f32("height");
            if (!std::isfinite(g.values[i]))
                detail::fail(what, "height ", detail::num(uint64_t(i)), " is not finite");
        }
        return true;
    }

  private:
    void checkSectionCrc(const Section& s, const std::vector<uint8_t>& bytes) const {
        uint32_t crc = crc32(bytes.data(), bytes.size());
        if (crc != s.crc) {
            char b[96];
            std::snprintf(b, sizeof b,
                          "section %s is corrupt: CRC-32 %08x, the directory says %08x",
                          tagName(s.tag).c_str(), crc, s.crc);
            detail::fail(name(), b);
        }
    }
    std::vector<uint8_t> readSection(const Section& s) const {
        std::vector<uint8_t> bytes(size_t(s.bytes));
        source_->read(s.offset, bytes.data(), bytes.size());
        checkSectionCrc(s, bytes);
        return bytes;
    }

    void parse();
    void parseInfo(const std::vector<uint8_t>& bytes, const Section& s);
    void parseLights(const std::vector<uint8_t>& bytes, const Section& s);
    void parseSectorTable(const std::vector<uint8_t>& bytes, const Section& s);
    SectorData decodeSector(const uint8_t* data, size_t size, size_t index) const;
    void decodeRecords(const uint8_t* data, size_t size, uint64_t at, const std::string& where,
                       int layer, SectorData* out) const;
    void readScales(size_t index, SectorData* out) const;
    void checkScales(const std::string& where, const SectorData& s) const;
    void parseLayers(const Section& s);
    void readLayers(SectorData* out) const;
    void readSky(size_t index, SectorData* out) const;
    std::vector<uint8_t> readCheckedBlock(uint64_t at, size_t bytes, const std::string& where,
                                          const char* verb) const;

    std::unique_ptr<Source> source_;
    Header header_;
};

inline void File::parse() {
    using detail::fail;
    using detail::num;
    const std::string& nm = name();
    Header& h = header_;
    h.fileBytes = source_->size();
    if (h.fileBytes == 0) fail(nm, "empty file (not a Meridian bake file)");
    uint8_t fixed[kFixedHeaderBytes];
    const size_t first = size_t(std::min<uint64_t>(h.fileBytes, kFixedHeaderBytes));
    source_->read(0, fixed, first);
    if (std::memcmp(fixed, kMagic, std::min<size_t>(first, 8)) != 0)
        fail(nm, "not a Meridian bake file (bad magic; expected \"MRDNBAKE\")");
    if (first < 12)
        fail(nm, "truncated: ", num(h.fileBytes), " bytes, the magic and version alone are 12");
    detail::Bytes fr(fixed, first, nm, 0);
    fr.str(8, "magic");
    h.version = fr.u32("version");
    if (h.version == 1)
        fail(nm, "re-bake: version 1 is no longer read (this reader reads version ", num(kVersion),
             ")");
    if (h.version != kVersion)
        fail(nm, "unsupported bake file version ", num(h.version), " (this reader reads version ",
             num(kVersion), ")");
    if (first < kFixedHeaderBytes)
        fail(nm, "truncated: ", num(h.fileBytes), " bytes, the fixed header alone is ",
             num(uint64_t(kFixedHeaderBytes)));
    h.headerBytes = fr.u32("header size");
    const uint64_t declared = fr.u64("file size");
    const uint32_t count = fr.u32("section count");
    fr.u32("reserved");
    if (count < 4 || count > kMaxSections)
        fail(nm, "section count ", num(count), " is out of range [4, ", num(kMaxSections), "]");
    if (h.headerBytes != kFixedHeaderBytes + count * kSectionEntryBytes + 4)
        fail(nm, "header size ", num(h.headerBytes), " does not match ", num(count), " sections");
    if (declared != h.fileBytes) {
        if (declared > h.fileBytes)
            fail(nm, "truncated: the header says ", num(declared), " bytes, the file has ",
                 num(h.fileBytes));
        fail(nm, num(h.fileBytes - declared), " unexpected bytes after the end of the bake (",
             num(declared), " bytes)");
    }
    if (h.fileBytes < h.headerBytes)
        fail(nm, "truncated: the header needs ", num(h.headerBytes), " bytes, the file has ",
             num(h.fileBytes));
    std::vector<uint8_t> head(h.headerBytes);
    source_->read(0, head.data(), head.size());
    uint32_t stored = 0;
    for (int i = 0; i < 4; ++i) stored |= uint32_t(head[h.headerBytes - 4 + i]) << (8 * i);
    uint32_t crc = crc32(head.data(), h.headerBytes - 4);
    if (crc != stored) {
        char b[80];
        std::snprintf(b, sizeof b, "header is corrupt: CRC-32 %08x, stored %08x", crc, stored);
        fail(nm, b);
    }
    detail::Bytes dr(head.data() + kFixedHeaderBytes, h.headerBytes - kFixedHeaderBytes - 4, nm,
                     kFixedHeaderBytes);
    uint64_t expected = (uint64_t(h.headerBytes) + 7) & ~uint64_t(7);
    for (uint32_t k = 0; k < count; ++k) {
        Section s;
        s.tag = dr.u32("section tag");
        s.flags = dr.u32("section flags");
        s.offset = dr.u64("section offset");
        s.bytes = dr.u64("section size");
        s.crc = dr.u32("section CRC");
        dr.u32("reserved");
        const std::string t = tagName(s.tag);
        if (s.flags & ~kSectionRequired) fail(nm, "section ", t, ": unknown flags ", num(s.flags));
        for (const Section& o : h.sections)
            if (o.tag == s.tag) fail(nm, "section ", t, " appears twice");
        if (s.offset != expected)
            fail(nm, "section ", t, " starts at ", num(s.offset), ", ", num(expected), " expected");
        if (s.bytes > h.fileBytes - std::min(h.fileBytes, s.offset))
            fail(nm, "truncated: section ", t, " needs ", num(s.bytes), " bytes at offset ",
                 num(s.offset), ", the file has ", num(h.fileBytes));
        const bool known = s.tag == kTagInfo || s.tag == kTagLights || s.tag == kTagSectors ||
                           s.tag == kTagData || s.tag == kTagWorldAo || s.tag == kTagRain ||
                           s.tag == kTagScales || s.tag == kTagSky || s.tag == kTagLayers;
        if (!known && (s.flags & kSectionRequired))
            fail(nm, "section ", t, " is required but not understood by this reader");
        expected = (s.offset + s.bytes + 7) & ~uint64_t(7);
        h.sections.push_back(s);
    }
    const uint64_t end = h.sections.back().offset + h.sections.back().bytes;
    if (end != h.fileBytes)
        fail(nm, "the sections end at byte ", num(end), ", the file has ", num(h.fileBytes));
    // The required sections, in this order: INFO, LITE, STAB, SDAT.
    const uint32_t order[4] = {kTagInfo, kTagLights, kTagSectors, kTagData};
    for (int k = 0; k < 4; ++k)
        if (h.sections[size_t(k)].tag != order[k])
            fail(nm, "section ", num(k), " is ", tagName(h.sections[size_t(k)].tag), ", ",
                 tagName(order[k]), " expected");
    const Section info = h.sections[0], lights = h.sections[1], table = h.sections[2];
    const uint64_t smallMax = kInfoFixedBytes + 4 * kMaxTimes + 2 * kMaxStringBytes;
    if (info.bytes > smallMax) fail(nm, "section INFO is too large (", num(info.bytes), " bytes)");
    parseInfo(readSection(info), info);
    if (lights.bytes != uint64_t(h.timeCount()) * kLightRecordBytes)
        fail(nm, "section LITE has ", num(lights.bytes), " bytes, ",
             num(uint64_t(h.timeCount()) * kLightRecordBytes), " expected for ", num(h.timeCount()),
             " baked times");
    parseLights(readSection(lights), lights);
    if (table.bytes % kSectorEntryBytes != 0 || table.bytes / kSectorEntryBytes > kMaxSectors)
        fail(nm, "section STAB has ", num(table.bytes), " bytes, not a valid sector table");
    parseSectorTable(readSection(table), table);
    // The scaled encoding's per-probe scales: one block per stored sector, in table order.
    const Section* scales = h.section(kTagScales);
    if (!scales) fail(nm, "section PSCL (the probes' encoding scales) is missing");
    const uint64_t scaleBytes = uint64_t(h.sectors.size()) * h.scaleBlockBytes();
    if (scales->bytes != scaleBytes)
        fail(nm, "section PSCL has ", num(scales->bytes), " bytes, ", num(scaleBytes),
             " expected for ", num(uint64_t(h.sectors.size())), " sectors");
    // The sky sets (optional): one block per stored sector, in table order.
    if (const Section* sky = h.section(kTagSky)) {
        const uint64_t skyBytes = uint64_t(h.sectors.size()) * h.skyBlockBytes();
        if (sky->bytes != skyBytes)
            fail(nm, "section SKYS has ", num(sky->bytes), " bytes, ", num(skyBytes),
                 " expected for ", num(uint64_t(h.sectors.size())), " sectors");
    }
    if (const Section* layers = h.section(kTagLayers)) parseLayers(*layers);
}

// LAYR's header and table (docs/bake-format.md, "LAYR"); the blocks are read with their sector.
inline void File::parseLayers(const Section& s) {
    using detail::fail;
    using detail::num;
    Header& h = header_;
    const std::string what = name() + ": section LAYR";
    if (s.crc != 0) fail(what, "has directory CRC ", num(s.crc), ", 0 expected (see its table)");
    if (s.bytes < kLayerHeaderBytes) fail(what, "truncated: ", num(s.bytes), " bytes");
    uint8_t head[kLayerHeaderBytes];
    source_->read(s.offset, head, kLayerHeaderBytes);
    detail::Bytes r(head, kLayerHeaderBytes, what, s.offset);
    h.settings.layers = r.u32("layers per column");
    const uint32_t count = r.u32("sectors with layers");
    const uint32_t blocks = r.u32("layer blocks");
    const uint32_t tableCrc = r.u32("table CRC");
    detail::checkRange(what, "layers per column", h.settings.layers, 2, kMaxLayers);
    if (count > h.sectors.size())
        fail(what, num(count), " sectors with layers, the file stores ",
             num(uint64_t(h.sectors.size())));
    const uint64_t tableBytes = uint64_t(count) * kLayerEntryBytes;
    const uint64_t expected =
        kLayerHeaderBytes + tableBytes + uint64_t(blocks) * h.layerBlockBytes();
    if (blocks > uint64_t(count) * (kMaxLayers - 1) || s.bytes != expected)
        fail(what, "has ", num(s.bytes), " bytes, ", num(expected), " expected for ", num(count),
             " sectors and ", num(blocks), " layer blocks");
    std::vector<uint8_t> table(static_cast<size_t>(tableBytes));
    source_->read(s.offset + kLayerHeaderBytes, table.data(), table.size());
    const uint32_t crc = crc32(table.data(), table.size());
    if (crc != tableCrc) {
        char b[96];
        std::snprintf(b, sizeof b, "table is corrupt: CRC-32 %08x, stored %08x", crc, tableCrc);
        fail(what, b);
    }
    detail::Bytes t(table.data(), table.size(), what, s.offset + kLayerHeaderBytes);
    h.layerSectors.resize(count);
    uint32_t next = 0;
    for (uint32_t k = 0; k < count; ++k) {
        LayerEntry& e = h.layerSectors[k];
        e.i = t.i32("sector index");
        e.j = t.i32("sector index");
        e.layers = t.u32("sector layers");
        e.first = t.u32("first block");
        const std::string where = "sector (" + num(e.i) + ", " + num(e.j) + ")";
        if (h.findSector(e.i, e.j) < 0) fail(what, where, " has layers but is not stored");
        if (k > 0) {
            const LayerEntry& p = h.layerSectors[k - 1];
            if (!(p.j < e.j || (p.j == e.j && p.i < e.i)))
                fail(what, "table is not sorted by (j, i) at ", where);
        }
        if (e.layers < 1 || e.layers >= h.settings.layers)
            fail(what, where, ": ", num(e.layers), " extra layers, 1..", num(h.settings.layers - 1),
                 " expected");
        if (e.first != next)
            fail(what, where, ": first block ", num(e.first), ", ", num(next), " expected");
        next += e.layers;
    }
    if (next != blocks)
        fail(what, "the table names ", num(next), " layer blocks, the header ", num(blocks));
    h.layerDataOffset = s.offset + kLayerHeaderBytes + tableBytes;
}

// `bytes` bytes at `at` whose last 4 are the little-endian CRC-32 of the others (the per-sector
// blocks of PSCL, SKYS and LAYR): read and checked; a mismatch fails naming `where`
// ("WHERE VERB corrupt: CRC-32 ..., stored ...").
inline std::vector<uint8_t> File::readCheckedBlock(uint64_t at, size_t bytes,
                                                   const std::string& where,
                                                   const char* verb) const {
    std::vector<uint8_t> block(bytes);
    source_->read(at, block.data(), bytes);
    uint32_t stored = 0;
    for (int b = 0; b < 4; ++b) stored |= uint32_t(block[bytes - 4 + size_t(b)]) << (8 * b);
    const uint32_t crc = crc32(block.data(), bytes - 4);
    if (crc != stored) {
        char b[96];
        std::snprintf(b, sizeof b, ": %s corrupt: CRC-32 %08x, stored %08x", verb, crc, stored);
        detail::fail(name(), where, b);
    }
    return block;
}

// The extra layers of sector `out` (LAYR blocks), each CRC-checked and validated like layer 0.
inline void File::readLayers(SectorData* out) const {
    using detail::num;
    const Header& h = header_;
    const int k = h.findLayers(out->i, out->j);
    if (k < 0) return;
    const LayerEntry& e = h.layerSectors[size_t(k)];
    const size_t bytes = h.layerBlockBytes();
    const size_t n2 = size_t(h.settings.sectorProbes) * h.settings.sectorProbes;
    out->layers.resize(e.layers);
    for (uint32_t l = 0; l < e.layers; ++l) {
        const uint64_t at = h.layerDataOffset + uint64_t(e.first + l) * bytes;
        const std::string where = "sector (" + num(e.i) + ", " + num(e.j) + ") layer " + num(l + 1);
        const std::vector<uint8_t> block = readCheckedBlock(at, bytes, where, "is");
        SectorData& layer = out->layers[l];
        layer.i = e.i;
        layer.j = e.j;
        decodeRecords(block.data(), h.sectorBytes(), at, where, int(l + 1), &layer);
        detail::Bytes r(block.data() + h.sectorBytes(), n2 * 4, name(), at + h.sectorBytes());
        layer.scales.resize(n2);
        for (float& m : layer.scales) m = r.f32("probe scale");
        checkScales(where + " scales", layer);
    }
}

inline void File::parseInfo(const std::vector<uint8_t>& bytes, const Section& s) {
    const std::string& nm = name();
    Header& h = header_;
    detail::Bytes r(bytes.data(), bytes.size(), nm, s.offset);
    h.world.contentHash = r.u64("content hash");
    h.world.seed = r.u32("town seed");
    h.world.size = r.f32("town size");
    h.location.latitudeDeg = r.f64("latitude");
    h.location.longitudeDeg = r.f64("longitude");
    h.location.timezoneHours = r.f64("time zone");
    h.location.year = r.i32("year");
    h.location.month = r.i32("month");
    h.location.day = r.i32("day");
    uint32_t placement = r.u32("placement");
    if (placement > uint32_t(Placement::Grid))
        detail::fail(nm, "unknown placement ", detail::num(placement));
    Settings& st = h.settings;
    st.placement = Placement(placement);
    st.spacing = r.f32("spacing");
    st.sectorProbes = r.u32("probes per sector");
    st.probeHeight = r.f32("probe height");
    st.faceResolution = r.u32("face resolution");
    st.captureDistance = r.f32("capture distance");
    st.shadowTexel = r.f32("shadow texel");
    st.ambient = r.f32("ambient");
    st.irradianceMax = r.f32("irradiance range");
    st.encodingCurve = r.u32("encoding curve");
    st.bounces = r.u32("bounces");
    st.basis = r.u32("basis");
    h.grid.originX = r.f32("grid origin x");
    h.grid.originY = r.f32("grid origin y");
    h.grid.sectorsX = r.u32("sectors in x");
    h.grid.sectorsY = r.u32("sectors in y");
    const uint32_t times = r.u32("time count");
    const uint32_t kindLen = r.u32("kind length");
    const uint32_t pathLen = r.u32("path length");
    r.u32("reserved");
    r.u32("reserved");
    r.u32("reserved");
    r.u32("reserved");
    r.u32("reserved");
    if (times > kMaxTimes)
        detail::fail(nm, detail::num(times), " baked times, at most ", detail::num(kMaxTimes));
    if (kindLen > kMaxStringBytes || pathLen > kMaxStringBytes)
        detail::fail(nm, "world kind or path length out of range");
    st.times.resize(times);
    for (uint32_t i = 0; i < times; ++i) st.times[i] = r.f32("baked time");
    h.world.kind = r.str(kindLen, "world kind");
    h.world.path = r.str(pathLen, "world path");
    if (r.left() != 0)
        detail::fail(nm, "section INFO has ", detail::num(uint64_t(r.left())), " bytes too many");
    validateSettings(st, nm);
    validateIdentity(h.world, h.location, h.grid, st, nm);
}

inline void File::parseLights(const std::vector<uint8_t>& bytes, const Section& s) {
    Header& h = header_;
    detail::Bytes r(bytes.data(), bytes.size(), name(), s.offset);
    h.lights.resize(h.timeCount());
    for (uint32_t t = 0; t < h.timeCount(); ++t) {
        TimeLight& l = h.lights[t];
        l.hour = r.f32("light hour");
        for (float& d : l.direction) d = r.f32("light direction");
        l.kind = LightKind(r.u32("light kind"));
        l.intensityScale = r.f32("light intensity scale");
        l.sunWeight = r.f32("light sun weight");
        r.u32("reserved");
        validateLight(l, h.settings.times[t], name());
    }
}

inline void File::parseSectorTable(const std::vector<uint8_t>& bytes, const Section& s) {
    using detail::fail;
    using detail::num;
    const std::string& nm = name();
    Header& h = header_;
    const size_t count = bytes.size() / kSectorEntryBytes;
    if (uint64_t(count) > uint64_t(h.grid.sectorsX) * h.grid.sectorsY)
        fail(nm, num(uint64_t(count)), " sectors in a ", num(h.grid.sectorsX), " x ",
             num(h.grid.sectorsY), " grid");
    const Section& data = h.sections[3];
    const uint64_t blockBytes = h.sectorBytes();
    if (data.bytes != uint64_t(count) * blockBytes)
        fail(nm, "section SDAT has ", num(data.bytes), " bytes, ",
             num(uint64_t(count) * blockBytes), " expected for ", num(uint64_t(count)), " sectors");
    detail::Bytes r(bytes.data(), bytes.size(), nm, s.offset);
    h.sectors.resize(count);
    for (size_t k = 0; k < count; ++k) {
        SectorEntry& e = h.sectors[k];
        e.i = r.i32("sector index");
        e.j = r.i32("sector index");
        e.offset = r.u64("sector offset");
        e.bytes = r.u32("sector size");
        e.crc = r.u32("sector CRC");
        if (e.i < 0 || e.j < 0 || uint32_t(e.i) >= h.grid.sectorsX ||
            uint32_t(e.j) >= h.grid.sectorsY)
            fail(nm, "sector (", num(e.i), ", ", num(e.j), ") is outside the ",
                 num(h.grid.sectorsX), " x ", num(h.grid.sectorsY), " grid");
        if (k > 0) {
            const SectorEntry& p = h.sectors[k - 1];
            if (!(p.j < e.j || (p.j == e.j && p.i < e.i)))
                fail(nm, "sector table is not sorted by (j, i) at (", num(e.i), ", ", num(e.j),
                     ")");
        }
        if (e.bytes != blockBytes)
            fail(nm, "sector (", num(e.i), ", ", num(e.j), ") has ", num(e.bytes), " bytes, ",
                 num(blockBytes), " expected");
        if (e.offset != data.offset + k * blockBytes)
            fail(nm, "sector (", num(e.i), ", ", num(e.j), ") starts at ", num(e.offset), ", ",
                 num(data.offset + k * blockBytes), " expected");
    }
}

inline SectorData File::decodeSector(const uint8_t* data, size_t size, size_t index) const {
    using detail::fail;
    const std::string& nm = name();
    const SectorEntry& e = header_.sectors[index];
    const std::string where = "sector (" + detail::num(e.i) + ", " + detail::num(e.j) + ")";
    if (size != e.bytes) fail(nm, where, ": truncated");
    uint32_t crc = crc32(data, size);
    if (crc != e.crc) {
        char b[96];
        std::snprintf(b, sizeof b, ": is corrupt: CRC-32 %08x, the table says %08x", crc, e.crc);
        fail(nm, where, b);
    }
    SectorData out;
    out.i = e.i;
    out.j = e.j;
    decodeRecords(data, size, e.offset, where, 0, &out);
    return out;
}

// The texture and the probe records of one sector block (layer 0 in SDAT, or a LAYR block at
// `layer` > 0, whose probes are never replaced); out->i, j are set.
inline void File::decodeRecords(const uint8_t* data, size_t size, uint64_t at,
                                const std::string& where, int layer, SectorData* out) const {
    using detail::fail;
    using detail::num;
    const std::string& nm = name();
    const Header& h = header_;
    const uint32_t n = h.settings.sectorProbes;
    const size_t texBytes = h.sectorTextureBytes();
    out->texture.assign(data, data + texBytes);
    out->probes.resize(size_t(n) * n);
    detail::Bytes r(data + texBytes, size - texBytes, nm, at + texBytes);
    const int64_t columnsX = int64_t(h.grid.sectorsX) * n, columnsY = int64_t(h.grid.sectorsY) * n;
    for (size_t p = 0; p < out->probes.size(); ++p) {
        ProbeRecord& rec = out->probes[p];
        rec.z = r.f32("probe height");
        uint8_t state = r.u8("probe state");
        rec.linkDx = int8_t(r.u8("probe link"));
        rec.linkDy = int8_t(r.u8("probe link"));
        uint8_t reserved = r.u8("probe reserved byte");
        const std::string probe = where + " probe " + num(uint64_t(p));
        if (state > uint8_t(ProbeState::Replaced))
            fail(nm, probe, ": unknown state ", num(int(state)));
        rec.state = ProbeState(state);
        if (layer > 0 && rec.state == ProbeState::Replaced)
            fail(nm, probe, ": a probe of an extra layer is never replaced");
        if (reserved != 0) fail(nm, probe, ": reserved byte is ", num(int(reserved)), ", not 0");
        if (!std::isfinite(rec.z) || std::fabs(rec.z) > kMaxAbsCoordinate)
            fail(nm, probe, ": height ", num(rec.z), " is out of range");
        if (rec.state == ProbeState::Empty && (rec.z != 0.0f || rec.linkDx || rec.linkDy))
            fail(nm, probe, ": an empty probe has height and link 0");
        if (rec.state != ProbeState::Replaced && (rec.linkDx || rec.linkDy))
            fail(nm, probe, ": only a replaced probe has a link");
        if (rec.state == ProbeState::Replaced) {
            if (rec.linkDx == 0 && rec.linkDy == 0)
                fail(nm, probe, ": replaced probe links to itself");
            const int64_t gx = int64_t(out->i) * n + int64_t(p % n) + rec.linkDx;
            const int64_t gy = int64_t(out->j) * n + int64_t(p / n) + rec.linkDy;
            if (gx < 0 || gy < 0 || gx >= columnsX || gy >= columnsY)
                fail(nm, probe, ": link (", num(int(rec.linkDx)), ", ", num(int(rec.linkDy)),
                     ") points outside the grid");
        }
    }
}

// Sector `index`'s block of PSCL: N * N scales and their CRC (docs/bake-format.md, "PSCL"). A
// scale is finite, in [0, irradianceMax], and 0 for an empty probe.
inline void File::readScales(size_t index, SectorData* out) const {
    using detail::num;
    const Header& h = header_;
    const Section& s = *h.section(kTagScales);
    const size_t bytes = h.scaleBlockBytes();
    const uint64_t at = s.offset + uint64_t(index) * bytes;
    const SectorEntry& e = h.sectors[index];
    const std::string where = "sector (" + num(e.i) + ", " + num(e.j) + ") scales";
    const std::vector<uint8_t> block = readCheckedBlock(at, bytes, where, "are");
    detail::Bytes r(block.data(), bytes, name(), at);
    out->scales.resize(out->probes.size());
    for (float& m : out->scales) m = r.f32("probe scale");
    checkScales(where, *out);
}

// A scale is finite, in [0, irradianceMax], and 0 for an empty probe.
inline void File::checkScales(const std::string& where, const SectorData& s) const {
    using detail::num;
    const Header& h = header_;
    for (size_t p = 0; p < s.scales.size(); ++p) {
        const float m = s.scales[p];
        const std::string probe = where + ": probe " + num(uint64_t(p));
        if (!(m >= 0.0f && m <= h.settings.irradianceMax))
            detail::fail(name(), probe, ": scale ", num(m), " is outside [0, ",
                         num(h.settings.irradianceMax), "]");
        if (s.probes[p].state == ProbeState::Empty && m != 0.0f)
            detail::fail(name(), probe, ": an empty probe has scale 0");
    }
}

// Sector `index`'s block of SKYS: N * N sky scales, the sky texels and their CRC
// (docs/bake-format.md, "SKYS"). A scale is finite, in [0, kSkyScaleMax], and an empty probe has
// scale 0 and zero texels.
inline void File::readSky(size_t index, SectorData* out) const {
    using detail::fail;
    using detail::num;
    const std::string& nm = name();
    const Header& h = header_;
    const Section& s = *h.section(kTagSky);
    const size_t bytes = h.skyBlockBytes();
    const uint64_t at = s.offset + uint64_t(index) * bytes;
    const SectorEntry& e = h.sectors[index];
    const std::string where = "sector (" + num(e.i) + ", " + num(e.j) + ") sky set";
    const std::vector<uint8_t> block = readCheckedBlock(at, bytes, where, "is");
    detail::Bytes r(block.data(), bytes, nm, at);
    const uint32_t n = h.settings.sectorProbes;
    out->skyScales.resize(out->probes.size());
    for (float& m : out->skyScales) m = r.f32("sky scale");
    const size_t texAt = out->skyScales.size() * 4;
    out->skyTexture.assign(block.begin() + std::ptrdiff_t(texAt),
                           block.begin() + std::ptrdiff_t(texAt + h.skyTextureBytes()));
    for (size_t p = 0; p < out->skyScales.size(); ++p) {
        const float m = out->skyScales[p];
        const std::string probe = where + ": probe " + num(uint64_t(p));
        if (!(m >= 0.0f && m <= kSkyScaleMax))
            fail(nm, probe, ": sky scale ", num(m), " is outside [0, ", num(kSkyScaleMax), "]");
        if (out->probes[p].state != ProbeState::Empty) continue;
        bool zero = m == 0.0f;
        for (uint32_t c = 0; c < 3; ++c)
            for (int b = 0; b < 4; ++b)
                zero =
                    zero &&
                    out->skyTexture[sectorTexelOffset(n, uint32_t(p % n), uint32_t(p / n), c, 0) +
                                    size_t(b)] == 0;
        if (!zero) fail(nm, probe, ": an empty probe has sky scale 0 and zero sky texels");
    }
}

// ---- Evaluation (docs/bake-format.md, "Evaluating a probe") ----

// The 4 basis irradiances of one probe at one baked time (normalized, linear RGB).
struct BasisIrradiance {
    float rgb[4][3] = {};
};

inline BasisIrradiance decodeProbe(const Header& h, const SectorData& s, uint32_t u, uint32_t v,
                                   uint32_t time) {
    BasisIrradiance out;
    const uint32_t n = h.settings.sectorProbes;
    const float scale = s.scales[size_t(v) * n + u];
    for (uint32_t c = 0; c < 3; ++c) {
        const uint8_t* texel = &s.texture[sectorTexelOffset(n, u, v, c, time)];
        for (int b = 0; b < 4; ++b) out.rgb[b][c] = shared::decodeIrradianceScaled(texel[b], scale);
    }
    return out;
}

// The sky set of one probe (SKYS): the 4 basis irradiances from a sky of unit radiance, divided
// by pi (an open surface facing up gets 1). All zero when the file has no sky sets.
inline BasisIrradiance decodeProbeSky(const Header& h, const SectorData& s, uint32_t u,
                                      uint32_t v) {
    BasisIrradiance out;
    if (!s.hasSky()) return out;
    const uint32_t n = h.settings.sectorProbes;
    const float scale = s.skyScales[size_t(v) * n + u];
    for (uint32_t c = 0; c < 3; ++c) {
        const uint8_t* texel = &s.skyTexture[sectorTexelOffset(n, u, v, c, 0)];
        for (int b = 0; b < 4; ++b) out.rgb[b][c] = shared::decodeIrradianceScaled(texel[b], scale);
    }
    return out;
}

// The two baked times around `hour` and the weight of the later one (shaders/shared/encoding.h).
inline shared::TimeBlend blendTimes(const Header& h, float hour) {
    float hours[shared::kMaxBakeTimes] = {};
    const int count = int(std::min<size_t>(h.settings.times.size(), size_t(shared::kMaxBakeTimes)));
    for (int i = 0; i < count; ++i) hours[i] = h.settings.times[size_t(i)];
    return shared::timeBlend(hours, count, hour);
}

// Interpolation settings: the renderer's defaults (src/render/probe_gi.h ProbeGiSettings).
struct SampleSettings {
    float heightFadeStart = 3.0f;
    float heightFadeEnd = 8.0f;
    float confidenceScale = 2.0f;
    float neutral[3] = {0.06f, 0.06f, 0.06f};
    // Decoded sectors a Sampler keeps (least recently used goes first), at least 1. 16 covers a
    // camera's neighbourhood (a sample reads at most 2 x 2 sectors) and costs 16 x 26.6 KB for
    // N = 16, T = 8 (docs/bake-format.md, "Reader limits").
    uint32_t cacheSectors = kDefaultCacheSectors;
};

struct Sample {
    float basis[4][3] = {};   // weighted, time-blended basis irradiances (before the fade)
    float normalized[3] = {}; // for the normal, faded to neutral by confidence
    float weight = 0.0f;      // sum of the probe weights (bilinear x valid x height)
    float confidence = 0.0f;  // saturate(weight * confidenceScale)
    // The sky sets (SKYS; zero when the file has none), weighted like the basis values over the
    // probes that have one (as probe_sky.h: a height layer's probe has none, docs/bake-format.md
    // "LAYR"): per basis direction and for the normal, irradiance from a sky of unit radiance
    // divided by pi, before any fade. The renderer multiplies it by the weather's sky
    // (docs/renderer.md, "The sky in the probes") and falls back to its world AO where the
    // confidence is low.
    float skyBasis[4][3] = {};
    float sky[3] = {};
    // De-normalized irradiance for a main light of irradiance `light` (colour x intensity).
    void irradiance(const float light[3], float out[3]) const {
        for (int c = 0; c < 3; ++c) out[c] = normalized[c] * light[c];
    }
};

// Evaluates probes as the renderer's probe-GI pass does (shaders/shared/probe_gi.h steps 1-4,
// without the camera-distance fade), reading the sectors it needs and keeping the
// settings.cacheSectors most recently used ones decoded. Not thread-safe (the cache changes on
// sample()): one Sampler per thread.
class Sampler {
  public:
    explicit Sampler(const File& file, SampleSettings settings = {})
        : file_(file), settings_(settings) {
        if (settings_.cacheSectors < 1)
            detail::fail(file.name(), "sampler cache of 0 sectors (at least 1 is needed)");
    }
    // Decoded sectors held now (at most settings.cacheSectors), and sectors read so far.
    size_t cachedSectors() const { return cache_.size(); }
    uint64_t readCount() const { return reads_; }

    Sample sample(const float position[3], float hour, const float normal[3]) const {
        const Header& h = file_.header();
        const uint32_t n = h.settings.sectorProbes;
        const shared::TimeBlend tb = blendTimes(h, hour);
        const shared::vec2 g = shared::probeGridCoord(shared::vec2(position[0], position[1]),
                                                      shared::vec2(h.grid.originX, h.grid.originY),
                                                      h.settings.spacing);
        const int gx0 = int(std::floor(g.x)), gy0 = int(std::floor(g.y));
        const shared::vec2 f(g.x - float(gx0), g.y - float(gy0));
        shared::vec4 sum[3] = {shared::vec4(0.0), shared::vec4(0.0), shared::vec4(0.0)};
        shared::vec4 skySum[3] = {shared::vec4(0.0), shared::vec4(0.0), shared::vec4(0.0)};
        float sumW = 0.0f;
        float skyW = 0.0f; // the weight of the probes with a sky set (height layers have none)
        for (int k = 0; k < 4; ++k) {
            const int gx = gx0 + (k & 1), gy = gy0 + (k >> 1);
            const ProbeRecord* rec = nullptr;
            const SectorData* sec = column(gx, gy, position[2], &rec);
            if (!sec) continue;
            const float w =
                shared::probeBilinearWeight(k, f) *
                shared::probeHeightWeight(position[2], rec->z, h.settings.probeHeight,
                                          settings_.heightFadeStart, settings_.heightFadeEnd);
            if (w <= 0.0f) continue;
            const uint32_t u = uint32_t(shared::probeModPositive(gx, int(n)));
            const uint32_t v = uint32_t(shared::probeModPositive(gy, int(n)));
            const float scale = sec->scales[size_t(v) * n + u];
            for (uint32_t c = 0; c < 3; ++c) {
                const uint8_t* lo = &sec->texture[sectorTexelOffset(n, u, v, c, uint32_t(tb.lo))];
                const uint8_t* hi = &sec->texture[sectorTexelOffset(n, u, v, c, uint32_t(tb.hi))];
                const shared::vec4 value =
                    shared::probeBlendChannel(unorm(lo), unorm(hi), tb.t, scale);
                sum[c] = sum[c] + value * w;
                if (sec->hasSky()) {
                    const uint8_t* q = &sec->skyTexture[sectorTexelOffset(n, u, v, c, 0)];
                    skySum[c] = skySum[c] + shared::decodeIrradianceScaledUnorm4(
                                                unorm(q), sec->skyScales[size_t(v) * n + u]) *
                                                w;
                }
            }
            sumW += w;
            if (sec->hasSky()) skyW += w;
        }
        Sample out;
        out.weight = sumW;
        const float inv = sumW > 1e-6f ? 1.0f / sumW : 0.0f;
        const float skyInv = skyW > 1e-6f ? 1.0f / skyW : 0.0f;
        for (int b = 0; b < 4; ++b)
            for (int c = 0; c < 3; ++c) {
                out.basis[b][c] = sum[c][b] * inv;
                out.skyBasis[b][c] = skySum[c][b] * skyInv;
            }
        // The normal is made unit: SH L1 is linear in n, so a longer normal would scale it.
        const float nl =
            std::sqrt((normal[0] * normal[0] + normal[1] * normal[1]) + normal[2] * normal[2]);
        const float ns = nl > 0.0f ? 1.0f / nl : 0.0f;
        const shared::vec3 nrm(normal[0] * ns, normal[1] * ns, normal[2] * ns);
        const int basis = int(h.settings.basis);
        const shared::vec3 sky =
            shared::probeReconstruct(basis, nrm, skySum[0], skySum[1], skySum[2], skyW);
        out.sky[0] = sky.x;
        out.sky[1] = sky.y;
        out.sky[2] = sky.z;
        const shared::vec3 e = shared::probeReconstruct(basis, nrm, sum[0], sum[1], sum[2], sumW);
        const shared::vec3 neutral(settings_.neutral[0], settings_.neutral[1],
                                   settings_.neutral[2]);
        const shared::vec3 faded =
            shared::probeFadeToNeutral(e, sumW, settings_.confidenceScale, 1.0f, neutral);
        out.confidence = shared::saturateF(sumW * settings_.confidenceScale);
        out.normalized[0] = faded.x;
        out.normalized[1] = faded.y;
        out.normalized[2] = faded.z;
        return out;
    }

  private:
    static shared::vec4 unorm(const uint8_t* q) {
        return shared::vec4(q[0] / 255.0f, q[1] / 255.0f, q[2] / 255.0f, q[3] / 255.0f);
    }
    // The layer of grid column (gx, gy) that a point at height z takes (shaders/shared/probe_gi.h
    // probeLayerCovers, as the renderer picks it) and its record; nullptr outside the grid, not
    // stored, or without a probe in that column.
    const SectorData* column(int gx, int gy, float z, const ProbeRecord** rec) const {
        const Header& h = file_.header();
        const int n = int(h.settings.sectorProbes);
        if (gx < 0 || gy < 0) return nullptr;
        const int si = gx / n, sj = gy / n;
        if (uint32_t(si) >= h.grid.sectorsX || uint32_t(sj) >= h.grid.sectorsY) return nullptr;
        const int index = h.findSector(si, sj);
        if (index < 0) return nullptr;
        const SectorData& sector = cached(index);
        const size_t p = size_t((gy - sj * n) * n + (gx - si * n));
        const SectorData* chosen = nullptr;
        for (size_t l = 0; l <= sector.layers.size(); ++l) {
            const SectorData& layer = l == 0 ? sector : sector.layers[l - 1];
            if (layer.probes[p].state == ProbeState::Empty) continue;
            chosen = &layer;
            *rec = &layer.probes[p];
            if (shared::probeLayerCovers(z, layer.probes[p].z, h.settings.probeHeight)) break;
        }
        return chosen;
    }
    // Sector `index`, decoded; the least recently used entry makes room when the cache is full.
    // The reference stays valid until the next call (sample() uses it before that).
    const SectorData& cached(int index) const {
        ++clock_;
        auto it = std::find_if(cache_.begin(), cache_.end(),
                               [&](const CacheEntry& c) { return c.index == index; });
        if (it == cache_.end()) {
            SectorData data = file_.readSector(size_t(index)); // may throw: the cache stays as is
            ++reads_;
            if (cache_.size() < settings_.cacheSectors) {
                it = cache_.insert(cache_.end(), CacheEntry{});
            } else {
                it = std::min_element(
                    cache_.begin(), cache_.end(),
                    [](const CacheEntry& a, const CacheEntry& b) { return a.lastUse < b.lastUse; });
            }
            it->data = std::move(data);
            it->index = index;
        }
        it->lastUse = clock_;
        return it->data;
    }
    struct CacheEntry {
        int index = -1;
        uint64_t lastUse = 0;
        SectorData data;
    };
    const File& file_;
    SampleSettings settings_;
    mutable std::vector<CacheEntry> cache_;
    mutable uint64_t clock_ = 0, reads_ = 0;
};

} // namespace meridian::mbake

#endif
