// Test-side readers of the exported texture files, written from the specifications and not from
// src/probes/texture_file.* or src/probes/bc6h.* (so that a shared misreading cannot pass):
// - DDS: Microsoft's "DDS_HEADER", "DDS_PIXELFORMAT" and "DDS_HEADER_DXT10" structure pages;
// - KTX2: the Khronos "KTX File Format Specification" 2.0 and the Khronos Data Format
//   Specification 1.3 (basic data format descriptor block);
// - BC6H: D3D11.3 functional specification §19.5.13 (mode 11, unsigned), the one mode the
//   exporter writes; any other mode fails the test.
// Each reader records every broken rule in `problems` (empty when the file is valid).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace meridian::test {

inline uint32_t rd32(const std::vector<uint8_t>& b, size_t at) {
    if (at + 4 > b.size()) return 0;
    return uint32_t(b[at]) | (uint32_t(b[at + 1]) << 8) | (uint32_t(b[at + 2]) << 16) |
           (uint32_t(b[at + 3]) << 24);
}
inline uint64_t rd64(const std::vector<uint8_t>& b, size_t at) {
    return uint64_t(rd32(b, at)) | (uint64_t(rd32(b, at + 4)) << 32);
}

struct ParsedTexture {
    uint32_t format = 0; // dxgiFormat (DDS) or vkFormat (KTX2)
    uint32_t width = 0, height = 0;
    std::vector<uint8_t> data;
    std::vector<std::string> problems;
};

inline ParsedTexture parseDds(const std::vector<uint8_t>& f) {
    ParsedTexture t;
    auto need = [&](bool ok, const std::string& what) {
        if (!ok) t.problems.push_back(what);
    };
    if (f.size() < 148) {
        t.problems.push_back("shorter than magic + DDS_HEADER + DDS_HEADER_DXT10");
        return t;
    }
    need(std::memcmp(f.data(), "DDS ", 4) == 0, "magic is not 'DDS '");
    need(rd32(f, 4) == 124, "DDS_HEADER.dwSize != 124");
    const uint32_t flags = rd32(f, 8);
    need((flags & 0x1007) == 0x1007, "dwFlags lacks CAPS|HEIGHT|WIDTH|PIXELFORMAT");
    t.height = rd32(f, 12);
    t.width = rd32(f, 16);
    need(rd32(f, 76) == 32, "DDS_PIXELFORMAT.dwSize != 32");
    need(rd32(f, 80) & 0x4, "DDS_PIXELFORMAT without DDPF_FOURCC");
    need(std::memcmp(&f[84], "DX10", 4) == 0, "FourCC is not DX10");
    need(rd32(f, 108) & 0x1000, "dwCaps lacks DDSCAPS_TEXTURE");
    t.format = rd32(f, 128);
    need(rd32(f, 132) == 3, "resourceDimension is not TEXTURE2D");
    need(rd32(f, 140) == 1, "arraySize != 1");
    size_t bytes = 0;
    if (t.format == 28) { // R8G8B8A8_UNORM
        bytes = size_t(t.width) * t.height * 4;
        need((flags & 0x8) && rd32(f, 20) == t.width * 4, "pitch != width * 4");
    } else if (t.format == 95) { // BC6H_UF16
        bytes = size_t((t.width + 3) / 4) * ((t.height + 3) / 4) * 16;
        need((flags & 0x80000) && rd32(f, 20) == bytes, "linear size != block bytes");
    } else {
        t.problems.push_back("unexpected dxgiFormat " + std::to_string(t.format));
    }
    need(f.size() == 148 + bytes, "file size != headers + one image");
    if (f.size() >= 148 + bytes) t.data.assign(f.begin() + 148, f.begin() + 148 + bytes);
    return t;
}

inline ParsedTexture parseKtx2(const std::vector<uint8_t>& f) {
    ParsedTexture t;
    auto need = [&](bool ok, const std::string& what) {
        if (!ok) t.problems.push_back(what);
    };
    static const uint8_t id[12] = {0xAB, 0x4B, 0x54, 0x58, 0x20, 0x32,
                                   0x30, 0xBB, 0x0D, 0x0A, 0x1A, 0x0A};
    if (f.size() < 80 + 24) {
        t.problems.push_back("shorter than header + index + one level");
        return t;
    }
    need(std::memcmp(f.data(), id, 12) == 0, "bad identifier");
    t.format = rd32(f, 12);
    const uint32_t typeSize = rd32(f, 16);
    t.width = rd32(f, 20);
    t.height = rd32(f, 24);
    need(t.width > 0 && t.height > 0, "pixelWidth/pixelHeight 0 for a 2D texture");
    need(rd32(f, 28) == 0, "pixelDepth != 0 for a 2D texture");
    need(rd32(f, 32) == 0, "layerCount != 0 (not an array)");
    need(rd32(f, 36) == 1, "faceCount != 1");
    const uint32_t levels = rd32(f, 40);
    need(levels == 1, "levelCount != 1");
    need(rd32(f, 44) == 0, "supercompressionScheme != 0");
    const uint32_t dfdOff = rd32(f, 48), dfdLen = rd32(f, 52), kvdOff = rd32(f, 56),
                   kvdLen = rd32(f, 60);
    need(rd64(f, 64) == 0 && rd64(f, 72) == 0, "sgd present without supercompression");
    // The DFD follows the level index directly (KTX2 §3: the file layout).
    need(dfdOff == 80 + 24 * levels, "dfdByteOffset does not follow the level index");
    need(dfdOff + uint64_t(dfdLen) <= f.size(), "DFD past the end");
    uint32_t blockBytes = 0, blockW = 1, blockH = 1, model = 0;
    if (t.format == 37) { // VK_FORMAT_R8G8B8A8_UNORM
        blockBytes = 4;
        model = 1;
    } else if (t.format == 143) { // VK_FORMAT_BC6H_UFLOAT_BLOCK
        blockBytes = 16;
        blockW = blockH = 4;
        model = 131;
    } else {
        t.problems.push_back("unexpected vkFormat " + std::to_string(t.format));
    }
    need(typeSize == 1, "typeSize != 1 for an 8-bit or block-compressed format");
    if (dfdOff + uint64_t(dfdLen) <= f.size() && dfdLen >= 28) {
        need(rd32(f, dfdOff) == dfdLen, "dfdTotalSize != dfdByteLength");
        const size_t b = dfdOff + 4;
        need(rd32(f, b) == 0, "descriptor is not Khronos basic (vendor 0, type 0)");
        const uint32_t version = rd32(f, b + 4) & 0xFFFF, size = rd32(f, b + 4) >> 16;
        need(version == 2, "DFD versionNumber != 2");
        need(size >= 24 && (size - 24) % 16 == 0 && 4 + size == dfdLen,
             "descriptorBlockSize inconsistent with samples and dfdTotalSize");
        need((rd32(f, b + 8) & 0xFF) == model, "colorModel does not match vkFormat");
        const uint32_t dims = rd32(f, b + 12);
        need((dims & 0xFF) + 1 == blockW && ((dims >> 8) & 0xFF) + 1 == blockH,
             "texelBlockDimension does not match vkFormat");
        need((rd32(f, b + 16) & 0xFF) == blockBytes, "bytesPlane0 != bytes per block");
        // Every sample's bits lie inside the block.
        for (uint32_t s = 0; 24 + 16 * (s + 1) <= size; ++s) {
            const uint32_t w0 = rd32(f, b + 24 + 16 * s);
            const uint32_t offset = w0 & 0xFFFF, length = ((w0 >> 16) & 0xFF) + 1;
            need(offset + length <= blockBytes * 8, "sample bits outside the texel block");
        }
    }
    // Key/value data: right after the DFD, entries padded to 4, keys sorted and NUL-terminated.
    if (kvdLen > 0) {
        need(kvdOff == dfdOff + dfdLen, "kvdByteOffset does not follow the DFD");
        size_t at = kvdOff;
        std::string previous;
        while (at + 4 <= size_t(kvdOff) + kvdLen && at + 4 <= f.size()) {
            const uint32_t len = rd32(f, at);
            if (at + 4 + len > f.size() || len == 0) {
                t.problems.push_back("key/value entry past the end");
                break;
            }
            const std::string entry(f.begin() + at + 4, f.begin() + at + 4 + len);
            const size_t nul = entry.find('\0');
            need(nul != std::string::npos && nul > 0, "key not NUL-terminated");
            const std::string key = entry.substr(0, nul);
            need(previous.empty() || previous < key, "keys not sorted");
            previous = key;
            at += 4 + len;
            at = (at + 3) / 4 * 4;
        }
        need(at == size_t(kvdOff) + kvdLen, "key/value data length does not match its entries");
    }
    const uint64_t off = rd64(f, 80), len = rd64(f, 88), uncompressed = rd64(f, 96);
    const uint64_t align = blockBytes % 4 == 0 ? blockBytes : blockBytes * 4; // lcm(block, 4)
    need(align && off % align == 0, "level 0 not aligned to lcm(texel block size, 4)");
    need(off >= uint64_t(kvdOff) + kvdLen && off >= uint64_t(dfdOff) + dfdLen,
         "level data overlaps the descriptors");
    const uint64_t expected =
        uint64_t((t.width + blockW - 1) / blockW) * ((t.height + blockH - 1) / blockH) * blockBytes;
    need(len == expected, "level 0 byteLength != the image size");
    need(uncompressed == len, "uncompressedByteLength != byteLength without supercompression");
    need(off + len == f.size(), "bytes after the last level");
    if (off + len <= f.size()) t.data.assign(f.begin() + off, f.begin() + off + len);
    return t;
}

// binary16 -> float, sign included (written out; not src/bake's).
inline float halfBitsToFloat(uint16_t h) {
    const int e = (h >> 10) & 31, m = h & 1023;
    const float v = e == 0 ? std::ldexp(float(m), -24) : std::ldexp(float(1024 + m), e - 25);
    return (h & 0x8000) ? -v : v;
}

// Decodes one BC6H block (unsigned); returns false (and names the mode) unless it is mode 11.
inline bool decodeBc6hUnsigned(const uint8_t* block, float out[16][3], std::string* why) {
    auto bit = [&](int i) { return (block[i / 8] >> (i % 8)) & 1; };
    auto bits = [&](int from, int count) {
        uint32_t v = 0;
        for (int i = 0; i < count; ++i) v |= uint32_t(bit(from + i)) << i;
        return v;
    };
    // Mode: 2 bits when they are 00 or 01, else 5 bits; mode 11 is 0b00011 (0x03).
    const uint32_t m2 = bits(0, 2);
    const uint32_t mode = m2 < 2 ? m2 : bits(0, 5);
    if (mode != 0x03) {
        if (why) *why = "mode bits " + std::to_string(mode) + " (only mode 11 is decoded here)";
        return false;
    }
    // Mode 11: rw gw bw rx gx bx, 10 bits each, from bit 5; no delta transform.
    uint32_t e[2][3];
    for (int k = 0; k < 3; ++k) {
        e[0][k] = bits(5 + 10 * k, 10);
        e[1][k] = bits(35 + 10 * k, 10);
    }
    // Unquantize (unsigned, 10 bits).
    int u[2][3];
    for (int p = 0; p < 2; ++p)
        for (int k = 0; k < 3; ++k) {
            const int c = int(e[p][k]);
            u[p][k] = c == 0 ? 0 : c == 1023 ? 0xFFFF : ((c << 16) + 0x8000) >> 10;
        }
    static const int w[16] = {0, 4, 9, 13, 17, 21, 26, 30, 34, 38, 43, 47, 51, 55, 60, 64};
    int pos = 65;
    for (int t = 0; t < 16; ++t) {
        const int n = t == 0 ? 3 : 4; // the anchor's top index bit is implied 0
        const int index = int(bits(pos, n));
        pos += n;
        for (int k = 0; k < 3; ++k) {
            const int v = (u[0][k] * (64 - w[index]) + u[1][k] * w[index] + 32) >> 6;
            out[t][k] = halfBitsToFloat(uint16_t((v * 31) >> 6)); // unsigned finish: * 31/64
        }
    }
    if (pos != 128 && why) *why = "index bits do not end at bit 128";
    return pos == 128;
}

} // namespace meridian::test
