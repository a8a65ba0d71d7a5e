// `meridian export --bake`: one image per stored sector (the sector texture exactly as stored,
// PNG RGBA8 or DDS BC3/DXT5) and a JSON manifest with everything else an engine needs (layout,
// encoding, basis, times, grid, per-probe heights and states). docs/bake-format.md, "Export".
#pragma once

#include "probes/bakefile.h"

#include <filesystem>
#include <string>
#include <vector>

namespace meridian::probes {

enum class ExportFormat { Png, Dds };

struct ExportResult {
    std::vector<std::filesystem::path> images;
    std::filesystem::path manifest;
};

// Writes DIR/sector_I_J.png (or .dds) per sector and DIR/manifest.json, each atomically.
ExportResult exportBake(const Bake& bake, const std::filesystem::path& dir, ExportFormat format,
                        const std::string& sourceName);

// A DDS file (DX9 header, FourCC "DXT5", one mip level) of an RGBA8 image, each 4x4 block
// compressed with stb_dxt (high quality). Width and height need not be multiples of 4 (edge
// blocks repeat their last row/column).
std::vector<uint8_t> encodeDdsBc3(const uint8_t* rgba, uint32_t width, uint32_t height);

// Decodes one BC3 block (16 bytes) into 4x4 RGBA8 texels (row-major), for tests and tools.
void decodeBc3Block(const uint8_t* block, uint8_t out[64]);

} // namespace meridian::probes
