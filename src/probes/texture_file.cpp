#include "probes/texture_file.h"

#include "core/error.h"

#include <cstring>
#include <string>

namespace meridian::probes {

namespace {

void put32(std::vector<uint8_t>& b, uint32_t v) {
    for (int i = 0; i < 4; ++i) b.push_back(uint8_t(v >> (8 * i)));
}
void put64(std::vector<uint8_t>& b, uint64_t v) {
    for (int i = 0; i < 8; ++i) b.push_back(uint8_t(v >> (8 * i)));
}
void set32(std::vector<uint8_t>& b, size_t at, uint32_t v) {
    for (int i = 0; i < 4; ++i) b[at + i] = uint8_t(v >> (8 * i));
}
void set64(std::vector<uint8_t>& b, size_t at, uint64_t v) {
    for (int i = 0; i < 8; ++i) b[at + i] = uint8_t(v >> (8 * i));
}

void checkData(TexelFormat format, uint32_t width, uint32_t height, size_t bytes,
               const char* what) {
    if (width == 0 || height == 0) fail("{}: empty image ({} x {})", what, width, height);
    if (bytes != imageBytes(format, width, height))
        fail("{}: {} bytes of image data for {} x {} (expected {})", what, bytes, width, height,
             imageBytes(format, width, height));
}

} // namespace

size_t imageBytes(TexelFormat format, uint32_t width, uint32_t height) {
    if (format == TexelFormat::Rgba8Unorm) return size_t(width) * height * 4;
    return size_t((width + 3) / 4) * ((height + 3) / 4) * 16;
}

std::vector<uint8_t> ddsFile(TexelFormat format, uint32_t width, uint32_t height,
                             std::span<const uint8_t> data) {
    checkData(format, width, height, data.size(), "DDS");
    const bool compressed = format == TexelFormat::Bc6hUfloat;
    std::vector<uint8_t> out;
    out.reserve(148 + data.size());
    out.insert(out.end(), {'D', 'D', 'S', ' '});
    // DDS_HEADER (124 bytes). Flags: CAPS | HEIGHT | WIDTH | PIXELFORMAT | MIPMAPCOUNT, and PITCH
    // (bytes per row, uncompressed) or LINEARSIZE (bytes of the top level, compressed).
    put32(out, 124);
    put32(out, 0x1 | 0x2 | 0x4 | 0x1000 | 0x20000 | (compressed ? 0x80000 : 0x8));
    put32(out, height);
    put32(out, width);
    put32(out, compressed ? uint32_t(data.size()) : width * 4); // dwPitchOrLinearSize
    put32(out, 0);                                              // dwDepth
    put32(out, 1);                                              // dwMipMapCount
    for (int i = 0; i < 11; ++i) put32(out, 0);                 // dwReserved1
    // DDS_PIXELFORMAT: FourCC "DX10" says a DDS_HEADER_DXT10 follows and names the format.
    put32(out, 32);
    put32(out, 0x4); // DDPF_FOURCC
    out.insert(out.end(), {'D', 'X', '1', '0'});
    for (int i = 0; i < 5; ++i) put32(out, 0); // dwRGBBitCount and the four masks
    put32(out, 0x1000);                        // dwCaps: DDSCAPS_TEXTURE
    for (int i = 0; i < 4; ++i) put32(out, 0); // dwCaps2, dwCaps3, dwCaps4, dwReserved2
    // DDS_HEADER_DXT10.
    put32(out, compressed ? kDxgiBc6hUf16 : kDxgiR8G8B8A8Unorm);
    put32(out, 3); // D3D10_RESOURCE_DIMENSION_TEXTURE2D
    put32(out, 0); // miscFlag
    put32(out, 1); // arraySize
    // miscFlags2: DDS_ALPHA_MODE_CUSTOM (4) for RGBA8, whose alpha is the 4th basis direction and
    // not a coverage; BC6H has no alpha (DDS_ALPHA_MODE_UNKNOWN, 0).
    put32(out, compressed ? 0 : 4);
    out.insert(out.end(), data.begin(), data.end());
    return out;
}

std::vector<uint8_t> ktx2File(TexelFormat format, uint32_t width, uint32_t height,
                              std::span<const uint8_t> data) {
    checkData(format, width, height, data.size(), "KTX2");
    const bool compressed = format == TexelFormat::Bc6hUfloat;
    std::vector<uint8_t> out;
    // Identifier: «KTX 20»\r\n\x1A\n (KTX 2.0 §3.1).
    out.insert(out.end(), {0xAB, 0x4B, 0x54, 0x58, 0x20, 0x32, 0x30, 0xBB, 0x0D, 0x0A, 0x1A, 0x0A});
    put32(out, compressed ? kVkBc6hUfloatBlock : kVkR8G8B8A8Unorm); // vkFormat
    put32(out, 1);      // typeSize: 1 for 8-bit and block-compressed formats
    put32(out, width);  // pixelWidth
    put32(out, height); // pixelHeight
    put32(out, 0);      // pixelDepth: 0 for a 2D texture
    put32(out, 0);      // layerCount: 0, not an array
    put32(out, 1);      // faceCount
    put32(out, 1);      // levelCount
    put32(out, 0);      // supercompressionScheme: none
    const size_t indexAt = out.size();
    for (int i = 0; i < 4; ++i) put32(out, 0); // dfdByteOffset/Length, kvdByteOffset/Length
    put64(out, 0);                             // sgdByteOffset (no supercompression data)
    put64(out, 0);                             // sgdByteLength
    const size_t levelAt = out.size();
    for (int i = 0; i < 3; ++i) put64(out, 0); // level 0: byteOffset, byteLength, uncompressed

    // The DFD: dfdTotalSize, then one basic descriptor block (KDFS 1.3 §5).
    const size_t dfdAt = out.size();
    const uint32_t samples = compressed ? 1 : 4;
    const uint32_t blockSize = 24 + 16 * samples;
    put32(out, 4 + blockSize);                   // dfdTotalSize
    put32(out, 0);                               // vendorId 0 (Khronos), descriptorType 0 (basic)
    put32(out, 2 | (blockSize << 16));           // versionNumber 2 (KDFS 1.3), descriptorBlockSize
    const uint32_t model = compressed ? 131 : 1; // KHR_DF_MODEL_BC6H, KHR_DF_MODEL_RGBSDA
    // colorPrimaries BT709 (1), transferFunction LINEAR (1), flags ALPHA_STRAIGHT (0).
    put32(out, model | (1u << 8) | (1u << 16));
    put32(out, compressed ? (3u | (3u << 8)) : 0u); // texelBlockDimension0..3 (size - 1)
    put32(out, compressed ? 16u : 4u);              // bytesPlane0 (bytes per texel block)
    put32(out, 0);                                  // bytesPlane4..7
    if (compressed) {
        // One 128-bit sample, channel KHR_DF_CHANNEL_BC6H_COLOR (0) with the FLOAT qualifier
        // (0x80); its lower and upper are the float bit patterns of 0.0 and 1.0 (unsigned).
        put32(out, 0 | (127u << 16) | (0x80u << 24));
        put32(out, 0); // samplePosition0..3
        put32(out, 0x00000000);
        put32(out, 0x3F800000);
    } else {
        // R, G, B, A (channel ids 0, 1, 2, 15), 8 bits each at bit offsets 0, 8, 16, 24.
        const uint32_t channel[4] = {0, 1, 2, 15};
        for (uint32_t i = 0; i < 4; ++i) {
            put32(out, (8 * i) | (7u << 16) | (channel[i] << 24));
            put32(out, 0);
            put32(out, 0);
            put32(out, 255);
        }
    }
    const uint32_t dfdBytes = uint32_t(out.size() - dfdAt);

    // Key/value data: one entry, KTXwriter (KTX 2.0 §3.11.10): keyAndValueByteLength, the key and
    // its NUL, the value (NUL-terminated UTF-8), padding to 4 bytes.
    const size_t kvdAt = out.size();
    const std::string key = "KTXwriter", value = std::string("meridian ") + MERIDIAN_VERSION;
    put32(out, uint32_t(key.size() + 1 + value.size() + 1));
    out.insert(out.end(), key.begin(), key.end());
    out.push_back(0);
    out.insert(out.end(), value.begin(), value.end());
    out.push_back(0);
    while (out.size() % 4) out.push_back(0);
    const uint32_t kvdBytes = uint32_t(out.size() - kvdAt);

    // Level data aligned to lcm(texel block size, 4): 4 for RGBA8, 16 for BC6H (§3.9.7 "mip
    // level alignment"), with zero padding before it.
    const size_t align = compressed ? 16 : 4;
    while (out.size() % align) out.push_back(0);
    const size_t dataAt = out.size();
    out.insert(out.end(), data.begin(), data.end());

    set32(out, indexAt + 0, uint32_t(dfdAt));
    set32(out, indexAt + 4, dfdBytes);
    set32(out, indexAt + 8, uint32_t(kvdAt));
    set32(out, indexAt + 12, kvdBytes);
    set64(out, levelAt + 0, dataAt);
    set64(out, levelAt + 8, data.size());
    set64(out, levelAt + 16, data.size()); // uncompressedByteLength: no supercompression
    return out;
}

} // namespace meridian::probes
