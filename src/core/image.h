// Images in memory and on disk: 8-bit RGBA (sRGB, for viewing) and float RGBA (linear, for data).
// Pixels are 4 channels (R, G, B, A), rows from top to bottom, no padding. Every write encodes to
// memory first and goes through writeFileAtomic, so no file is ever left half written. Errors
// (meridian::Error) name the file.
#pragma once

#include "core/colour.h"

#include <cstdint>
#include <filesystem>
#include <string_view>
#include <vector>

namespace meridian {

struct Image8 {
    uint32_t width = 0;
    uint32_t height = 0;
    std::vector<uint8_t> rgba; // width * height * 4 bytes, sRGB-encoded colour, straight alpha

    uint8_t* pixel(uint32_t x, uint32_t y) { return rgba.data() + (size_t(y) * width + x) * 4; }
    const uint8_t* pixel(uint32_t x, uint32_t y) const {
        return rgba.data() + (size_t(y) * width + x) * 4;
    }
};

struct ImageF {
    uint32_t width = 0;
    uint32_t height = 0;
    std::vector<float> rgba; // width * height * 4 floats, linear RGB, straight alpha

    float* pixel(uint32_t x, uint32_t y) { return rgba.data() + (size_t(y) * width + x) * 4; }
    const float* pixel(uint32_t x, uint32_t y) const {
        return rgba.data() + (size_t(y) * width + x) * 4;
    }
};

// A width x height image filled with one colour.
Image8 makeImage8(uint32_t width, uint32_t height, Rgba8 fill = {0, 0, 0, 255});
ImageF makeImageF(uint32_t width, uint32_t height, vec4 fill = vec4(0.0f, 0.0f, 0.0f, 1.0f));

// Linear float image -> 8-bit sRGB: colour through linearToSrgb8 (clamped to [0, 1]), alpha
// scaled linearly and clamped.
Image8 toSrgb8(const ImageF& image);

// PNG, 8-bit RGBA. Throws Error naming `path` when the image is inconsistent (rgba size is not
// width * height * 4, or empty) or the file cannot be written.
void writePng(const std::filesystem::path& path, const Image8& image);
// PNG from a linear image: converted with toSrgb8 first.
void writePngLinear(const std::filesystem::path& path, const ImageF& image);
// Reads any PNG (grey, grey+alpha, RGB, RGBA; 8 or 16 bits are reduced to 8) as RGBA 8-bit.
Image8 readPng(const std::filesystem::path& path);

// OpenEXR, scanline, ZIP compression, channels R, G, B, A, stored as 32-bit float or 16-bit half.
enum class ExrPixel { Float, Half };
void writeExr(const std::filesystem::path& path, const ImageF& image,
              ExrPixel pixel = ExrPixel::Float);
// Reads an OpenEXR file with R, G, B (and optionally A; 1 when missing) as RGBA float.
ImageF readExr(const std::filesystem::path& path);

// Drawing on viewing images (contact sheets, labels). Everything clips to the image.
void fillRect(Image8& image, int x, int y, int width, int height, Rgba8 colour);

// Draws `text` with the built-in 5x7 bitmap font, top-left corner at (x, y). Each glyph cell is
// 6 x 8 font pixels (one column and one row of spacing), each font pixel is scale x scale image
// pixels. '\n' starts a new line. Printable ASCII (32..126) is drawn; any other byte draws as '?'.
// Pixels are blended with the colour's alpha over the image.
void drawText(Image8& image, int x, int y, std::string_view text, Rgba8 colour, int scale = 1);
// Size in image pixels of `text` as drawText draws it (the widest line; lines * 8 * scale).
int textWidth(std::string_view text, int scale = 1);
int textHeight(std::string_view text, int scale = 1);

} // namespace meridian
