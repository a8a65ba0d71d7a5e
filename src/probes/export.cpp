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

Bc6hSector compressSectorBc6h(const Bake& bake, const Sector& sector) {
    const uint32_t n = bake.settings.sectorProbes, tile = bc6hTile(n), times = bake.timeCount();
    Bc6hSector out;
    out.width = 4 * tile;
    out.height = times * tile;
    out.blocks.reserve(size_t(out.width / 4) * (out.height / 4) * 16);
    // Every probe decoded once per time, and its largest value over all times, basis directions
    // and channels (the 1 % threshold's reference).
    std::vector<ProbeIrradiance> values(size_t(n) * n * times);
    std::vector<float> largestOfProbe(size_t(n) * n, 0.0f);
    for (uint32_t t = 0; t < times; ++t)
        for (uint32_t v = 0; v < n; ++v)
            for (uint32_t u = 0; u < n; ++u) {
                const size_t i = (size_t(t) * n + v) * n + u;
                values[i] = decodeProbe(sector, n, u, v, t);
                for (const vec3& b : values[i].basis)
                    largestOfProbe[v * n + u] =
                        std::max({largestOfProbe[v * n + u], b.x, b.y, b.z});
            }
    auto largest = [&](size_t i) { return largestOfProbe[i % (size_t(n) * n)]; };
    for (uint32_t by = 0; by < out.height / 4; ++by)
        for (uint32_t bx = 0; bx < out.width / 4; ++bx) {
            Bc6hTexels rgb{}, weight{};
            size_t probeOf[16];
            const uint32_t basis = bx * 4 / tile, t = by * 4 / tile;
            for (uint32_t y = 0; y < 4; ++y)
                for (uint32_t x = 0; x < 4; ++x) {
                    const uint32_t u = bx * 4 + x - basis * tile, v = by * 4 + y - t * tile;
                    const bool padding = u >= n || v >= n;
                    const size_t i = (size_t(t) * n + std::min(v, n - 1)) * n + std::min(u, n - 1);
                    const vec3 e = values[i].basis[basis];
                    const int texel = int(y * 4 + x);
                    rgb[texel] = {e.x, e.y, e.z};
                    probeOf[texel] = padding ? SIZE_MAX : i;
                    const bool empty =
                        sector.probes[std::min(v, n - 1) * n + std::min(u, n - 1)].state ==
                        ProbeState::Empty;
                    for (int k = 0; k < 3; ++k)
                        // Values below 1 % of the probe's largest count little: they are dark
                        // beside the rest of the probe whatever their error. Empty probes and
                        // padding hold no data.
                        weight[texel][k] = (padding || empty)                    ? 0.0f
                                           : rgb[texel][k] >= 0.01f * largest(i) ? 1.0f
                                                                                 : 0.01f;
                    if (empty) probeOf[texel] = SIZE_MAX;
                }
            const Bc6hBlock block = encodeBc6hBlock(rgb, weight);
            out.blocks.insert(out.blocks.end(), block.bytes.begin(), block.bytes.end());
            for (int texel = 0; texel < 16; ++texel) {
                if (probeOf[texel] == SIZE_MAX) continue;
                for (int k = 0; k < 3; ++k) {
                    const float stored = rgb[texel][k];
                    if (stored <= 0.0f || stored < 0.01f * largest(probeOf[texel])) continue;
                    out.relativeError.push_back(std::abs(block.decoded[texel][k] - stored) /
                                                stored);
                }
            }
        }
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
    const uint32_t w = bc6h ? 4 * bc6hTile(n) : sectorTextureWidth(n);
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
                                   "VK_FORMAT_BC6H_UFLOAT_BLOCK)"},
                        {"tile", tile},
                        {"x", "basis * tile + probe_u (basis direction 0, 1, 2, 3)"},
                        {"y", "time * tile + probe_v (row 0 first)"},
                        {"rgb", "red, green, blue in that basis direction"},
                        {"padding", "probe_u or probe_v >= sector_probes: no probe"}};
        m["encoding"] = {{"curve", "none"},
                         {"decode", "E = texel value (linear half float)"},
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
