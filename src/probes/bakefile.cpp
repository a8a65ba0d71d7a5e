// The .mbake reader and writer. Layout: docs/bake-format.md (every offset there is the one here).
#include "probes/bakefile.h"

#include "core/error.h"
#include "core/file.h"
#include "meridian/mbake.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

namespace meridian::probes {

namespace {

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

bool sectorLess(ivec2 a, ivec2 b) {
    return a.y != b.y ? a.y < b.y : a.x < b.x;
}

size_t sectorBytes(const BakeSettings& s) {
    return sectorTextureBytes(s.sectorProbes, uint32_t(s.times.size())) +
           size_t(s.sectorProbes) * s.sectorProbes * mbake::kProbeRecordBytes;
}

// mbake.h reports with its own exception type; the program's is meridian::Error.
template <typename F>
auto guarded(F&& f) -> decltype(f()) {
    try {
        return f();
    } catch (const mbake::Error& e) {
        throw Error(e.what());
    }
}

BakeHeader fromMbake(const mbake::Header& m) {
    BakeHeader h;
    h.settings = m.settings; // one type: every field
    h.world.kind = m.world.kind;
    h.world.path = m.world.path;
    h.world.seed = m.world.seed;
    h.world.size = m.world.size;
    h.world.contentHash = m.world.contentHash;
    h.location.latitudeDeg = m.location.latitudeDeg;
    h.location.longitudeDeg = m.location.longitudeDeg;
    h.location.timezoneHours = m.location.timezoneHours;
    h.location.year = m.location.year;
    h.location.month = m.location.month;
    h.location.day = m.location.day;
    h.grid.origin = vec2(m.grid.originX, m.grid.originY);
    h.grid.sectorsX = m.grid.sectorsX;
    h.grid.sectorsY = m.grid.sectorsY;
    for (const mbake::TimeLight& l : m.lights) {
        BakedLight b;
        b.direction = vec3(l.direction[0], l.direction[1], l.direction[2]);
        b.kind = LightKind(uint32_t(l.kind));
        b.intensityScale = l.intensityScale;
        b.sunWeight = l.sunWeight;
        h.lights.push_back(b);
    }
    for (const mbake::SectorEntry& e : m.sectors)
        h.sectors.push_back(SectorEntry{ivec2(e.i, e.j), e.offset, e.bytes, e.crc});
    h.fileBytes = m.fileBytes;
    h.hasWorldAo = m.section(mbake::kTagWorldAo) != nullptr;
    h.hasRainMap = m.section(mbake::kTagRain) != nullptr;
    h.hasSky = m.hasSky();
    return h;
}

Sector fromMbake(const mbake::SectorData& d) {
    Sector s;
    s.index = ivec2(d.i, d.j);
    s.texture = d.texture;
    s.scales = d.scales;
    s.skyScales = d.skyScales;
    s.skyTexture = d.skyTexture;
    s.probes.resize(d.probes.size());
    for (size_t i = 0; i < d.probes.size(); ++i)
        s.probes[i] = ProbeInfo{d.probes[i].z, ProbeState(uint8_t(d.probes[i].state)),
                                d.probes[i].linkDx, d.probes[i].linkDy};
    for (const mbake::SectorData& l : d.layers) s.layers.push_back(fromMbake(l));
    return s;
}

HeightField channelOf(const mbake::HeightGrid& g, uint32_t channel) {
    HeightField f;
    f.width = g.width;
    f.height = g.height;
    f.origin = vec2(g.originX, g.originY);
    f.texelSize = g.texelSize;
    f.minZ = g.minZ;
    f.heights.resize(size_t(g.width) * g.height);
    for (size_t i = 0; i < f.heights.size(); ++i) f.heights[i] = g.values[i * g.channels + channel];
    return f;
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
    guarded([&] { mbake::validateSettings(s, what); });
}

std::vector<BakedLight> lightsFor(const GeoLocation& location, const std::vector<float>& times) {
    std::vector<BakedLight> out;
    for (float hour : times) {
        const MainLight ml = mainLight(location, hour);
        BakedLight l;
        l.direction = ml.direction;
        // The night light is the moon while it is up, else the stand-in (core/sun.h).
        l.kind = ml.isSun                                              ? LightKind::Sun
                 : ml.moon.elevationDeg > MainLightModel::kMoonDownDeg ? LightKind::Moon
                                                                       : LightKind::StandIn;
        l.intensityScale = ml.intensityScale;
        l.sunWeight = ml.sunWeight;
        out.push_back(l);
    }
    return out;
}

vec3 columnPosition(const Bake& bake, ivec2 column, float z) {
    float sp = bake.settings.spacing;
    return vec3(bake.grid.origin.x + (float(column.x) + 0.5f) * sp,
                bake.grid.origin.y + (float(column.y) + 0.5f) * sp, z);
}

ProbeIrradiance decodeProbe(const Sector& sector, uint32_t n, uint32_t u, uint32_t v,
                            uint32_t time) {
    ProbeIrradiance out;
    const float scale = sector.scales[size_t(v) * n + u];
    for (uint32_t c = 0; c < 3; ++c) {
        const uint8_t* texel = &sector.texture[sectorTexelOffset(n, u, v, c, time)];
        for (int b = 0; b < 4; ++b)
            out.basis[b][c] = shared::decodeIrradianceScaled(texel[b], scale);
    }
    return out;
}

namespace {

// A scale rounded up to a float with 8 mantissa bits, at most `top` (probeScale says why).
float roundScaleUp(float m, float top) {
    m = std::min(m, top);
    // Rounded up to a float with 8 mantissa bits (a relative step of 1/256, finer than one code
    // step at the top, 3/255): the bake's sums can differ in their last bits between a full bake
    // and a partial rebake of the same world, which the 8-bit texels hide, and the scale must
    // hide it too. The largest value still encodes to 255 (cbrt(255/256) * 255 > 254.5).
    uint32_t bits;
    std::memcpy(&bits, &m, 4);
    if (bits & 0x7FFFu) bits = (bits | 0x7FFFu) + 1u;
    std::memcpy(&m, &bits, 4);
    return std::min(m, top);
}

} // namespace

float probeScale(const ProbeIrradiance* values, size_t times) {
    float m = 0.0f;
    for (size_t t = 0; t < times; ++t)
        for (const vec3& b : values[t].basis) m = std::max({m, b.x, b.y, b.z});
    // Values above the range clamp, as they did with the seed's curve (and NaN encodes 0).
    return roundScaleUp(m, shared::kIrradianceMax);
}

float skySetScale(const ProbeIrradiance& sky) {
    float m = 0.0f;
    for (const vec3& b : sky.basis) m = std::max({m, b.x, b.y, b.z});
    return roundScaleUp(m, shared::kSkyScaleMax);
}

void encodeProbeSky(Sector& sector, uint32_t n, uint32_t u, uint32_t v,
                    const ProbeIrradiance& sky) {
    if (!sector.hasSky()) return;
    const float scale = skySetScale(sky);
    sector.skyScales[size_t(v) * n + u] = scale;
    for (uint32_t c = 0; c < 3; ++c) {
        uint8_t* texel = &sector.skyTexture[sectorTexelOffset(n, u, v, c, 0)];
        for (int b = 0; b < 4; ++b)
            texel[b] = uint8_t(shared::encodeIrradianceScaled(sky.basis[b][c], scale));
    }
}

ProbeIrradiance decodeProbeSky(const Sector& sector, uint32_t n, uint32_t u, uint32_t v) {
    ProbeIrradiance out;
    if (!sector.hasSky()) return out;
    const float scale = sector.skyScales[size_t(v) * n + u];
    for (uint32_t c = 0; c < 3; ++c) {
        const uint8_t* texel = &sector.skyTexture[sectorTexelOffset(n, u, v, c, 0)];
        for (int b = 0; b < 4; ++b)
            out.basis[b][c] = shared::decodeIrradianceScaled(texel[b], scale);
    }
    return out;
}

void copyProbeData(Sector& to, uint32_t u, uint32_t v, const Sector& from, uint32_t su, uint32_t sv,
                   uint32_t n, uint32_t times) {
    for (uint32_t t = 0; t < times; ++t)
        for (uint32_t c = 0; c < 3; ++c)
            std::copy_n(&from.texture[sectorTexelOffset(n, su, sv, c, t)], 4,
                        &to.texture[sectorTexelOffset(n, u, v, c, t)]);
    to.scales[v * n + u] = from.scales[sv * n + su];
    if (!to.hasSky() || !from.hasSky()) return;
    for (uint32_t c = 0; c < 3; ++c)
        std::copy_n(&from.skyTexture[sectorTexelOffset(n, su, sv, c, 0)], 4,
                    &to.skyTexture[sectorTexelOffset(n, u, v, c, 0)]);
    to.skyScales[v * n + u] = from.skyScales[sv * n + su];
}

void encodeProbe(Sector& sector, uint32_t n, uint32_t u, uint32_t v, const ProbeIrradiance* values,
                 size_t times) {
    // The decoded largest value is M (q = 255) exactly, so a decoded probe re-encodes with the
    // same scale, and encode(decode(q)) == q at that scale (tests/bake/test_encoding.cpp).
    const float scale = probeScale(values, times);
    sector.scales[size_t(v) * n + u] = scale;
    for (size_t t = 0; t < times; ++t)
        for (uint32_t c = 0; c < 3; ++c) {
            uint8_t* texel = &sector.texture[sectorTexelOffset(n, u, v, c, uint32_t(t))];
            for (int b = 0; b < 4; ++b)
                texel[b] = uint8_t(shared::encodeIrradianceScaled(values[t].basis[b][c], scale));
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

// ---- Writing (docs/bake-format.md: the layout mbake.h reads) ----

namespace {

std::vector<uint8_t> infoSection(const Bake& bake) {
    const BakeSettings& s = bake.settings;
    const WorldIdentity& w = bake.world;
    Writer out;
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
    out.f32(s.irradianceMax); // validateSettings: 2, the range of shaders/shared/encoding.h
    out.u32(s.encodingCurve); // 2, scaled cube (mbake::kEncodingScaledCube)
    out.u32(s.bounces);
    out.u32(s.basis); // 0: the 4 directions of shaders/shared/basis.h
    out.f32(bake.grid.origin.x);
    out.f32(bake.grid.origin.y);
    out.u32(bake.grid.sectorsX);
    out.u32(bake.grid.sectorsY);
    out.u32(uint32_t(s.times.size()));
    out.u32(uint32_t(w.kind.size()));
    out.u32(uint32_t(w.path.size()));
    for (int i = 0; i < 5; ++i) out.u32(0); // reserved
    for (float time : s.times) out.f32(time);
    out.raw(w.kind.data(), w.kind.size());
    out.raw(w.path.data(), w.path.size());
    return std::move(out.bytes);
}

std::vector<uint8_t> lightSection(const Bake& bake) {
    const std::vector<BakedLight> lights =
        bake.lights.empty() ? lightsFor(bake.location, bake.settings.times) : bake.lights;
    if (lights.size() != bake.settings.times.size())
        fail("bake: {} main lights for {} baked times", lights.size(), bake.settings.times.size());
    Writer out;
    for (size_t t = 0; t < lights.size(); ++t) {
        out.f32(bake.settings.times[t]);
        out.f32(lights[t].direction.x);
        out.f32(lights[t].direction.y);
        out.f32(lights[t].direction.z);
        out.u32(uint32_t(lights[t].kind));
        out.f32(lights[t].intensityScale);
        out.f32(lights[t].sunWeight);
        out.u32(0);
    }
    return std::move(out.bytes);
}

// A height-map section: header, then width x height x channels f32, channels interleaved.
// A partial bake's mark (docs/bake-format.md, "SHRD"). The hashes are made here from the bake's
// own INFO bytes, so that every part of one bake carries the same ones.
constexpr uint32_t kTagShard = mbake::tag("SHRD");
constexpr size_t kShardFixedBytes = 32;
constexpr uint32_t kMaxShards = 65536;

uint64_t shardSettingsHash(const std::vector<uint8_t>& info) {
    return fnv1a64(std::span<const uint8_t>(info.data() + 8, info.size() - 8));
}

std::vector<uint8_t> shardSection(const ShardInfo& shard, const Bake& bake,
                                  const std::vector<uint8_t>& info) {
    if (!(shard.count >= 1 && shard.count <= kMaxShards && shard.index < shard.count))
        fail("bake: shard {} of {} is not I of N with 0 <= I < N <= {}", shard.index, shard.count,
             kMaxShards);
    Writer w;
    w.u32(shard.index);
    w.u32(shard.count);
    w.u64(bake.world.contentHash);
    w.u64(shardSettingsHash(info));
    w.u32(uint32_t(shard.sectors.size()));
    w.u32(0);
    for (size_t k = 0; k < shard.sectors.size(); ++k) {
        const ivec2 s = shard.sectors[k];
        if (k > 0 && !sectorLess(shard.sectors[k - 1], s))
            fail("bake: shard sectors are not sorted by (j, i) at ({}, {})", s.x, s.y);
        w.i32(s.x);
        w.i32(s.y);
    }
    return std::move(w.bytes);
}

std::vector<uint8_t> gridSection(std::initializer_list<const HeightField*> channels,
                                 const char* what) {
    const HeightField& g = **channels.begin();
    for (const HeightField* c : channels)
        if (c->width != g.width || c->height != g.height ||
            c->heights.size() != size_t(g.width) * g.height)
            fail("bake: the {} maps do not share one grid", what);
    Writer out;
    out.u32(g.width);
    out.u32(g.height);
    out.u32(uint32_t(channels.size()));
    out.f32(g.origin.x);
    out.f32(g.origin.y);
    out.f32(g.texelSize);
    out.f32(g.minZ);
    out.u32(0);
    for (size_t i = 0; i < g.heights.size(); ++i)
        for (const HeightField* c : channels) out.f32(c->heights[i]);
    return std::move(out.bytes);
}

// PSCL: per stored sector, in table order, N * N f32 scales and the CRC-32 of those bytes (a
// streaming reader reads one sector's block, so each block carries its own CRC).
std::vector<uint8_t> scaleSection(const Bake& bake) {
    Writer out;
    for (const Sector& sec : bake.sectors) {
        const size_t start = out.bytes.size();
        for (size_t p = 0; p < sec.scales.size(); ++p) {
            const float m = sec.scales[p];
            if (!(m >= 0.0f && m <= shared::kIrradianceMax) ||
                (sec.probes[p].state == ProbeState::Empty && m != 0.0f))
                fail("bake: sector ({}, {}) probe {}: encoding scale {} is not valid", sec.index.x,
                     sec.index.y, p, m);
            out.f32(m);
        }
        out.u32(
            crc32(std::span<const uint8_t>(out.bytes.data() + start, out.bytes.size() - start)));
    }
    return std::move(out.bytes);
}

// SKYS: per stored sector, in table order, N * N f32 sky scales, the (3N) x N RGBA8 sky texels
// and the CRC-32 of those bytes; empty (no section) when no sector holds sky sets.
std::vector<uint8_t> skySection(const Bake& bake) {
    const uint32_t n = bake.settings.sectorProbes;
    size_t with = 0;
    for (const Sector& sec : bake.sectors) with += sec.hasSky() ? 1 : 0;
    if (with == 0) return {};
    Writer out;
    for (const Sector& sec : bake.sectors) {
        if (!sec.hasSky() || sec.skyScales.size() != size_t(n) * n ||
            sec.skyTexture.size() != skyTextureBytes(n))
            fail("bake: sector ({}, {}) has no sky set of {} x {} probes, other sectors have one",
                 sec.index.x, sec.index.y, n, n);
        const size_t start = out.bytes.size();
        for (size_t p = 0; p < sec.skyScales.size(); ++p) {
            const float m = sec.skyScales[p];
            if (!(m >= 0.0f && m <= shared::kSkyScaleMax) ||
                (sec.probes[p].state == ProbeState::Empty && m != 0.0f))
                fail("bake: sector ({}, {}) probe {}: sky scale {} is not valid", sec.index.x,
                     sec.index.y, p, m);
            out.f32(m);
        }
        out.raw(sec.skyTexture.data(), sec.skyTexture.size());
        out.u32(
            crc32(std::span<const uint8_t>(out.bytes.data() + start, out.bytes.size() - start)));
    }
    return std::move(out.bytes);
}

size_t align8(size_t n) {
    return (n + 7) & ~size_t(7);
}

// One sector block as SDAT holds it: the texture, then the N * N probe records.
void putSectorBlock(Writer& out, const Sector& sec) {
    out.raw(sec.texture.data(), sec.texture.size());
    for (const ProbeInfo& p : sec.probes) {
        out.f32(p.z);
        out.u8(uint8_t(p.state));
        out.u8(uint8_t(p.linkDx));
        out.u8(uint8_t(p.linkDy));
        out.u8(0);
    }
}

// LAYR (docs/bake-format.md, "LAYR"): K, the sectors with extra layers and their blocks, each
// block a sector block, its N * N scales and the CRC-32 of both (one block is read at a time).
std::vector<uint8_t> layerSection(const Bake& bake) {
    const uint32_t k = bake.settings.layers;
    Writer table, blocks;
    uint32_t sectors = 0, count = 0;
    for (const Sector& sec : bake.sectors) {
        if (sec.layers.empty()) continue;
        if (sec.layers.size() >= k)
            fail("bake: sector ({}, {}) has {} extra layers, at most {}", sec.index.x, sec.index.y,
                 sec.layers.size(), k - 1);
        table.i32(sec.index.x);
        table.i32(sec.index.y);
        table.u32(uint32_t(sec.layers.size()));
        table.u32(count);
        for (const Sector& layer : sec.layers) {
            if (layer.texture.size() != sec.texture.size() ||
                layer.probes.size() != sec.probes.size() ||
                layer.scales.size() != sec.probes.size())
                fail("bake: sector ({}, {}): a layer has the wrong size", sec.index.x, sec.index.y);
            const size_t start = blocks.bytes.size();
            putSectorBlock(blocks, layer);
            for (size_t p = 0; p < layer.scales.size(); ++p) {
                if (layer.probes[p].state == ProbeState::Replaced ||
                    (layer.probes[p].state == ProbeState::Empty && layer.scales[p] != 0.0f))
                    fail("bake: sector ({}, {}) layer probe {} is not valid", sec.index.x,
                         sec.index.y, p);
                blocks.f32(layer.scales[p]);
            }
            blocks.u32(crc32(std::span<const uint8_t>(blocks.bytes.data() + start,
                                                      blocks.bytes.size() - start)));
            ++count;
        }
        ++sectors;
    }
    Writer out;
    out.u32(k);
    out.u32(sectors);
    out.u32(count);
    out.u32(crc32(std::span<const uint8_t>(table.bytes)));
    out.raw(table.bytes.data(), table.bytes.size());
    out.raw(blocks.bytes.data(), blocks.bytes.size());
    return std::move(out.bytes);
}

} // namespace

std::vector<uint8_t> serializeBake(const Bake& bake) {
    validateSettings(bake.settings, "bake");
    const BakeSettings& s = bake.settings;
    const WorldIdentity& w = bake.world;
    if (w.kind.size() > mbake::kMaxStringBytes || w.path.size() > mbake::kMaxStringBytes)
        fail("bake: world kind or path longer than {} bytes", mbake::kMaxStringBytes);
    const uint32_t n = s.sectorProbes;
    const uint32_t t = uint32_t(s.times.size());
    const size_t secBytes = sectorBytes(s);
    for (size_t i = 0; i < bake.sectors.size(); ++i) {
        const Sector& sec = bake.sectors[i];
        if (sec.texture.size() != sectorTextureBytes(n, t) || sec.probes.size() != size_t(n) * n ||
            sec.scales.size() != size_t(n) * n)
            fail("bake: sector ({}, {}) has the wrong size for {} probes and {} times", sec.index.x,
                 sec.index.y, n, t);
        if (i > 0 && !sectorLess(bake.sectors[i - 1].index, sec.index))
            fail("bake: sectors are not sorted by (j, i) at ({}, {})", sec.index.x, sec.index.y);
        if (sec.index.x < 0 || sec.index.y < 0 || uint32_t(sec.index.x) >= bake.grid.sectorsX ||
            uint32_t(sec.index.y) >= bake.grid.sectorsY)
            fail("bake: sector ({}, {}) is outside the {} x {} sector grid", sec.index.x,
                 sec.index.y, bake.grid.sectorsX, bake.grid.sectorsY);
    }

    struct Part {
        uint32_t tag;
        uint32_t flags;
        std::vector<uint8_t> bytes;
        uint64_t offset = 0;
        uint64_t size = 0;
    };
    std::vector<Part> parts;
    parts.push_back({mbake::kTagInfo, mbake::kSectionRequired, infoSection(bake)});
    parts.push_back({mbake::kTagLights, mbake::kSectionRequired, lightSection(bake)});
    parts.push_back({mbake::kTagSectors, mbake::kSectionRequired, {}});
    parts.push_back({mbake::kTagData, mbake::kSectionRequired, {}});
    // Required: the texels mean nothing without their probes' scales.
    parts.push_back({mbake::kTagScales, mbake::kSectionRequired, scaleSection(bake)});
    // Optional: an engine that does not know it lights with its own sky term.
    if (std::vector<uint8_t> sky = skySection(bake); !sky.empty())
        parts.push_back({mbake::kTagSky, 0, std::move(sky)});
    if (!bake.maps.aoBlurred.heights.empty())
        parts.push_back({mbake::kTagWorldAo, 0,
                         gridSection({&bake.maps.aoBlurred, &bake.maps.aoTop}, "world-AO")});
    if (!bake.maps.rain.heights.empty())
        parts.push_back({mbake::kTagRain, 0, gridSection({&bake.maps.rain}, "rain")});
    // Optional: a reader that skips it evaluates layer 0, the 2.5D bake. K = 1 writes none.
    if (s.layers > 1)
        parts.push_back({mbake::kTagLayers, 0, layerSection(bake)});
    else
        for (const Sector& sec : bake.sectors)
            if (!sec.layers.empty())
                fail("bake: sector ({}, {}) has layers in a bake of one layer", sec.index.x,
                     sec.index.y);
    if (bake.shard)
        parts.push_back({kTagShard, 0, shardSection(*bake.shard, bake, parts[0].bytes)});
    parts[2].size = bake.sectors.size() * mbake::kSectorEntryBytes;
    parts[3].size = bake.sectors.size() * secBytes;
    const size_t headerBytes =
        mbake::kFixedHeaderBytes + parts.size() * mbake::kSectionEntryBytes + 4;
    uint64_t at = align8(headerBytes);
    for (Part& p : parts) {
        if (p.tag != mbake::kTagSectors && p.tag != mbake::kTagData) p.size = p.bytes.size();
        p.offset = at;
        at = align8(at + p.size);
    }
    const uint64_t fileBytes = parts.back().offset + parts.back().size;

    // The sector table and blocks (the table holds each block's CRC).
    Writer data;
    data.bytes.reserve(parts[3].size);
    Writer table;
    for (const Sector& sec : bake.sectors) {
        const size_t start = data.bytes.size();
        putSectorBlock(data, sec);
        table.i32(sec.index.x);
        table.i32(sec.index.y);
        table.u64(parts[3].offset + start);
        table.u32(uint32_t(secBytes));
        table.u32(crc32(std::span<const uint8_t>(data.bytes.data() + start, secBytes)));
    }
    parts[2].bytes = std::move(table.bytes);
    parts[3].bytes = std::move(data.bytes);

    Writer out;
    out.bytes.reserve(size_t(fileBytes));
    out.raw(kBakeMagic, 8);
    out.u32(kBakeVersion);
    out.u32(uint32_t(headerBytes));
    out.u64(fileBytes);
    out.u32(uint32_t(parts.size()));
    out.u32(0);
    for (const Part& p : parts) {
        out.u32(p.tag);
        out.u32(p.flags);
        out.u64(p.offset);
        out.u64(p.size);
        // SDAT's blocks are covered by their own CRCs in STAB, PSCL's, SKYS's and LAYR's by the CRC
        // after each block (a streaming reader never reads the whole section); their directory
        // CRC is 0.
        const bool blocks = p.tag == mbake::kTagData || p.tag == mbake::kTagScales ||
                            p.tag == mbake::kTagSky || p.tag == mbake::kTagLayers;
        out.u32(blocks ? 0u : crc32(std::span<const uint8_t>(p.bytes)));
        out.u32(0);
    }
    out.u32(crc32(std::span<const uint8_t>(out.bytes.data(), out.bytes.size())));
    for (const Part& p : parts) {
        while (out.bytes.size() < p.offset) out.u8(0);
        out.raw(p.bytes.data(), p.bytes.size());
    }
    return std::move(out.bytes);
}

void writeBake(const std::filesystem::path& path, const Bake& bake) {
    writeFileAtomic(path, serializeBake(bake));
}

// ---- Reading: through mbake.h ----

struct BakeReaderFile {
    mbake::File file;
};

BakeReader::BakeReader(const std::filesystem::path& path) : name_(path.string()) {
    guarded([&] {
        file_ = std::make_unique<BakeReaderFile>(BakeReaderFile{mbake::File::open(name_)});
        return 0;
    });
    header_ = fromMbake(file_->file.header());
}

BakeReader::BakeReader(std::vector<uint8_t> bytes, const std::string& what)
    : name_(what), memory_(std::move(bytes)) {
    guarded([&] {
        file_ = std::make_unique<BakeReaderFile>(
            BakeReaderFile{mbake::File::openMemory(memory_.data(), memory_.size(), name_)});
        return 0;
    });
    header_ = fromMbake(file_->file.header());
}

BakeReader::~BakeReader() = default;
BakeReader::BakeReader(BakeReader&&) noexcept = default;

Sector BakeReader::readSector(size_t index) const {
    return guarded([&] { return fromMbake(file_->file.readSector(index)); });
}

void BakeReader::verifySectors() const {
    guarded([&] {
        file_->file.verifyAllSectors();
        return 0;
    });
}

WorldMaps BakeReader::readMaps() const {
    return guarded([&] {
        WorldMaps maps;
        mbake::HeightGrid g;
        if (file_->file.readGrid(mbake::kTagWorldAo, &g)) {
            if (g.channels != 2) throw mbake::Error(name_ + ": section WAOM needs 2 channels");
            maps.aoBlurred = channelOf(g, 0);
            maps.aoTop = channelOf(g, 1);
        }
        if (file_->file.readGrid(mbake::kTagRain, &g)) {
            if (g.channels != 1) throw mbake::Error(name_ + ": section RAIN needs 1 channel");
            maps.rain = channelOf(g, 0);
        }
        return maps;
    });
}

std::optional<ShardInfo> BakeReader::readShard() const {
    const mbake::Header& h = file_->file.header();
    const mbake::Section* sec = h.section(kTagShard);
    if (!sec) return std::nullopt;
    const std::string what = name_ + ": section SHRD";
    const uint64_t maxBytes = kShardFixedBytes + 8 * uint64_t(h.grid.sectorsX) * h.grid.sectorsY;
    if (sec->bytes < kShardFixedBytes || sec->bytes > maxBytes ||
        (sec->bytes - kShardFixedBytes) % 8)
        fail("{} has {} bytes, not 32 + 8 per sector of the {} x {} grid", what, sec->bytes,
             h.grid.sectorsX, h.grid.sectorsY);
    std::vector<uint8_t> bytes(size_t(sec->bytes));
    if (!memory_.empty()) {
        std::memcpy(bytes.data(), memory_.data() + sec->offset, bytes.size());
    } else {
        std::ifstream in(name_, std::ios::binary);
        in.seekg(std::streamoff(sec->offset));
        if (!in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size())))
            fail("{}: cannot be read", what);
    }
    if (crc32(std::span<const uint8_t>(bytes)) != sec->crc)
        fail("{} is corrupt: its CRC-32 is not the directory's", what);
    auto u32At = [&](size_t o) {
        uint32_t v = 0;
        for (int i = 0; i < 4; ++i) v |= uint32_t(bytes[o + size_t(i)]) << (8 * i);
        return v;
    };
    auto u64At = [&](size_t o) { return uint64_t(u32At(o)) | (uint64_t(u32At(o + 4)) << 32); };
    ShardInfo s;
    s.index = u32At(0);
    s.count = u32At(4);
    s.worldHash = u64At(8);
    s.settingsHash = u64At(16);
    const uint32_t count = u32At(24);
    if (!(s.count >= 1 && s.count <= kMaxShards && s.index < s.count))
        fail("{}: shard {} of {} is not I of N with 0 <= I < N <= {}", what, s.index, s.count,
             kMaxShards);
    if (s.worldHash != h.world.contentHash)
        fail("{}: world hash {:016x} is not the INFO content hash {:016x}", what, s.worldHash,
             h.world.contentHash);
    if (u32At(28) != 0) fail("{}: reserved field is not 0", what);
    if (uint64_t(count) * 8 + kShardFixedBytes != sec->bytes)
        fail("{}: holds {} sectors in {} bytes", what, count, sec->bytes);
    for (uint32_t k = 0; k < count; ++k) {
        const ivec2 c(int32_t(u32At(32 + 8 * size_t(k))), int32_t(u32At(36 + 8 * size_t(k))));
        if (c.x < 0 || c.y < 0 || uint32_t(c.x) >= h.grid.sectorsX ||
            uint32_t(c.y) >= h.grid.sectorsY)
            fail("{}: sector ({}, {}) is outside the {} x {} grid", what, c.x, c.y, h.grid.sectorsX,
                 h.grid.sectorsY);
        if (k > 0 && !sectorLess(s.sectors.back(), c))
            fail("{}: sectors are not sorted by (j, i) at ({}, {})", what, c.x, c.y);
        s.sectors.push_back(c);
    }
    for (const mbake::SectorEntry& e : h.sectors)
        if (!std::binary_search(s.sectors.begin(), s.sectors.end(), ivec2(e.i, e.j), sectorLess))
            fail("{}: stored sector ({}, {}) is not one of the shard's", what, e.i, e.j);
    return s;
}

std::optional<ShardInfo> readShardInfo(const std::filesystem::path& path) {
    return BakeReader(path).readShard();
}

BakeHeader readBakeHeader(const std::filesystem::path& path) {
    return BakeReader(path).header();
}

BakeHeader parseBakeHeader(const std::vector<uint8_t>& bytes, const std::string& what) {
    return BakeReader(bytes, what).header();
}

namespace {

Bake readAll(const BakeReader& reader) {
    const BakeHeader& h = reader.header();
    Bake bake;
    bake.settings = h.settings;
    bake.world = h.world;
    bake.location = h.location;
    bake.grid = h.grid;
    bake.lights = h.lights;
    bake.sectors.reserve(h.sectors.size());
    for (size_t i = 0; i < h.sectors.size(); ++i) bake.sectors.push_back(reader.readSector(i));
    bake.maps = reader.readMaps();
    bake.shard = reader.readShard();
    return bake;
}

} // namespace

Bake parseBake(const std::vector<uint8_t>& bytes, const std::string& what) {
    return readAll(BakeReader(bytes, what));
}

Bake readBake(const std::filesystem::path& path) {
    return readAll(BakeReader(path));
}

} // namespace meridian::probes
