#include "probes/export.h"

#include "probes/bc6h.h"
#include "probes/texture_file.h"

#include "core/error.h"
#include "core/file.h"
#include "core/image.h"
#include "shaders/shared/basis.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <span>
#include <tuple>

namespace meridian::probes {

namespace {

const char* stateName(ProbeState s) {
    switch (s) {
    case ProbeState::Baked:
        return "baked";
    case ProbeState::Replaced:
        return "replaced";
    default:
        return "empty";
    }
}

} // namespace

uint32_t bc6hTile(uint32_t sectorProbes) {
    return (sectorProbes + 3) / 4 * 4;
}

namespace {

// Every probe of a sector decoded once per time, and each probe's largest colour value over all
// times, basis directions and channels (the 1 % threshold's reference).
struct SectorValues {
    uint32_t n = 0;
    std::vector<ProbeIrradiance> values; // (time * n + v) * n + u
    std::vector<float> largest;          // v * n + u
};

SectorValues decodeSector(const Bake& bake, const Sector& sector) {
    SectorValues s;
    s.n = bake.settings.sectorProbes;
    const uint32_t n = s.n, times = bake.timeCount();
    s.values.resize(size_t(n) * n * times);
    s.largest.assign(size_t(n) * n, 0.0f);
    for (uint32_t t = 0; t < times; ++t)
        for (uint32_t v = 0; v < n; ++v)
            for (uint32_t u = 0; u < n; ++u) {
                const size_t i = (size_t(t) * n + v) * n + u;
                s.values[i] = decodeProbe(sector, n, u, v, t);
                for (const vec3& e : s.values[i].basis)
                    s.largest[v * n + u] = std::max({s.largest[v * n + u], e.x, e.y, e.z});
            }
    return s;
}

// The grey blocks of one sector, in texel space: block (bx, by) at blocks[by * blocksX + bx].
struct BlockGrid {
    uint32_t blocksX = 0;
    std::vector<std::array<uint8_t, 16>> blocks;
};

// Encodes the 4x4 probes at (u0, v0) of one plane and time: value(u, v) gives the texel's value
// and its weight (docs/export.md), the decoded values go to decoded(u, v, value).
template <class Value, class Decoded>
void encodeProbeBlock(BlockGrid& grid, uint32_t plane, uint32_t time, uint32_t u0, uint32_t v0,
                      uint32_t n, uint32_t tile, Value value, Decoded decoded) {
    std::array<float, 16> v{}, w{};
    for (uint32_t y = 0; y < 4; ++y)
        for (uint32_t x = 0; x < 4; ++x)
            if (u0 + x < n && v0 + y < n) // else padding: weight 0
                std::tie(v[y * 4 + x], w[y * 4 + x]) = value(u0 + x, v0 + y);
    const Bc6hBlock block = encodeBc6hGreyBlock(v, w);
    grid.blocks[size_t((time * tile + v0) / 4) * grid.blocksX + (plane * tile + u0) / 4] =
        block.bytes;
    for (uint32_t y = 0; y < 4; ++y)
        for (uint32_t x = 0; x < 4; ++x)
            if (u0 + x < n && v0 + y < n) decoded(u0 + x, v0 + y, block.decoded[y * 4 + x]);
}

} // namespace

Bc6hSector compressSectorBc6h(const Bake& bake, const Sector& sector) {
    const uint32_t n = bake.settings.sectorProbes, tile = bc6hTile(n), times = bake.timeCount();
    const SectorValues s = decodeSector(bake, sector);
    Bc6hSector out;
    out.width = kBc6hPlanes * tile;
    out.height = times * tile;
    BlockGrid grid{out.width / 4,
                   std::vector<std::array<uint8_t, 16>>(size_t(out.width / 4) * (out.height / 4))};
    auto empty = [&](uint32_t u, uint32_t v) {
        return sector.probes[v * n + u].state == ProbeState::Empty;
    };
    // Plane 12: each probe's largest colour value at that time (S). The value planes hold E / S'
    // with S' the scale as BC6H decodes it, so the scale's own error cancels: E' = texel * S'.
    std::vector<float> decodedScale(size_t(n) * n * times, 0.0f);
    for (uint32_t t = 0; t < times; ++t)
        for (uint32_t v0 = 0; v0 < n; v0 += 4)
            for (uint32_t u0 = 0; u0 < n; u0 += 4)
                encodeProbeBlock(
                    grid, 12, t, u0, v0, n, tile,
                    [&](uint32_t u, uint32_t v) {
                        float largest = 0.0f;
                        for (const vec3& e : s.values[(size_t(t) * n + v) * n + u].basis)
                            largest = std::max({largest, e.x, e.y, e.z});
                        return std::pair{largest, empty(u, v) || largest <= 0.0f ? 0.0f : 1.0f};
                    },
                    [&](uint32_t u, uint32_t v, float d) {
                        decodedScale[(size_t(t) * n + v) * n + u] = d;
                    });
    // Planes basis * 3 + channel: 4x4 neighbouring probes' values of one basis direction and
    // colour channel at one time, relative to S'.
    for (uint32_t t = 0; t < times; ++t)
        for (uint32_t plane = 0; plane < 12; ++plane)
            for (uint32_t v0 = 0; v0 < n; v0 += 4)
                for (uint32_t u0 = 0; u0 < n; u0 += 4) {
                    auto stored = [&](uint32_t u, uint32_t v) {
                        return s.values[(size_t(t) * n + v) * n + u].basis[plane / 3][plane % 3];
                    };
                    auto measured = [&](uint32_t u, uint32_t v) {
                        return !empty(u, v) && stored(u, v) > 0.0f &&
                               stored(u, v) >= 0.01f * s.largest[v * n + u];
                    };
                    encodeProbeBlock(
                        grid, plane, t, u0, v0, n, tile,
                        [&](uint32_t u, uint32_t v) {
                            const float scale = decodedScale[(size_t(t) * n + v) * n + u];
                            const float value = scale > 0.0f ? stored(u, v) / scale : 0.0f;
                            // Values below 1 % of the probe's largest count 1e-4: dark beside the
                            // rest of the probe whatever their error, they should not widen the
                            // block's range. Empty probes hold no data.
                            return std::pair{value, empty(u, v)      ? 0.0f
                                                    : measured(u, v) ? 1.0f
                                                                     : 1e-4f};
                        },
                        [&](uint32_t u, uint32_t v, float d) {
                            if (!measured(u, v)) return;
                            const float e = d * decodedScale[(size_t(t) * n + v) * n + u];
                            out.relativeError.push_back(std::abs(e - stored(u, v)) / stored(u, v));
                        });
                }
    out.blocks.reserve(grid.blocks.size() * 16);
    for (const auto& b : grid.blocks) out.blocks.insert(out.blocks.end(), b.begin(), b.end());
    return out;
}

namespace {

CompressionError summarize(std::vector<double> errors) {
    CompressionError e;
    e.values = errors.size();
    if (errors.empty()) return e;
    std::sort(errors.begin(), errors.end());
    // Nearest-rank percentiles.
    auto rank = [&](double p) {
        return errors[std::min(errors.size() - 1, size_t(std::ceil(p * errors.size())) - 1)];
    };
    e.median = rank(0.5);
    e.p95 = rank(0.95);
    e.max = errors.back();
    return e;
}

// One sector's entry of the manifest: its image, origin and per-probe records.
nlohmann::json sectorManifest(const Bake& bake, const Sector& s, const std::string& image,
                              bool bc6h) {
    nlohmann::json heights = nlohmann::json::array(), states = nlohmann::json::array(),
                   links = nlohmann::json::array();
    for (const ProbeInfo& p : s.probes) {
        heights.push_back(p.z);
        states.push_back(stateName(p.state));
        links.push_back({p.linkDx, p.linkDy});
    }
    const vec2 origin = bake.grid.origin + vec2(s.index) * bake.sectorSize();
    nlohmann::json sector = {{"index", {s.index.x, s.index.y}},
                             {"image", image},
                             {"origin", {origin.x, origin.y}},
                             {"heights", heights},
                             {"states", states},
                             {"links", links}};
    // The RGBA8 bytes are relative to each probe's scale; BC6H holds E itself.
    if (!bc6h) sector["scales"] = s.scales;
    return sector;
}

} // namespace

ExportResult exportBake(const Bake& bake, const std::filesystem::path& dir, ExportFormat format,
                        ExportCompression compression, const std::string& sourceName) {
    const bool bc6h = compression == ExportCompression::Bc6h;
    if (bc6h && format == ExportFormat::Png)
        fail("export: --compress bc6h needs --format dds or ktx2 (PNG is lossless only)");
    ExportResult result;
    const uint32_t n = bake.settings.sectorProbes;
    const uint32_t w = bc6h ? kBc6hPlanes * bc6hTile(n) : sectorTextureWidth(n);
    const uint32_t h =
        bc6h ? bake.timeCount() * bc6hTile(n) : sectorTextureHeight(n, bake.timeCount());
    const char* ext = format == ExportFormat::Png   ? "png"
                      : format == ExportFormat::Dds ? "dds"
                                                    : "ktx2";
    const TexelFormat texel = bc6h ? TexelFormat::Bc6hUfloat : TexelFormat::Rgba8Unorm;
    std::vector<double> errors;
    nlohmann::json sectors = nlohmann::json::array();
    for (const Sector& s : bake.sectors) {
        const std::string name = fmt::format("sector_{}_{}.{}", s.index.x, s.index.y, ext);
        const std::filesystem::path path = dir / name;
        std::vector<uint8_t> bc6hBlocks;
        if (bc6h) {
            Bc6hSector c = compressSectorBc6h(bake, s);
            errors.insert(errors.end(), c.relativeError.begin(), c.relativeError.end());
            bc6hBlocks = std::move(c.blocks);
        }
        const std::span<const uint8_t> data =
            bc6h ? std::span<const uint8_t>(bc6hBlocks) : std::span<const uint8_t>(s.texture);
        if (format == ExportFormat::Png) {
            // The stored bytes unchanged (encoded irradiance, not sRGB colour): row 0 = y 0.
            Image8 img;
            img.width = w;
            img.height = h;
            img.rgba = s.texture;
            writePng(path, img);
        } else if (format == ExportFormat::Dds) {
            writeFileAtomic(path, ddsFile(texel, w, h, data));
        } else {
            writeFileAtomic(path, ktx2File(texel, w, h, data));
        }
        result.images.push_back(path);
        sectors.push_back(sectorManifest(bake, s, name, bc6h));
    }
    nlohmann::json basis = nlohmann::json::array();
    for (int i = 0; i < 4; ++i) {
        vec3 b = shared::basisDirection(i);
        basis.push_back({b.x, b.y, b.z});
    }
    nlohmann::json m;
    m["format"] = "meridian-bake-export";
    m["version"] = 2; // 2: DDS is RGBA8 or BC6H (no more BC3), KTX2 added
    m["source"] = sourceName;
    m["image_format"] = fmt::format("{}-{}", ext, bc6h ? "bc6h" : "rgba8");
    if (bc6h) {
        const uint32_t tile = bc6hTile(n);
        m["texture"] = {{"width", w},
                        {"height", h},
                        {"format", "BC6H unsigned float (DXGI_FORMAT_BC6H_UF16, "
                                   "VK_FORMAT_BC6H_UFLOAT_BLOCK), grey: R = G = B"},
                        {"tile", tile},
                        {"planes", kBc6hPlanes},
                        {"x", "plane * tile + probe_u; plane basis * 3 + channel (0..11: basis "
                              "direction 0..3, channel 0 red, 1 green, 2 blue), or 12: scale"},
                        {"y", "time * tile + probe_v (row 0 first)"},
                        {"padding", "probe_u or probe_v >= sector_probes: no probe"}};
        m["encoding"] = {{"curve", "none"},
                         {"decode",
                          "E = texel(plane basis * 3 + channel) * texel(plane 12), same probe "
                          "and time (linear half floats, red channel)"},
                         {"units", "normalized irradiance (main light of irradiance 1)"}};
        const CompressionError e = summarize(std::move(errors));
        result.error = e;
        m["compression"] = {
            {"format", "bc6h"},
            {"measured_on", "colour values >= 1 % of their probe's largest (any time, "
                            "direction, channel), non-empty probes"},
            {"values", e.values},
            {"relative_error", {{"median", e.median}, {"p95", e.p95}, {"max", e.max}}}};
    } else {
        m["texture"] = {{"width", w},
                        {"height", h},
                        {"format", "RGBA8 unorm, linear (DXGI_FORMAT_R8G8B8A8_UNORM, "
                                   "VK_FORMAT_R8G8B8A8_UNORM)"},
                        {"x", "probe_u * 3 + channel (0 red, 1 green, 2 blue)"},
                        {"y", "time * sector_probes + probe_v (row 0 first)"},
                        {"rgba", "basis directions 0, 1, 2, 3"}};
        m["encoding"] = {{"curve", "cube-scaled"},
                         {"max", shared::kIrradianceMax},
                         {"decode", "E = scales[v * sector_probes + u] * (q / 255)^3"},
                         {"units", "normalized irradiance (main light of irradiance 1)"}};
    }
    m["basis"] = basis;
    // How the 4 values rebuild irradiance for a normal (INFO basis, docs/probe-basis.md).
    m["basis_kind"] = bake.settings.basis == 1 ? "sh1" : "seed";
    m["times"] = bake.settings.times;
    m["spacing"] = bake.settings.spacing;
    m["sector_probes"] = n;
    m["sector_size"] = bake.sectorSize();
    m["grid"] = {{"origin", {bake.grid.origin.x, bake.grid.origin.y}},
                 {"sectors", {bake.grid.sectorsX, bake.grid.sectorsY}}};
    m["probe_position"] = "x = origin.x + (i * sector_probes + u + 0.5) * spacing, likewise y; "
                          "z = heights[v * sector_probes + u]";
    m["location"] = {{"latitude_deg", bake.location.latitudeDeg},
                     {"longitude_deg", bake.location.longitudeDeg},
                     {"date", fmt::format("{:04}-{:02}-{:02}", bake.location.year,
                                          bake.location.month, bake.location.day)},
                     {"timezone_hours", bake.location.timezoneHours}};
    m["sectors"] = sectors;
    result.manifest = dir / "manifest.json";
    writeFileAtomic(result.manifest, m.dump(2) + "\n");
    return result;
}

} // namespace meridian::probes
