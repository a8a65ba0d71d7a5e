#include "probes/export.h"

#include "core/error.h"
#include "core/file.h"
#include "core/image.h"
#include "shaders/shared/basis.h"

#include <nlohmann/json.hpp>
#include <stb_dxt.h>

#include <cstring>

namespace meridian::probes {

namespace {

void put32(std::vector<uint8_t>& b, uint32_t v) {
    for (int i = 0; i < 4; ++i) b.push_back(uint8_t(v >> (8 * i)));
}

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

std::vector<uint8_t> encodeDdsBc3(const uint8_t* rgba, uint32_t width, uint32_t height) {
    if (width == 0 || height == 0) fail("DDS: empty image");
    const uint32_t bw = (width + 3) / 4, bh = (height + 3) / 4;
    std::vector<uint8_t> out;
    out.reserve(128 + size_t(bw) * bh * 16);
    // "DDS " and the 124-byte DDS_HEADER (Microsoft, "DDS_HEADER structure").
    out.insert(out.end(), {'D', 'D', 'S', ' '});
    put32(out, 124); // dwSize
    put32(out,
          0x1 | 0x2 | 0x4 | 0x1000 | 0x80000); // CAPS | HEIGHT | WIDTH | PIXELFORMAT | LINEARSIZE
    put32(out, height);
    put32(out, width);
    put32(out, bw * bh * 16);                   // dwPitchOrLinearSize: bytes of the top level
    put32(out, 0);                              // dwDepth
    put32(out, 1);                              // dwMipMapCount
    for (int i = 0; i < 11; ++i) put32(out, 0); // dwReserved1
    put32(out, 32);                             // DDS_PIXELFORMAT.dwSize
    put32(out, 0x4);                            // DDPF_FOURCC
    out.insert(out.end(), {'D', 'X', 'T', '5'});
    for (int i = 0; i < 5; ++i) put32(out, 0); // bit count and masks
    put32(out, 0x1000);                        // DDSCAPS_TEXTURE
    for (int i = 0; i < 4; ++i) put32(out, 0); // caps2, caps3, caps4, reserved2
    uint8_t block[64];
    uint8_t packed[16];
    for (uint32_t by = 0; by < bh; ++by)
        for (uint32_t bx = 0; bx < bw; ++bx) {
            for (uint32_t y = 0; y < 4; ++y)
                for (uint32_t x = 0; x < 4; ++x) {
                    const uint32_t sx = std::min(bx * 4 + x, width - 1);
                    const uint32_t sy = std::min(by * 4 + y, height - 1);
                    std::memcpy(&block[(y * 4 + x) * 4], &rgba[(size_t(sy) * width + sx) * 4], 4);
                }
            stb_compress_dxt_block(packed, block, 1, STB_DXT_HIGHQUAL);
            out.insert(out.end(), packed, packed + 16);
        }
    return out;
}

void decodeBc3Block(const uint8_t* b, uint8_t out[64]) {
    // Alpha: two 8-bit endpoints and 16 3-bit indices (BC3 / DXT5, as in the DirectX docs).
    uint8_t alpha[8];
    alpha[0] = b[0];
    alpha[1] = b[1];
    if (alpha[0] > alpha[1])
        for (int i = 1; i < 7; ++i) alpha[i + 1] = uint8_t(((7 - i) * alpha[0] + i * alpha[1]) / 7);
    else {
        for (int i = 1; i < 5; ++i) alpha[i + 1] = uint8_t(((5 - i) * alpha[0] + i * alpha[1]) / 5);
        alpha[6] = 0;
        alpha[7] = 255;
    }
    uint64_t abits = 0;
    for (int i = 0; i < 6; ++i) abits |= uint64_t(b[2 + i]) << (8 * i);
    // Colour: two RGB565 endpoints and 16 2-bit indices (always the 4-colour mode in BC3).
    auto rgb565 = [](uint16_t c, int* rgb) {
        rgb[0] = ((c >> 11) & 31) * 255 / 31;
        rgb[1] = ((c >> 5) & 63) * 255 / 63;
        rgb[2] = (c & 31) * 255 / 31;
    };
    const uint16_t c0 = uint16_t(b[8] | (b[9] << 8)), c1 = uint16_t(b[10] | (b[11] << 8));
    int col[4][3];
    rgb565(c0, col[0]);
    rgb565(c1, col[1]);
    for (int k = 0; k < 3; ++k) {
        col[2][k] = (2 * col[0][k] + col[1][k]) / 3;
        col[3][k] = (col[0][k] + 2 * col[1][k]) / 3;
    }
    const uint32_t cbits = uint32_t(b[12]) | (uint32_t(b[13]) << 8) | (uint32_t(b[14]) << 16) |
                           (uint32_t(b[15]) << 24);
    for (int i = 0; i < 16; ++i) {
        const int ci = int((cbits >> (2 * i)) & 3);
        for (int k = 0; k < 3; ++k) out[i * 4 + k] = uint8_t(col[ci][k]);
        out[i * 4 + 3] = alpha[(abits >> (3 * i)) & 7];
    }
}

ExportResult exportBake(const Bake& bake, const std::filesystem::path& dir, ExportFormat format,
                        const std::string& sourceName) {
    ExportResult result;
    const uint32_t n = bake.settings.sectorProbes;
    const uint32_t w = sectorTextureWidth(n), h = sectorTextureHeight(n, bake.timeCount());
    const char* ext = format == ExportFormat::Png ? "png" : "dds";
    nlohmann::json sectors = nlohmann::json::array();
    for (const Sector& s : bake.sectors) {
        const std::string name = fmt::format("sector_{}_{}.{}", s.index.x, s.index.y, ext);
        const std::filesystem::path path = dir / name;
        if (format == ExportFormat::Png) {
            // The stored bytes unchanged (encoded irradiance, not sRGB colour): row 0 = y 0.
            Image8 img;
            img.width = w;
            img.height = h;
            img.rgba = s.texture;
            writePng(path, img);
        } else {
            writeFileAtomic(path, encodeDdsBc3(s.texture.data(), w, h));
        }
        result.images.push_back(path);
        nlohmann::json heights = nlohmann::json::array(), states = nlohmann::json::array(),
                       links = nlohmann::json::array();
        for (const ProbeInfo& p : s.probes) {
            heights.push_back(p.z);
            states.push_back(stateName(p.state));
            links.push_back({p.linkDx, p.linkDy});
        }
        const vec2 origin = bake.grid.origin + vec2(s.index) * bake.sectorSize();
        sectors.push_back({{"index", {s.index.x, s.index.y}},
                           {"image", name},
                           {"origin", {origin.x, origin.y}},
                           {"heights", heights},
                           {"states", states},
                           {"links", links}});
    }
    nlohmann::json basis = nlohmann::json::array();
    for (int i = 0; i < 4; ++i) {
        vec3 b = shared::basisDirection(i);
        basis.push_back({b.x, b.y, b.z});
    }
    nlohmann::json m;
    m["format"] = "meridian-bake-export";
    m["version"] = 1;
    m["source"] = sourceName;
    m["image_format"] = format == ExportFormat::Png ? "png-rgba8" : "dds-bc3";
    m["texture"] = {{"width", w},
                    {"height", h},
                    {"x", "probe_u * 3 + channel (0 red, 1 green, 2 blue)"},
                    {"y", "time * sector_probes + probe_v (row 0 first)"},
                    {"rgba", "basis directions 0, 1, 2, 3"}};
    m["encoding"] = {{"curve", "square"},
                     {"max", shared::kIrradianceMax},
                     {"decode", "E = max * (q / 255)^2"},
                     {"units", "normalized irradiance (main light of irradiance 1)"}};
    m["basis"] = basis;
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
