// The .mbake reader and writer. Layout: docs/bake-format.md (every offset there is the one here).
#include "bake/bakefile.h"

#include "core/error.h"
#include "core/file.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace meridian::bake {

namespace {

// Curve identifier stored in the header: 1 = square root (encoding.h).
constexpr uint32_t kEncodingSqrt = 1;
// Bytes of the fixed part of the header, before the times and the strings.
constexpr size_t kFixedHeaderBytes = 140;
constexpr size_t kSectorEntryBytes = 24;
constexpr size_t kProbeRecordBytes = 8;
constexpr uint32_t kMaxSectorProbes = 64;
constexpr uint32_t kMaxStringBytes = 4096;

// Little-endian writer.
class Writer {
  public:
    std::vector<uint8_t> bytes;
    void u8(uint8_t v) { bytes.push_back(v); }
    void u32(uint32_t v) {
        for (int i = 0; i < 4; ++i) bytes.push_back(uint8_t(v >> (8 * i)));
    }
    void i32(int32_t v) { u32(uint32_t(v)); }
    void u64(uint64_t v) {
        for (int i = 0; i < 8; ++i) bytes.push_back(uint8_t(v >> (8 * i)));
    }
    void f32(float v) {
        uint32_t u;
        std::memcpy(&u, &v, 4);
        u32(u);
    }
    void f64(double v) {
        uint64_t u;
        std::memcpy(&u, &v, 8);
        u64(u);
    }
    void raw(const void* p, size_t n) {
        const uint8_t* b = static_cast<const uint8_t*>(p);
        bytes.insert(bytes.end(), b, b + n);
    }
    void putU32At(size_t offset, uint32_t v) {
        for (int i = 0; i < 4; ++i) bytes[offset + i] = uint8_t(v >> (8 * i));
    }
    void putU64At(size_t offset, uint64_t v) {
        for (int i = 0; i < 8; ++i) bytes[offset + i] = uint8_t(v >> (8 * i));
    }
};

// Little-endian reader over a byte range; every read is bounds-checked and names the field.
class Reader {
  public:
    Reader(const uint8_t* data, size_t size, const std::string& what, size_t base = 0)
        : data_(data), size_(size), what_(what), base_(base) {}
    size_t pos() const { return pos_; }
    void need(size_t n, const char* field) const {
        if (size_ - pos_ < n)
            fail("{}: truncated: {} needs {} bytes at offset {}, only {} there", what_, field, n,
                 base_ + pos_, size_ - pos_);
    }
    uint8_t u8(const char* field) {
        need(1, field);
        return data_[pos_++];
    }
    uint32_t u32(const char* field) {
        need(4, field);
        uint32_t v = 0;
        for (int i = 0; i < 4; ++i) v |= uint32_t(data_[pos_ + i]) << (8 * i);
        pos_ += 4;
        return v;
    }
    int32_t i32(const char* field) { return int32_t(u32(field)); }
    uint64_t u64(const char* field) {
        need(8, field);
        uint64_t v = 0;
        for (int i = 0; i < 8; ++i) v |= uint64_t(data_[pos_ + i]) << (8 * i);
        pos_ += 8;
        return v;
    }
    float f32(const char* field) {
        uint32_t u = u32(field);
        float v;
        std::memcpy(&v, &u, 4);
        return v;
    }
    double f64(const char* field) {
        uint64_t u = u64(field);
        double v;
        std::memcpy(&v, &u, 8);
        return v;
    }
    std::string str(size_t n, const char* field) {
        need(n, field);
        std::string s(reinterpret_cast<const char*>(data_ + pos_), n);
        pos_ += n;
        return s;
    }
    void skip(size_t n, const char* field) {
        need(n, field);
        pos_ += n;
    }

  private:
    const uint8_t* data_;
    size_t size_;
    std::string what_;
    size_t base_;
    size_t pos_ = 0;
};

bool sectorLess(ivec2 a, ivec2 b) {
    return a.y != b.y ? a.y < b.y : a.x < b.x;
}

size_t sectorBytes(const BakeSettings& s) {
    return sectorTextureBytes(s.sectorProbes, uint32_t(s.times.size())) +
           size_t(s.sectorProbes) * s.sectorProbes * kProbeRecordBytes;
}

size_t headerBytesFor(const BakeSettings& s, const WorldIdentity& w, size_t sectorCount) {
    size_t n = kFixedHeaderBytes + 4 * s.times.size() + w.kind.size() + w.path.size();
    n = (n + 7) & ~size_t(7);
    return n + sectorCount * kSectorEntryBytes + 4;
}

void checkFinite(float v, const std::string& what, const char* field) {
    if (!std::isfinite(v)) fail("{}: {} is not a finite number", what, field);
}

void parseSectorBlock(const uint8_t* data, size_t size, const BakeHeader& h, size_t index,
                      const std::string& what, Sector* out) {
    const SectorEntry& e = h.sectors[index];
    const uint32_t n = h.settings.sectorProbes;
    const size_t texBytes = sectorTextureBytes(n, uint32_t(h.settings.times.size()));
    if (size != e.bytes) fail("{}: sector ({}, {}): truncated", what, e.index.x, e.index.y);
    uint32_t crc = crc32(std::span<const uint8_t>(data, size));
    if (crc != e.crc)
        fail("{}: sector ({}, {}) is corrupt: CRC-32 {:08x}, the table says {:08x}", what,
             e.index.x, e.index.y, crc, e.crc);
    out->index = e.index;
    out->texture.assign(data, data + texBytes);
    out->probes.resize(size_t(n) * n);
    Reader r(data + texBytes, size - texBytes, what, e.offset + texBytes);
    for (size_t p = 0; p < out->probes.size(); ++p) {
        ProbeInfo& info = out->probes[p];
        info.z = r.f32("probe height");
        uint8_t state = r.u8("probe state");
        info.linkDx = int8_t(r.u8("probe link"));
        info.linkDy = int8_t(r.u8("probe link"));
        r.u8("probe reserved byte");
        if (state > uint8_t(ProbeState::Replaced))
            fail("{}: sector ({}, {}) probe {}: unknown state {}", what, e.index.x, e.index.y, p,
                 state);
        info.state = ProbeState(state);
        if (!std::isfinite(info.z))
            fail("{}: sector ({}, {}) probe {}: height is not finite", what, e.index.x, e.index.y,
                 p);
        if (info.state == ProbeState::Replaced && info.linkDx == 0 && info.linkDy == 0)
            fail("{}: sector ({}, {}) probe {}: replaced probe links to itself", what, e.index.x,
                 e.index.y, p);
    }
}

} // namespace

int Bake::findSector(ivec2 index) const {
    auto it = std::lower_bound(sectors.begin(), sectors.end(), index,
                               [](const Sector& s, ivec2 v) { return sectorLess(s.index, v); });
    if (it == sectors.end() || it->index != index) return -1;
    return int(it - sectors.begin());
}

int BakeHeader::findSector(ivec2 index) const {
    auto it =
        std::lower_bound(sectors.begin(), sectors.end(), index,
                         [](const SectorEntry& s, ivec2 v) { return sectorLess(s.index, v); });
    if (it == sectors.end() || it->index != index) return -1;
    return int(it - sectors.begin());
}

void validateSettings(const BakeSettings& s, const std::string& what) {
    if (!(s.spacing > 0.0f) || !std::isfinite(s.spacing) || s.spacing > 1000.0f)
        fail("{}: spacing {} is out of range (0, 1000] m", what, s.spacing);
    if (s.sectorProbes < 1 || s.sectorProbes > kMaxSectorProbes)
        fail("{}: probes per sector side {} is out of range [1, {}]", what, s.sectorProbes,
             kMaxSectorProbes);
    if (!std::isfinite(s.probeHeight) || s.probeHeight < 0.0f || s.probeHeight > 100.0f)
        fail("{}: probe height {} is out of range [0, 100] m", what, s.probeHeight);
    if (s.faceResolution < 1 || s.faceResolution > 256)
        fail("{}: face resolution {} is out of range [1, 256]", what, s.faceResolution);
    if (!(s.captureDistance > 0.0f) || !std::isfinite(s.captureDistance))
        fail("{}: capture distance {} must be a positive number of metres", what,
             s.captureDistance);
    if (!(s.shadowTexel > 0.0f) || !std::isfinite(s.shadowTexel))
        fail("{}: shadow texel {} must be a positive number of metres", what, s.shadowTexel);
    if (!std::isfinite(s.ambient) || s.ambient < 0.0f)
        fail("{}: ambient {} must be a number >= 0", what, s.ambient);
    if (s.times.empty()) fail("{}: no baked times", what);
    if (s.times.size() > size_t(shared::kMaxBakeTimes))
        fail("{}: {} baked times, at most {}", what, s.times.size(), shared::kMaxBakeTimes);
    for (size_t i = 0; i < s.times.size(); ++i) {
        float t = s.times[i];
        if (!std::isfinite(t) || t < 0.0f || t >= 24.0f)
            fail("{}: baked time {} is outside [0, 24) hours", what, t);
        if (i > 0 && !(t > s.times[i - 1]))
            fail("{}: baked times must be sorted and distinct ({} after {})", what, t,
                 s.times[i - 1]);
    }
}

vec3 columnPosition(const Bake& bake, ivec2 column, float z) {
    float sp = bake.settings.spacing;
    return vec3(bake.grid.origin.x + (float(column.x) + 0.5f) * sp,
                bake.grid.origin.y + (float(column.y) + 0.5f) * sp, z);
}

ProbeIrradiance decodeProbe(const Sector& sector, uint32_t n, uint32_t u, uint32_t v,
                            uint32_t time) {
    ProbeIrradiance out;
    for (uint32_t c = 0; c < 3; ++c) {
        const uint8_t* texel = &sector.texture[sectorTexelOffset(n, u, v, c, time)];
        for (int b = 0; b < 4; ++b) out.basis[b][c] = shared::decodeIrradiance(texel[b]);
    }
    return out;
}

void encodeProbe(Sector& sector, uint32_t n, uint32_t u, uint32_t v, uint32_t time,
                 const ProbeIrradiance& value) {
    for (uint32_t c = 0; c < 3; ++c) {
        uint8_t* texel = &sector.texture[sectorTexelOffset(n, u, v, c, time)];
        for (int b = 0; b < 4; ++b) texel[b] = uint8_t(shared::encodeIrradiance(value.basis[b][c]));
    }
}

shared::TimeBlend blendTimes(const std::vector<float>& times, double hour) {
    float hours[shared::kMaxBakeTimes] = {};
    int count = int(std::min(times.size(), size_t(shared::kMaxBakeTimes)));
    for (int i = 0; i < count; ++i) hours[i] = times[i];
    return shared::timeBlend(hours, count, float(hour));
}

ProbeIrradiance probeAtHour(const Bake& bake, const Sector& sector, uint32_t u, uint32_t v,
                            double hour) {
    shared::TimeBlend tb = blendTimes(bake.settings.times, hour);
    uint32_t n = bake.settings.sectorProbes;
    ProbeIrradiance a = decodeProbe(sector, n, u, v, uint32_t(tb.lo));
    ProbeIrradiance b = decodeProbe(sector, n, u, v, uint32_t(tb.hi));
    ProbeIrradiance out;
    for (int i = 0; i < 4; ++i) out.basis[i] = (1.0f - tb.t) * a.basis[i] + tb.t * b.basis[i];
    return out;
}

ProbeLocation nearestProbe(const Bake& bake, vec3 p) {
    ProbeLocation best;
    float bestD = 0.0f;
    const uint32_t n = bake.settings.sectorProbes;
    for (size_t s = 0; s < bake.sectors.size(); ++s) {
        const Sector& sec = bake.sectors[s];
        for (uint32_t v = 0; v < n; ++v)
            for (uint32_t u = 0; u < n; ++u) {
                const ProbeInfo& info = sec.probes[v * n + u];
                if (info.state == ProbeState::Empty) continue;
                ivec2 col(sec.index.x * int(n) + int(u), sec.index.y * int(n) + int(v));
                vec3 pos = columnPosition(bake, col, info.z);
                vec3 d = pos - p;
                float d2 = glm::dot(d, d);
                // Sectors are sorted by (j, i) and probes by (v, u), so the strict < keeps the
                // first in that order on ties... except across sector rows; compare columns too.
                bool better = best.sector < 0 || d2 < bestD ||
                              (d2 == bestD && (col.y < best.column.y ||
                                               (col.y == best.column.y && col.x < best.column.x)));
                if (better) {
                    best.sector = int(s);
                    best.sectorIndex = sec.index;
                    best.probe = uvec2(u, v);
                    best.column = col;
                    best.position = pos;
                    bestD = d2;
                }
            }
    }
    return best;
}

// ---- serialization ----

std::vector<uint8_t> serializeBake(const Bake& bake) {
    validateSettings(bake.settings, "bake");
    const BakeSettings& s = bake.settings;
    const WorldIdentity& w = bake.world;
    if (w.kind.size() > kMaxStringBytes || w.path.size() > kMaxStringBytes)
        fail("bake: world kind or path longer than {} bytes", kMaxStringBytes);
    const uint32_t n = s.sectorProbes;
    const uint32_t t = uint32_t(s.times.size());
    const size_t secBytes = sectorBytes(s);
    for (size_t i = 0; i < bake.sectors.size(); ++i) {
        const Sector& sec = bake.sectors[i];
        if (sec.texture.size() != sectorTextureBytes(n, t) || sec.probes.size() != size_t(n) * n)
            fail("bake: sector ({}, {}) has the wrong size for {} probes and {} times", sec.index.x,
                 sec.index.y, n, t);
        if (i > 0 && !sectorLess(bake.sectors[i - 1].index, sec.index))
            fail("bake: sectors are not sorted by (j, i) at ({}, {})", sec.index.x, sec.index.y);
        if (sec.index.x < 0 || sec.index.y < 0 || uint32_t(sec.index.x) >= bake.grid.sectorsX ||
            uint32_t(sec.index.y) >= bake.grid.sectorsY)
            fail("bake: sector ({}, {}) is outside the {} x {} sector grid", sec.index.x,
                 sec.index.y, bake.grid.sectorsX, bake.grid.sectorsY);
    }
    const size_t headerBytes = headerBytesFor(s, w, bake.sectors.size());

    Writer out;
    out.bytes.reserve(headerBytes + bake.sectors.size() * secBytes);
    out.raw(kBakeMagic, 8);
    out.u32(kBakeVersion);
    out.u32(uint32_t(headerBytes));
    out.u64(w.contentHash);
    out.u32(w.seed);
    out.f32(w.size);
    out.f64(bake.location.latitudeDeg);
    out.f64(bake.location.longitudeDeg);
    out.f64(bake.location.timezoneHours);
    out.i32(bake.location.year);
    out.i32(bake.location.month);
    out.i32(bake.location.day);
    out.u32(uint32_t(s.placement));
    out.f32(s.spacing);
    out.u32(s.sectorProbes);
    out.f32(s.probeHeight);
    out.u32(s.faceResolution);
    out.f32(s.captureDistance);
    out.f32(s.shadowTexel);
    out.f32(s.ambient);
    out.f32(shared::kIrradianceMax);
    out.u32(kEncodingSqrt);
    out.f32(bake.grid.origin.x);
    out.f32(bake.grid.origin.y);
    out.u32(bake.grid.sectorsX);
    out.u32(bake.grid.sectorsY);
    out.u32(t);
    out.u32(uint32_t(bake.sectors.size()));
    out.u32(uint32_t(w.kind.size()));
    out.u32(uint32_t(w.path.size()));
    for (float time : s.times) out.f32(time);
    out.raw(w.kind.data(), w.kind.size());
    out.raw(w.path.data(), w.path.size());
    while (out.bytes.size() % 8 != 0) out.u8(0);
    const size_t tableStart = out.bytes.size();
    for (size_t i = 0; i < bake.sectors.size(); ++i) {
        out.i32(bake.sectors[i].index.x);
        out.i32(bake.sectors[i].index.y);
        out.u64(headerBytes + i * secBytes);
        out.u32(uint32_t(secBytes));
        out.u32(0); // CRC, filled in below
    }
    const size_t crcAt = out.bytes.size();
    out.u32(0);
    for (const Sector& sec : bake.sectors) {
        size_t start = out.bytes.size();
        out.raw(sec.texture.data(), sec.texture.size());
        for (const ProbeInfo& p : sec.probes) {
            out.f32(p.z);
            out.u8(uint8_t(p.state));
            out.u8(uint8_t(p.linkDx));
            out.u8(uint8_t(p.linkDy));
            out.u8(0);
        }
        uint32_t crc = crc32(std::span<const uint8_t>(out.bytes.data() + start, secBytes));
        size_t entry = tableStart + size_t(&sec - bake.sectors.data()) * kSectorEntryBytes;
        out.putU32At(entry + 20, crc);
    }
    out.putU32At(crcAt, crc32(std::span<const uint8_t>(out.bytes.data(), crcAt)));
    return std::move(out.bytes);
}

void writeBake(const std::filesystem::path& path, const Bake& bake) {
    writeFileAtomic(path, serializeBake(bake));
}

BakeHeader parseBakeHeader(const std::vector<uint8_t>& bytes, const std::string& what) {
    BakeHeader h;
    h.fileBytes = bytes.size();
    if (bytes.empty()) fail("{}: empty file (not a Meridian bake file)", what);
    if (bytes.size() < 8 || std::memcmp(bytes.data(), kBakeMagic, 8) != 0) {
        if (bytes.size() < 8 && std::memcmp(bytes.data(), kBakeMagic, bytes.size()) == 0)
            fail("{}: truncated: {} bytes, the magic alone is 8", what, bytes.size());
        fail("{}: not a Meridian bake file (bad magic; expected \"MRDNBAKE\")", what);
    }
    Reader r(bytes.data(), bytes.size(), what);
    r.skip(8, "magic");
    uint32_t version = r.u32("version");
    if (version != kBakeVersion)
        fail("{}: unsupported bake file version {} (this build reads version {})", what, version,
             kBakeVersion);
    uint32_t headerBytes = r.u32("header size");
    if (headerBytes < kFixedHeaderBytes + 4)
        fail("{}: header size {} is too small", what, headerBytes);
    if (bytes.size() < headerBytes)
        fail("{}: truncated: the header needs {} bytes, the file has {}", what, headerBytes,
             bytes.size());
    uint32_t storedCrc = 0;
    for (int i = 0; i < 4; ++i) storedCrc |= uint32_t(bytes[headerBytes - 4 + i]) << (8 * i);
    uint32_t crc = crc32(std::span<const uint8_t>(bytes.data(), headerBytes - 4));
    if (crc != storedCrc)
        fail("{}: header is corrupt: CRC-32 {:08x}, stored {:08x}", what, crc, storedCrc);

    Reader hr(bytes.data(), headerBytes - 4, what);
    hr.skip(16, "magic, version and header size");
    h.world.contentHash = hr.u64("content hash");
    h.world.seed = hr.u32("town seed");
    h.world.size = hr.f32("town size");
    h.location.latitudeDeg = hr.f64("latitude");
    h.location.longitudeDeg = hr.f64("longitude");
    h.location.timezoneHours = hr.f64("time zone");
    h.location.year = hr.i32("year");
    h.location.month = hr.i32("month");
    h.location.day = hr.i32("day");
    uint32_t placement = hr.u32("placement");
    if (placement > uint32_t(Placement::Grid)) fail("{}: unknown placement {}", what, placement);
    h.settings.placement = Placement(placement);
    h.settings.spacing = hr.f32("spacing");
    h.settings.sectorProbes = hr.u32("probes per sector");
    h.settings.probeHeight = hr.f32("probe height");
    h.settings.faceResolution = hr.u32("face resolution");
    h.settings.captureDistance = hr.f32("capture distance");
    h.settings.shadowTexel = hr.f32("shadow texel");
    h.settings.ambient = hr.f32("ambient");
    float irrMax = hr.f32("irradiance range");
    uint32_t curve = hr.u32("encoding curve");
    if (irrMax != shared::kIrradianceMax || curve != kEncodingSqrt)
        fail("{}: unsupported irradiance encoding (range {}, curve {}); this build reads range {}, "
             "curve {}",
             what, irrMax, curve, shared::kIrradianceMax, kEncodingSqrt);
    h.grid.origin.x = hr.f32("grid origin x");
    h.grid.origin.y = hr.f32("grid origin y");
    checkFinite(h.grid.origin.x, what, "grid origin x");
    checkFinite(h.grid.origin.y, what, "grid origin y");
    h.grid.sectorsX = hr.u32("sectors in x");
    h.grid.sectorsY = hr.u32("sectors in y");
    if (h.grid.sectorsX > 1000000 || h.grid.sectorsY > 1000000)
        fail("{}: sector grid {} x {} is out of range", what, h.grid.sectorsX, h.grid.sectorsY);
    uint32_t times = hr.u32("time count");
    uint32_t sectorCount = hr.u32("sector count");
    uint32_t kindLen = hr.u32("kind length");
    uint32_t pathLen = hr.u32("path length");
    if (times > uint32_t(shared::kMaxBakeTimes))
        fail("{}: {} baked times, at most {}", what, times, shared::kMaxBakeTimes);
    if (kindLen > kMaxStringBytes || pathLen > kMaxStringBytes)
        fail("{}: world kind or path length out of range", what);
    h.settings.times.resize(times);
    for (uint32_t i = 0; i < times; ++i) h.settings.times[i] = hr.f32("baked time");
    h.world.kind = hr.str(kindLen, "world kind");
    h.world.path = hr.str(pathLen, "world path");
    validateSettings(h.settings, what);
    while (hr.pos() % 8 != 0) hr.skip(1, "padding");
    if (size_t(headerBytes) - 4 - hr.pos() != size_t(sectorCount) * kSectorEntryBytes)
        fail("{}: header size {} does not match {} sector table entries", what, headerBytes,
             sectorCount);
    if (uint64_t(sectorCount) > uint64_t(h.grid.sectorsX) * h.grid.sectorsY)
        fail("{}: {} sectors in a {} x {} grid", what, sectorCount, h.grid.sectorsX,
             h.grid.sectorsY);
    const size_t secBytes = sectorBytes(h.settings);
    h.sectors.resize(sectorCount);
    uint64_t expectedOffset = headerBytes;
    for (uint32_t i = 0; i < sectorCount; ++i) {
        SectorEntry& e = h.sectors[i];
        e.index.x = hr.i32("sector index");
        e.index.y = hr.i32("sector index");
        e.offset = hr.u64("sector offset");
        e.bytes = hr.u32("sector size");
        e.crc = hr.u32("sector CRC");
        if (e.index.x < 0 || e.index.y < 0 || uint32_t(e.index.x) >= h.grid.sectorsX ||
            uint32_t(e.index.y) >= h.grid.sectorsY)
            fail("{}: sector ({}, {}) is outside the {} x {} grid", what, e.index.x, e.index.y,
                 h.grid.sectorsX, h.grid.sectorsY);
        if (i > 0 && !sectorLess(h.sectors[i - 1].index, e.index))
            fail("{}: sector table is not sorted by (j, i) at ({}, {})", what, e.index.x,
                 e.index.y);
        if (e.bytes != secBytes)
            fail("{}: sector ({}, {}) has {} bytes, {} expected", what, e.index.x, e.index.y,
                 e.bytes, secBytes);
        if (e.offset != expectedOffset)
            fail("{}: sector ({}, {}) starts at {}, {} expected", what, e.index.x, e.index.y,
                 e.offset, expectedOffset);
        expectedOffset += e.bytes;
    }
    return h;
}

namespace {

// Reads the first bytes of a file: enough for the header whose size it names.
std::vector<uint8_t> readHeaderBytes(std::ifstream& in, uint64_t fileBytes,
                                     const std::string& what) {
    std::vector<uint8_t> bytes(std::min<uint64_t>(fileBytes, 16));
    in.seekg(0);
    if (!bytes.empty() &&
        !in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size())))
        fail("{}: read error", what);
    if (bytes.size() == 16 && std::memcmp(bytes.data(), kBakeMagic, 8) == 0) {
        uint32_t headerBytes = 0;
        for (int i = 0; i < 4; ++i) headerBytes |= uint32_t(bytes[12 + i]) << (8 * i);
        uint64_t want = std::min<uint64_t>(headerBytes, fileBytes);
        if (want > 16) {
            bytes.resize(want);
            if (!in.read(reinterpret_cast<char*>(bytes.data() + 16), std::streamsize(want - 16)))
                fail("{}: read error", what);
        }
    }
    return bytes;
}

} // namespace

BakeHeader readBakeHeader(const std::filesystem::path& path) {
    std::string what = path.string();
    std::ifstream in(path, std::ios::binary);
    if (!in) fail("{}: cannot open", what);
    in.seekg(0, std::ios::end);
    std::streamoff size = in.tellg();
    if (size < 0) fail("{}: cannot read (not a regular file?)", what);
    std::vector<uint8_t> bytes = readHeaderBytes(in, uint64_t(size), what);
    // parseBakeHeader sees only the header bytes; the real file size bounds the sectors.
    BakeHeader h = parseBakeHeader(bytes, what);
    h.fileBytes = uint64_t(size);
    uint64_t end =
        h.sectors.empty() ? bytes.size() : h.sectors.back().offset + h.sectors.back().bytes;
    if (end > h.fileBytes)
        fail("{}: truncated: the sectors end at byte {}, the file has {}", what, end, h.fileBytes);
    return h;
}

Sector readSector(std::ifstream& file, const BakeHeader& header, size_t index,
                  const std::string& what) {
    if (index >= header.sectors.size())
        fail("{}: sector {} does not exist ({} sectors)", what, index, header.sectors.size());
    const SectorEntry& e = header.sectors[index];
    std::vector<uint8_t> bytes(e.bytes);
    file.clear();
    file.seekg(std::streamoff(e.offset));
    if (!file.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size())))
        fail("{}: sector ({}, {}): truncated (cannot read {} bytes at offset {})", what, e.index.x,
             e.index.y, e.bytes, e.offset);
    Sector s;
    parseSectorBlock(bytes.data(), bytes.size(), header, index, what, &s);
    return s;
}

BakeReader::BakeReader(const std::filesystem::path& path)
    : path_(path), header_(readBakeHeader(path)) {
    file_.open(path, std::ios::binary);
    if (!file_) fail("{}: cannot open", path.string());
}

Sector BakeReader::readSector(size_t index) {
    return bake::readSector(file_, header_, index, path_.string());
}

Bake parseBake(const std::vector<uint8_t>& bytes, const std::string& what) {
    BakeHeader h = parseBakeHeader(bytes, what);
    uint64_t end = h.sectors.empty() ? 0 : h.sectors.back().offset + h.sectors.back().bytes;
    if (h.sectors.empty()) {
        uint32_t headerBytes = 0;
        for (int i = 0; i < 4; ++i) headerBytes |= uint32_t(bytes[12 + i]) << (8 * i);
        end = headerBytes;
    }
    if (end > bytes.size())
        fail("{}: truncated: the sectors end at byte {}, the file has {}", what, end, bytes.size());
    if (end < bytes.size())
        fail("{}: {} unexpected bytes after the last sector", what, bytes.size() - end);
    Bake bake;
    bake.settings = h.settings;
    bake.world = h.world;
    bake.location = h.location;
    bake.grid = h.grid;
    bake.sectors.resize(h.sectors.size());
    for (size_t i = 0; i < h.sectors.size(); ++i)
        parseSectorBlock(bytes.data() + h.sectors[i].offset, h.sectors[i].bytes, h, i, what,
                         &bake.sectors[i]);
    return bake;
}

Bake readBake(const std::filesystem::path& path) {
    return parseBake(readFile(path), path.string());
}

} // namespace meridian::bake
