// The bake in memory and the .mbake file (format version 2; docs/bake-format.md documents the file
// byte by byte). Reading goes through include/meridian/mbake.h, the one reader of the format (the
// engine header); this module converts to the program's types and writes files.
//
// A bake is a grid of probe columns (spacing `settings.spacing`, up to settings.layers probes per
// column on different walkable levels: layer 0 here, the others in Sector::layers) cut into
// sectors of N x N columns (N = settings.sectorProbes, default 16). Each stored sector holds one
// RGBA8 texture of (3N) x (T*N) texels (48 x 128 for N = 16 and T = 8 baked times), laid out as
// docs/bake-format.md, "SDAT" says:
//   x = probe_u * 3 + channel   (channel 0 = red, 1 = green, 2 = blue)
//   y = time * N + probe_v
//   texel RGBA = that colour channel of the irradiance in basis directions 0, 1, 2, 3
//                (shaders/shared/basis.h), 8-bit encoded relative to the probe's scale M
//                (shaders/shared/encoding.h encodeIrradianceScaled: E = M (q / 255)^3).
// Rows are stored from y = 0 upwards, 4 bytes per texel, no padding. Beside the texture, one
// ProbeInfo per column (height and state) and one scale per column (the file's PSCL section).
//
// Probe (u, v) of sector (i, j) is the grid column (gx, gy) = (i*N + u, j*N + v), centred at
//   x = grid.origin.x + (gx + 0.5) * spacing,  y = grid.origin.y + (gy + 0.5) * spacing,
// at the height ProbeInfo::z.
#pragma once

#include "core/heightfield.h"
#include "core/math.h"
#include "core/sun.h"
#include "core/world.h"
#include "meridian/mbake.h"
#include "shaders/shared/encoding.h"

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace meridian::probes {

// "MRDNBAKE" followed by version 2 (docs/bake-format.md).
inline constexpr char kBakeMagic[8] = {'M', 'R', 'D', 'N', 'B', 'A', 'K', 'E'};
inline constexpr uint32_t kBakeVersion = 2;

// Navmesh (default): grid columns kept only over the reachable navmesh; Grid: every column with a
// surface gets a probe at its highest free spot. The file's type (mbake.h), so no conversion.
using Placement = mbake::Placement;

// What the bake was made with: the file's settings type itself (mbake::Settings: placement,
// spacing, N, probe height, face resolution, capture distance, shadow texel, ambient, encoding,
// bounces, basis, times), so that reading and writing carry every field and a new setting cannot
// be left out of a conversion. Only the default baked hours differ (a reader's Settings start
// empty). Defaults and their reasons: docs/baker.md. A new setting goes into mbake::Settings
// (and the INFO section), never here: the static_assert below keeps this type field-free.
struct BakeSettings : mbake::Settings {
    BakeSettings() { times = {0.0f, 3.0f, 6.0f, 9.0f, 12.0f, 15.0f, 18.0f, 21.0f}; }
    BakeSettings(const mbake::Settings& s) : mbake::Settings(s) {} // implicit: the same fields
};
static_assert(sizeof(BakeSettings) == sizeof(mbake::Settings),
              "BakeSettings adds no field: put new settings into mbake::Settings");

// What lights the world at one baked time (the file's LITE section): the renderer and an engine
// de-normalize the probes by the weather's main-light colour x intensity x intensityScale.
enum class LightKind : uint32_t { Sun = 0, Moon = 1, StandIn = 2, Other = 3 };
struct BakedLight {
    vec3 direction{0.0f, 0.0f, 1.0f}; // unit, towards the light
    LightKind kind = LightKind::Sun;
    float intensityScale = 1.0f; // core/sun.h MainLight::intensityScale at that hour
    float sunWeight = 1.0f;      // core/sun.h MainLight::sunWeight
};

// The main light of each of `times` for a place and date (core/sun.h mainLight).
std::vector<BakedLight> lightsFor(const GeoLocation& location, const std::vector<float>& times);

// The world's top-down maps that the renderer uploads (docs/heightfield.md): world AO's blurred
// height and the unblurred top height on one grid (WAOM section), and the rain-occlusion map
// (RAIN section). Made by the baker; empty grids when a bake has none.
struct WorldMaps {
    HeightField aoBlurred; // the top height blurred 7x7 (world AO)
    HeightField aoTop;     // the topmost surface, same grid (rain exposure of wet surfaces)
    HeightField rain;      // the rain-occlusion height map
    bool empty() const { return aoBlurred.heights.empty() && rain.heights.empty(); }
};

// Where the probe columns are: sector (i, j) covers
// [origin + (i, j) * N * spacing, origin + (i + 1, j + 1) * N * spacing).
struct SectorGrid {
    vec2 origin{0.0f};
    uint32_t sectorsX = 0; // extent of the grid in sectors (not all need be stored)
    uint32_t sectorsY = 0;
};

enum class ProbeState : uint8_t {
    Empty = 0,    // no probe in this column (trimmed or no surface); texels are zero
    Baked = 1,    // baked from its own capture
    Replaced = 2, // collided with geometry: holds a copy of the neighbour at (gx+linkDx, gy+linkDy)
};

struct ProbeInfo {
    float z = 0.0f; // world height of the probe (0 when Empty)
    ProbeState state = ProbeState::Empty;
    int8_t linkDx = 0; // Replaced: offset of the source column in grid columns
    int8_t linkDy = 0;
};

struct Sector {
    ivec2 index{0};                // (i, j) in the sector grid
    std::vector<uint8_t> texture;  // (3N) x (T*N) x RGBA8, layout above
    std::vector<ProbeInfo> probes; // N*N, probes[v * N + u]
    std::vector<float> scales;     // N*N: each probe's encoding scale M (0 when Empty)
    // Height layers 1, 2, ... (the file's LAYR section): each one laid out as this sector (its
    // own texture, records and scales; no layers of its own, never Replaced probes, no sky set).
    // In a column the layers go from the highest probe (layer 0) down; a sector stores as many as
    // its fullest column needs, at most settings.layers - 1 (docs/bake-format.md, "LAYR").
    std::vector<Sector> layers;
    // The probes' sky sets (the file's SKYS section; both empty in a bake without them): per
    // probe the 4 basis irradiances from a sky of unit radiance / pi, one set for every hour,
    // laid out as one baked time of `texture` ((3N) x N RGBA8) with their own scale per probe.
    std::vector<float> skyScales;    // N*N (0 when Empty)
    std::vector<uint8_t> skyTexture; // (3N) x N x RGBA8
    bool hasSky() const { return !skyScales.empty(); }
};

// A partial bake's mark (the optional SHRD section, docs/bake-format.md): shard `index` of
// `count` and the sectors of the grid it holds (stored or not, because empty). The hashes are
// the writer's: serializeBake fills them from the bake (any value given is ignored), the reader
// gives the file's.
struct ShardInfo {
    uint32_t index = 0;
    uint32_t count = 1;
    uint64_t worldHash = 0;     // INFO contentHash
    uint64_t settingsHash = 0;  // FNV-1a 64 of the INFO section's bytes from offset 8 on
    std::vector<ivec2> sectors; // sorted by (j, i)
};

struct Bake {
    BakeSettings settings;
    WorldIdentity world;  // scene kind, generator arguments, content hash
    GeoLocation location; // the world's place and date: the sun and moon path of the bake
    SectorGrid grid;
    std::vector<BakedLight> lights; // one per baked time (empty: computed from location on write)
    std::vector<Sector> sectors;    // sorted by (j, i); only sectors with at least one probe
    WorldMaps maps;
    std::optional<ShardInfo> shard; // a partial bake (bake --shard); none for a full bake

    uint32_t timeCount() const { return uint32_t(settings.times.size()); }
    float sectorSize() const { return settings.spacing * float(settings.sectorProbes); }
    // Index into `sectors`, or -1 when that sector is not stored.
    int findSector(ivec2 index) const;
};

// Texture dimensions for N probes per sector side and T baked times.
inline uint32_t sectorTextureWidth(uint32_t n) {
    return 3 * n;
}
inline uint32_t sectorTextureHeight(uint32_t n, uint32_t times) {
    return n * times;
}
inline size_t sectorTextureBytes(uint32_t n, uint32_t times) {
    return size_t(sectorTextureWidth(n)) * sectorTextureHeight(n, times) * 4;
}
// Bytes of a sector's sky texels ((3N) x N RGBA8; the texel of probe (u, v), channel c is at
// sectorTexelOffset(n, u, v, c, 0)).
inline size_t skyTextureBytes(uint32_t n) {
    return size_t(sectorTextureWidth(n)) * n * 4;
}
// Byte offset of the texel (probe u, v; colour channel c; time t) in a sector texture.
inline size_t sectorTexelOffset(uint32_t n, uint32_t u, uint32_t v, uint32_t c, uint32_t t) {
    return (size_t(t * n + v) * sectorTextureWidth(n) + u * 3 + c) * 4;
}

// The 4 basis irradiances (linear, normalized RGB) of one probe at one baked time, decoded.
struct ProbeIrradiance {
    std::array<vec3, 4> basis{vec3(0.0f), vec3(0.0f), vec3(0.0f), vec3(0.0f)};
};
ProbeIrradiance decodeProbe(const Sector& sector, uint32_t n, uint32_t u, uint32_t v,
                            uint32_t time);
// The encoding scale of a probe with these values (all its baked times): its largest colour value
// over every time and basis direction, at most kIrradianceMax (docs/bake-format.md, "PSCL").
float probeScale(const ProbeIrradiance* values, size_t times);
// Writes (encodes) one probe's 4 basis irradiances at every baked time (values[t]) into a sector:
// sets its scale (probeScale) and its texels. Encoding what decodeProbe returned gives back the
// same bytes and scale.
void encodeProbe(Sector& sector, uint32_t n, uint32_t u, uint32_t v, const ProbeIrradiance* values,
                 size_t times);

// The sky set of a probe (SKYS): its scale is its largest colour value over the 4 directions,
// at most kSkyScaleMax, rounded up as probeScale rounds; the texels use the same cube-root curve
// (docs/bake-format.md, "SKYS"). Decoding a sector without sky sets gives zero.
float skySetScale(const ProbeIrradiance& sky);
void encodeProbeSky(Sector& sector, uint32_t n, uint32_t u, uint32_t v, const ProbeIrradiance& sky);
ProbeIrradiance decodeProbeSky(const Sector& sector, uint32_t n, uint32_t u, uint32_t v);
// Copies probe (su, sv) of `from` to probe (u, v) of `to`: the texels of every time, the scale
// and the sky set (a replaced probe holds its source's bytes).
void copyProbeData(Sector& to, uint32_t u, uint32_t v, const Sector& from, uint32_t su, uint32_t sv,
                   uint32_t n, uint32_t times);

// Blends two baked times as the runtime does (shaders/shared/encoding.h timeBlend): the decoded
// values of the two nearest baked times around `hour`, lerped.
shared::TimeBlend blendTimes(const std::vector<float>& times, double hour);
ProbeIrradiance probeAtHour(const Bake& bake, const Sector& sector, uint32_t u, uint32_t v,
                            double hour);

// Where a probe column is.
struct ProbeLocation {
    int sector = -1; // index into Bake::sectors, -1 when none
    ivec2 sectorIndex{0};
    uvec2 probe{0u}; // (u, v) in the sector
    ivec2 column{0}; // (gx, gy) in the whole grid
    vec3 position{0.0f};
};
// World position of column (gx, gy) at height z.
vec3 columnPosition(const Bake& bake, ivec2 column, float z);
// The nearest non-Empty probe to `p` (3D distance; ties broken by the lower (gy, gx)); sector = -1
// when the bake has no probe.
ProbeLocation nearestProbe(const Bake& bake, vec3 p);

// Validation of settings (throws Error naming `what` and the bad field): times sorted, distinct, in
// [0, 24), at most kMaxBakeTimes; sizes in range.
void validateSettings(const BakeSettings& settings, const std::string& what);

// ---- The file ----

struct SectorEntry {
    ivec2 index{0};
    uint64_t offset = 0; // from the start of the file
    uint32_t bytes = 0;  // texture + probe records
    uint32_t crc = 0;    // CRC-32 of those bytes (core/file.h crc32)
};

// Everything but the sector data and the maps: cheap to read, enough to plan streaming.
struct BakeHeader {
    BakeSettings settings;
    WorldIdentity world;
    GeoLocation location;
    SectorGrid grid;
    std::vector<BakedLight> lights;
    std::vector<SectorEntry> sectors; // sorted by (j, i)
    uint64_t fileBytes = 0;
    bool hasWorldAo = false, hasRainMap = false;
    bool hasSky = false; // the SKYS section: the probes' sky sets

    int findSector(ivec2 index) const;
};

// A file opened for reading: header, lights and sector table read and validated once (memory
// independent of the file's size), sectors and maps on demand. Throws Error "PATH: what is wrong".
class BakeReader {
  public:
    explicit BakeReader(const std::filesystem::path& path);
    // Over bytes in memory (kept by the reader); `what` names them in errors.
    BakeReader(std::vector<uint8_t> bytes, const std::string& what);
    ~BakeReader();
    BakeReader(BakeReader&&) noexcept;
    const BakeHeader& header() const { return header_; }
    // One sector (index into header().sectors), CRC-checked; Error names the file and (i, j).
    Sector readSector(size_t index) const;
    // Reads every sector once, checking its CRC and records (one sector in memory at a time).
    void verifySectors() const;
    WorldMaps readMaps() const;
    // The SHRD section (a partial bake), CRC-checked and validated; none for a full bake.
    std::optional<ShardInfo> readShard() const;
    const std::string& name() const { return name_; }

  private:
    std::string name_;
    std::vector<uint8_t> memory_;
    std::unique_ptr<struct BakeReaderFile> file_;
    BakeHeader header_;
};

BakeHeader readBakeHeader(const std::filesystem::path& path);
BakeHeader parseBakeHeader(const std::vector<uint8_t>& bytes, const std::string& what);

// Reads the whole file, every sector CRC-checked and every field validated.
Bake readBake(const std::filesystem::path& path);
Bake parseBake(const std::vector<uint8_t>& bytes, const std::string& what);

// The SHRD section of a file, CRC-checked and validated; none for a full bake. Throws Error
// "PATH: what is wrong".
std::optional<ShardInfo> readShardInfo(const std::filesystem::path& path);

// Serializes a bake (sectors must be sorted by (j, i) and sized for its settings).
std::vector<uint8_t> serializeBake(const Bake& bake);
// Writes it atomically (temporary file + rename, core/file.h).
void writeBake(const std::filesystem::path& path, const Bake& bake);

} // namespace meridian::probes
