#include "app/demo_images.h"

#include "core/error.h"

#include <algorithm>
#include <cmath>

namespace meridian::app {

void drawLabel(Image8& image, const std::string& text, int scale, int x, int y) {
    const int pad = 2 * scale;
    fillRect(image, x, y, textWidth(text, scale) + 2 * pad, textHeight(text, scale) + 2 * pad,
             {0, 0, 0, 160});
    drawText(image, x + pad, y + pad, text, {255, 255, 255, 255}, scale);
}

Image8 resizeImage(const Image8& image, uint32_t width, uint32_t height) {
    if (image.width == 0 || image.height == 0 || image.rgba.empty())
        fail("resize: the source image is empty");
    if (width == 0 || height == 0) fail("resize: target size {}x{} has a zero side", width, height);
    if (width == image.width && height == image.height) return image;

    // 256-entry table: decoding every source pixel through pow() would dominate the cost.
    float toLinear[256];
    for (int i = 0; i < 256; ++i) toLinear[i] = srgb8ToLinear(uint8_t(i));

    Image8 out = makeImage8(width, height);
    const double sx = double(image.width) / width, sy = double(image.height) / height;
    for (uint32_t y = 0; y < height; ++y) {
        // Source rows [y0, y1) covered by this output row (at least one row when magnifying).
        const uint32_t y0 = std::min(image.height - 1, uint32_t(std::floor(y * sy)));
        const uint32_t y1 =
            std::max(y0 + 1, std::min(image.height, uint32_t(std::ceil((y + 1) * sy))));
        for (uint32_t x = 0; x < width; ++x) {
            const uint32_t x0 = std::min(image.width - 1, uint32_t(std::floor(x * sx)));
            const uint32_t x1 =
                std::max(x0 + 1, std::min(image.width, uint32_t(std::ceil((x + 1) * sx))));
            double r = 0, g = 0, b = 0, a = 0;
            for (uint32_t yy = y0; yy < y1; ++yy)
                for (uint32_t xx = x0; xx < x1; ++xx) {
                    const uint8_t* p = image.pixel(xx, yy);
                    r += toLinear[p[0]];
                    g += toLinear[p[1]];
                    b += toLinear[p[2]];
                    a += p[3];
                }
            const double n = double((y1 - y0) * (x1 - x0));
            uint8_t* q = out.pixel(x, y);
            q[0] = linearToSrgb8(float(r / n));
            q[1] = linearToSrgb8(float(g / n));
            q[2] = linearToSrgb8(float(b / n));
            q[3] = uint8_t(std::lround(a / n));
        }
    }
    return out;
}

void blit(Image8& dst, const Image8& src, int x, int y) {
    for (int sy = 0; sy < int(src.height); ++sy) {
        const int dy = y + sy;
        if (dy < 0 || dy >= int(dst.height)) continue;
        const int sx0 = std::max(0, -x);
        const int sx1 = std::min(int(src.width), int(dst.width) - x);
        if (sx1 <= sx0) continue;
        std::copy_n(src.pixel(uint32_t(sx0), uint32_t(sy)), size_t(sx1 - sx0) * 4,
                    dst.pixel(uint32_t(x + sx0), uint32_t(dy)));
    }
}

Image8 composeStrip(const std::vector<LabelledImage>& frames, int gap, Rgba8 background,
                    int labelScale) {
    if (frames.empty()) fail("time-lapse strip: no frames");
    uint32_t width = 0, height = 0;
    for (const LabelledImage& f : frames) {
        width += f.image.width;
        height = std::max(height, f.image.height);
    }
    width += uint32_t(gap) * uint32_t(frames.size() - 1);
    Image8 strip = makeImage8(width, height, background);
    int x = 0;
    for (const LabelledImage& f : frames) {
        Image8 frame = f.image;
        if (!f.label.empty()) drawLabel(frame, f.label, labelScale);
        blit(strip, frame, x, 0);
        x += int(f.image.width) + gap;
    }
    return strip;
}

Image8 composeSheet(const std::vector<LabelledImage>& cells, int columns, const std::string& title,
                    int gap, Rgba8 background) {
    if (cells.empty()) fail("contact sheet: no images");
    if (columns < 1) fail("contact sheet: {} columns, need at least 1", columns);
    const uint32_t cw = cells[0].image.width, ch = cells[0].image.height;
    const int cols = std::min(columns, int(cells.size()));
    const int rows = (int(cells.size()) + cols - 1) / cols;
    // Labels at scale 2 on cells wide enough for it, so the sheet reads at full size.
    const int scale = cw >= 400 ? 2 : 1;
    const int caption = textHeight("X", scale) + 6 * scale;
    const int titleBand = title.empty() ? 0 : textHeight(title, scale + 1) + 8 * scale;
    const uint32_t width = uint32_t(cols) * cw + uint32_t(cols + 1) * uint32_t(gap);
    const uint32_t height =
        uint32_t(titleBand) + uint32_t(rows) * (ch + uint32_t(caption)) + uint32_t(rows + 1) * gap;
    Image8 sheet = makeImage8(width, height, background);
    if (!title.empty())
        drawText(sheet, gap + 2 * scale, 4 * scale, title, {255, 255, 255, 255}, scale + 1);
    for (size_t i = 0; i < cells.size(); ++i) {
        const int col = int(i) % cols, row = int(i) / cols;
        const int x = gap + col * int(cw + gap);
        const int y = titleBand + gap + row * int(ch + caption + gap);
        const Image8& src = cells[i].image;
        if (src.width == cw && src.height == ch)
            blit(sheet, src, x, y);
        else
            blit(sheet, resizeImage(src, cw, ch), x, y);
        drawText(sheet, x + 2 * scale, y + int(ch) + 3 * scale, cells[i].label,
                 {230, 230, 230, 255}, scale);
    }
    return sheet;
}

} // namespace meridian::app
