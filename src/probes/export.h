// `meridian export --bake`: one image per stored sector and a JSON manifest with everything else
// an engine needs (layout, encoding, basis, times, grid, per-probe heights and states).
// docs/export.md says what each file holds.
//
// Formats: PNG, DDS (DX10 header) or KTX2, lossless RGBA8 by default (the stored sector bytes
// unchanged); with compression Bc6h, the sector is re-laid into grey planes (one basis direction
// and colour channel of 4x4 neighbouring probes per block, relative to a 13th plane holding each
// probe's largest value at that time) and compressed to BC6H (probes/bc6h.h).
#pragma once

#include "probes/bakefile.h"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace meridian::probes {

enum class ExportFormat { Png, Dds, Ktx2 };
enum class ExportCompression { None, Bc6h };

// Relative error of a compressed export, |decoded - stored| / stored, over every colour value of
// a non-empty probe that is at least 1 % of that probe's largest value (over all times, basis
// directions and channels).
struct CompressionError {
    size_t values = 0;
    double median = 0.0, p95 = 0.0, max = 0.0;
};

struct ExportResult {
    std::vector<std::filesystem::path> images;
    std::filesystem::path manifest;
    std::optional<CompressionError> error; // set for a compressed export
};

// Writes DIR/sector_I_J.{png,dds,ktx2} per sector and DIR/manifest.json, each atomically.
// Throws Error for Png with compression (PNG is lossless only).
ExportResult exportBake(const Bake& bake, const std::filesystem::path& dir, ExportFormat format,
                        ExportCompression compression, const std::string& sourceName);

// The BC6H layout of one sector (docs/export.md): tile = sectorProbes rounded up to a multiple of
// 4; the image is (13 * tile) x (T * tile) grey texels (R = G = B). Texel (p * tile + u,
// time * tile + v) of plane p = basis * 3 + channel (0..11) holds probe (u, v)'s value in that
// basis direction and channel at that time divided by the texel of plane 12 at (12 * tile + u,
// time * tile + v), the probe's largest value at that time. u, v >= sectorProbes are padding.
inline constexpr uint32_t kBc6hPlanes = 13;
uint32_t bc6hTile(uint32_t sectorProbes);

struct Bc6hSector {
    uint32_t width = 0, height = 0;
    std::vector<uint8_t> blocks;       // row-major 4x4 blocks, 16 bytes each
    std::vector<double> relativeError; // one per measured value (see CompressionError)
};
Bc6hSector compressSectorBc6h(const Bake& bake, const Sector& sector);

} // namespace meridian::probes
