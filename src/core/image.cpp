#include "core/image.h"

#include "core/error.h"
#include "core/file.h"

#include <stb_image.h>
#include <stb_image_write.h>
#include <tinyexr.h>

#include <array>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>

namespace meridian {

namespace fs = std::filesystem;

namespace {

void checkImage(const fs::path& path, uint32_t width, uint32_t height, size_t values) {
    if (width == 0 || height == 0)
        fail("{}: cannot write an empty image ({}x{})", path.string(), width, height);
    if (width > uint32_t(std::numeric_limits<int>::max() / 4) ||
        height > uint32_t(std::numeric_limits<int>::max()))
        fail("{}: image {}x{} is too large to encode", path.string(), width, height);
    if (values != size_t(width) * height * 4)
        fail("{}: image data holds {} values, a {}x{} RGBA image needs {}", path.string(), values,
             width, height, size_t(width) * height * 4);
}

void appendBytes(void* context, void* data, int size) {
    auto* out = static_cast<std::vector<uint8_t>*>(context);
    const auto* bytes = static_cast<const uint8_t*>(data);
    out->insert(out->end(), bytes, bytes + size);
}

std::string exrError(const char* err) {
    std::string message = err ? err : "unknown error";
    if (err) FreeEXRErrorMessage(err);
    return message;
}

} // namespace

Image8 makeImage8(uint32_t width, uint32_t height, Rgba8 fill) {
    Image8 image{width, height, std::vector<uint8_t>(size_t(width) * height * 4)};
    for (size_t i = 0; i < image.rgba.size(); i += 4) {
        image.rgba[i + 0] = fill.r;
        image.rgba[i + 1] = fill.g;
        image.rgba[i + 2] = fill.b;
        image.rgba[i + 3] = fill.a;
    }
    return image;
}

ImageF makeImageF(uint32_t width, uint32_t height, vec4 fill) {
    ImageF image{width, height, std::vector<float>(size_t(width) * height * 4)};
    for (size_t i = 0; i < image.rgba.size(); i += 4)
        for (int c = 0; c < 4; ++c) image.rgba[i + c] = fill[c];
    return image;
}

Image8 toSrgb8(const ImageF& image) {
    Image8 out{image.width, image.height, std::vector<uint8_t>(image.rgba.size())};
    for (size_t i = 0; i + 3 < image.rgba.size(); i += 4) {
        for (int c = 0; c < 3; ++c) out.rgba[i + c] = linearToSrgb8(image.rgba[i + c]);
        float a = image.rgba[i + 3];
        out.rgba[i + 3] = !(a > 0.0f) ? 0 : a >= 1.0f ? 255 : uint8_t(a * 255.0f + 0.5f);
    }
    return out;
}

void writePng(const fs::path& path, const Image8& image) {
    checkImage(path, image.width, image.height, image.rgba.size());
    std::vector<uint8_t> bytes;
    if (!stbi_write_png_to_func(appendBytes, &bytes, int(image.width), int(image.height), 4,
                                image.rgba.data(), int(image.width) * 4))
        fail("{}: PNG encoding failed", path.string());
    writeFileAtomic(path, bytes);
}

void writePngLinear(const fs::path& path, const ImageF& image) {
    checkImage(path, image.width, image.height, image.rgba.size());
    writePng(path, toSrgb8(image));
}

Image8 readPng(const fs::path& path) {
    std::vector<uint8_t> bytes = readFile(path);
    if (bytes.size() > size_t(std::numeric_limits<int>::max()))
        fail("{}: file too large for the PNG decoder", path.string());
    int w = 0, h = 0, channels = 0;
    std::unique_ptr<stbi_uc, void (*)(void*)> data(
        stbi_load_from_memory(bytes.data(), int(bytes.size()), &w, &h, &channels, 4),
        stbi_image_free);
    if (!data) fail("{}: cannot decode image: {}", path.string(), stbi_failure_reason());
    Image8 image{uint32_t(w), uint32_t(h), {}};
    image.rgba.assign(data.get(), data.get() + size_t(w) * h * 4);
    return image;
}

void writeExr(const fs::path& path, const ImageF& image, ExrPixel pixel) {
    checkImage(path, image.width, image.height, image.rgba.size());
    const size_t count = size_t(image.width) * image.height;

    // tinyexr takes one plane per channel; viewers expect the channels in name order (A, B, G, R).
    static constexpr std::array<int, 4> kSource = {3, 2, 1, 0};
    static constexpr std::array<const char*, 4> kNames = {"A", "B", "G", "R"};
    std::array<std::vector<float>, 4> planes;
    std::array<unsigned char*, 4> planePtrs{};
    for (int c = 0; c < 4; ++c) {
        planes[c].resize(count);
        for (size_t i = 0; i < count; ++i) planes[c][i] = image.rgba[i * 4 + kSource[c]];
        planePtrs[c] = reinterpret_cast<unsigned char*>(planes[c].data());
    }

    EXRImage exrImage;
    InitEXRImage(&exrImage);
    exrImage.num_channels = 4;
    exrImage.images = planePtrs.data();
    exrImage.width = int(image.width);
    exrImage.height = int(image.height);

    EXRHeader header;
    InitEXRHeader(&header);
    std::array<EXRChannelInfo, 4> channels{};
    std::array<int, 4> inputTypes{};
    std::array<int, 4> storedTypes{};
    for (int c = 0; c < 4; ++c) {
        std::strncpy(channels[c].name, kNames[c], sizeof(channels[c].name) - 1);
        inputTypes[c] = TINYEXR_PIXELTYPE_FLOAT;
        storedTypes[c] = pixel == ExrPixel::Half ? TINYEXR_PIXELTYPE_HALF : TINYEXR_PIXELTYPE_FLOAT;
    }
    header.num_channels = 4;
    header.channels = channels.data();
    header.pixel_types = inputTypes.data();
    header.requested_pixel_types = storedTypes.data();
    header.compression_type = TINYEXR_COMPRESSIONTYPE_ZIP;

    unsigned char* memory = nullptr;
    const char* err = nullptr;
    size_t size = SaveEXRImageToMemory(&exrImage, &header, &memory, &err);
    if (size == 0 || !memory) fail("{}: EXR encoding failed: {}", path.string(), exrError(err));
    std::unique_ptr<unsigned char, void (*)(void*)> owned(memory, std::free);
    writeFileAtomic(path, std::span<const uint8_t>(memory, size));
}

ImageF readExr(const fs::path& path) {
    std::vector<uint8_t> bytes = readFile(path);
    float* data = nullptr;
    int w = 0, h = 0;
    const char* err = nullptr;
    int rc = LoadEXRFromMemory(&data, &w, &h, bytes.data(), bytes.size(), &err);
    if (rc != TINYEXR_SUCCESS || !data)
        fail("{}: cannot decode EXR: {}", path.string(), exrError(err));
    std::unique_ptr<float, void (*)(void*)> owned(data, std::free);
    ImageF image{uint32_t(w), uint32_t(h), {}};
    image.rgba.assign(data, data + size_t(w) * h * 4);
    return image;
}

// ---- drawing ----------------------------------------------------------------------------------

namespace {

// The built-in 5x7 font for printable ASCII 32..126, drawn for this project: 7 rows of 5 columns,
// '#' is ink, '.' is paper, rows separated by spaces for reading.
constexpr std::array<const char*, 95> kGlyphArt = {
    "..... ..... ..... ..... ..... ..... .....", // ' '
    "..#.. ..#.. ..#.. ..#.. ..#.. ..... ..#..", // !
    ".#.#. .#.#. .#.#. ..... ..... ..... .....", // "
    ".#.#. .#.#. ##### .#.#. ##### .#.#. .#.#.", // #
    "..#.. .#### #.#.. .###. ..#.# ####. ..#..", // $
    "##... ##..# ...#. ..#.. .#... #..## ...##", // %
    ".##.. #..#. #.#.. .#... #.#.# #..#. .##.#", // &
    "..#.. ..#.. .#... ..... ..... ..... .....", // '
    "...#. ..#.. .#... .#... .#... ..#.. ...#.", // (
    ".#... ..#.. ...#. ...#. ...#. ..#.. .#...", // )
    "..... ..#.. #.#.# .###. #.#.# ..#.. .....", // *
    "..... ..#.. ..#.. ##### ..#.. ..#.. .....", // +
    "..... ..... ..... ..... .##.. ..#.. .#...", // ,
    "..... ..... ..... ##### ..... ..... .....", // -
    "..... ..... ..... ..... ..... .##.. .##..", // .
    "..... ....# ...#. ..#.. .#... #.... .....", // /
    ".###. #...# #..## #.#.# ##..# #...# .###.", // 0
    "..#.. .##.. ..#.. ..#.. ..#.. ..#.. .###.", // 1
    ".###. #...# ....# ...#. ..#.. .#... #####", // 2
    "##### ...#. ..#.. ...#. ....# #...# .###.", // 3
    "...#. ..##. .#.#. #..#. ##### ...#. ...#.", // 4
    "##### #.... ####. ....# ....# #...# .###.", // 5
    "..##. .#... #.... ####. #...# #...# .###.", // 6
    "##### ....# ...#. ..#.. .#... .#... .#...", // 7
    ".###. #...# #...# .###. #...# #...# .###.", // 8
    ".###. #...# #...# .#### ....# ...#. .##..", // 9
    "..... .##.. .##.. ..... .##.. .##.. .....", // :
    "..... .##.. .##.. ..... .##.. ..#.. .#...", // ;
    "...#. ..#.. .#... #.... .#... ..#.. ...#.", // <
    "..... ..... ##### ..... ##### ..... .....", // =
    ".#... ..#.. ...#. ....# ...#. ..#.. .#...", // >
    ".###. #...# ....# ...#. ..#.. ..... ..#..", // ?
    ".###. #...# ....# .##.# #.#.# #.#.# .###.", // @
    ".###. #...# #...# ##### #...# #...# #...#", // A
    "####. #...# #...# ####. #...# #...# ####.", // B
    ".###. #...# #.... #.... #.... #...# .###.", // C
    "###.. #..#. #...# #...# #...# #..#. ###..", // D
    "##### #.... #.... ####. #.... #.... #####", // E
    "##### #.... #.... ####. #.... #.... #....", // F
    ".###. #...# #.... #.### #...# #...# .####", // G
    "#...# #...# #...# ##### #...# #...# #...#", // H
    ".###. ..#.. ..#.. ..#.. ..#.. ..#.. .###.", // I
    "..### ...#. ...#. ...#. ...#. #..#. .##..", // J
    "#...# #..#. #.#.. ##... #.#.. #..#. #...#", // K
    "#.... #.... #.... #.... #.... #.... #####", // L
    "#...# ##.## #.#.# #.#.# #...# #...# #...#", // M
    "#...# #...# ##..# #.#.# #..## #...# #...#", // N
    ".###. #...# #...# #...# #...# #...# .###.", // O
    "####. #...# #...# ####. #.... #.... #....", // P
    ".###. #...# #...# #...# #.#.# #..#. .##.#", // Q
    "####. #...# #...# ####. #.#.. #..#. #...#", // R
    ".#### #.... #.... .###. ....# ....# ####.", // S
    "##### ..#.. ..#.. ..#.. ..#.. ..#.. ..#..", // T
    "#...# #...# #...# #...# #...# #...# .###.", // U
    "#...# #...# #...# #...# #...# .#.#. ..#..", // V
    "#...# #...# #...# #.#.# #.#.# #.#.# .#.#.", // W
    "#...# #...# .#.#. ..#.. .#.#. #...# #...#", // X
    "#...# #...# .#.#. ..#.. ..#.. ..#.. ..#..", // Y
    "##### ....# ...#. ..#.. .#... #.... #####", // Z
    ".###. .#... .#... .#... .#... .#... .###.", // [
    "..... #.... .#... ..#.. ...#. ....# .....", // backslash
    ".###. ...#. ...#. ...#. ...#. ...#. .###.", // ]
    "..#.. .#.#. #...# ..... ..... ..... .....", // ^
    "..... ..... ..... ..... ..... ..... #####", // _
    ".#... ..#.. ...#. ..... ..... ..... .....", // `
    "..... ..... .###. ....# .#### #...# .####", // a
    "#.... #.... #.##. ##..# #...# #...# ####.", // b
    "..... ..... .###. #.... #.... #...# .###.", // c
    "....# ....# .##.# #..## #...# #...# .####", // d
    "..... ..... .###. #...# ##### #.... .###.", // e
    "..##. .#..# .#... ###.. .#... .#... .#...", // f
    "..... .#### #...# #...# .#### ....# .###.", // g
    "#.... #.... #.##. ##..# #...# #...# #...#", // h
    "..#.. ..... .##.. ..#.. ..#.. ..#.. .###.", // i
    "...#. ..... ..##. ...#. ...#. #..#. .##..", // j
    "#.... #.... #..#. #.#.. ##... #.#.. #..#.", // k
    ".##.. ..#.. ..#.. ..#.. ..#.. ..#.. .###.", // l
    "..... ..... ##.#. #.#.# #.#.# #...# #...#", // m
    "..... ..... #.##. ##..# #...# #...# #...#", // n
    "..... ..... .###. #...# #...# #...# .###.", // o
    "..... ..... ####. #...# ####. #.... #....", // p
    "..... ..... .##.# #..## .#### ....# ....#", // q
    "..... ..... #.##. ##..# #.... #.... #....", // r
    "..... ..... .###. #.... .###. ....# ####.", // s
    ".#... .#... ###.. .#... .#... .#..# ..##.", // t
    "..... ..... #...# #...# #...# #..## .##.#", // u
    "..... ..... #...# #...# #...# .#.#. ..#..", // v
    "..... ..... #...# #...# #.#.# #.#.# .#.#.", // w
    "..... ..... #...# .#.#. ..#.. .#.#. #...#", // x
    "..... ..... #...# #...# .#### ....# .###.", // y
    "..... ..... ##### ...#. ..#.. .#... #####", // z
    "...#. ..#.. ..#.. .#... ..#.. ..#.. ...#.", // {
    "..#.. ..#.. ..#.. ..#.. ..#.. ..#.. ..#..", // |
    ".#... ..#.. ..#.. ...#. ..#.. ..#.. .#...", // }
    "..... ..... .#... #.#.# ...#. ..... .....", // ~
};

constexpr int kGlyphW = 5, kGlyphH = 7, kCellW = 6, kCellH = 8;

// Glyph rows as bit masks (bit 4 = leftmost column). Built at compile time: a malformed art
// string (wrong length, stray character) stops the build instead of drawing garbage.
using GlyphRows = std::array<uint8_t, kGlyphH>;
constexpr std::array<GlyphRows, 95> buildFont() {
    std::array<GlyphRows, 95> font{};
    for (size_t g = 0; g < kGlyphArt.size(); ++g) {
        const char* s = kGlyphArt[g];
        int row = 0, col = 0;
        for (; *s; ++s) {
            if (*s == ' ') {
                if (col != kGlyphW) throw "glyph row is not 5 columns wide";
                ++row;
                col = 0;
                continue;
            }
            if (*s != '#' && *s != '.') throw "glyph art holds a character other than # . space";
            if (row >= kGlyphH || col >= kGlyphW) throw "glyph art is larger than 5x7";
            if (*s == '#') font[g][row] |= uint8_t(1u << (kGlyphW - 1 - col));
            ++col;
        }
        if (row != kGlyphH - 1 || col != kGlyphW) throw "glyph art is not 7 rows of 5";
    }
    return font;
}
constexpr std::array<GlyphRows, 95> kFont = buildFont();

void blendPixel(Image8& image, int x, int y, Rgba8 c) {
    if (x < 0 || y < 0 || x >= int(image.width) || y >= int(image.height)) return;
    uint8_t* p = image.pixel(uint32_t(x), uint32_t(y));
    if (c.a == 255) {
        p[0] = c.r, p[1] = c.g, p[2] = c.b, p[3] = 255;
        return;
    }
    // Straight-alpha "over", in 8-bit sRGB: good enough for labels on a contact sheet.
    const int a = c.a;
    p[0] = uint8_t((c.r * a + p[0] * (255 - a) + 127) / 255);
    p[1] = uint8_t((c.g * a + p[1] * (255 - a) + 127) / 255);
    p[2] = uint8_t((c.b * a + p[2] * (255 - a) + 127) / 255);
    p[3] = uint8_t(a + (p[3] * (255 - a) + 127) / 255);
}

} // namespace

void fillRect(Image8& image, int x, int y, int width, int height, Rgba8 colour) {
    const int x0 = std::max(x, 0), y0 = std::max(y, 0);
    const int x1 = std::min<long long>(static_cast<long long>(x) + width, image.width);
    const int y1 = std::min<long long>(static_cast<long long>(y) + height, image.height);
    for (int py = y0; py < y1; ++py)
        for (int px = x0; px < x1; ++px) blendPixel(image, px, py, colour);
}

void drawText(Image8& image, int x, int y, std::string_view text, Rgba8 colour, int scale) {
    scale = std::max(scale, 1);
    int penX = x, penY = y;
    for (char ch : text) {
        if (ch == '\n') {
            penX = x;
            penY += kCellH * scale;
            continue;
        }
        unsigned code = static_cast<unsigned char>(ch);
        if (code < 32 || code > 126) code = '?';
        const GlyphRows& rows = kFont[code - 32];
        for (int row = 0; row < kGlyphH; ++row)
            for (int col = 0; col < kGlyphW; ++col)
                if (rows[row] & (1u << (kGlyphW - 1 - col)))
                    fillRect(image, penX + col * scale, penY + row * scale, scale, scale, colour);
        penX += kCellW * scale;
    }
}

int textWidth(std::string_view text, int scale) {
    scale = std::max(scale, 1);
    int widest = 0, current = 0;
    for (char ch : text) {
        if (ch == '\n') {
            widest = std::max(widest, current);
            current = 0;
        } else {
            ++current;
        }
    }
    return std::max(widest, current) * kCellW * scale;
}

int textHeight(std::string_view text, int scale) {
    if (text.empty()) return 0;
    int lines = 1;
    for (char ch : text) lines += ch == '\n';
    return lines * kCellH * std::max(scale, 1);
}

} // namespace meridian
