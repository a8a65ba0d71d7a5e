// Image compositing for `meridian demo` (docs/demo.md): labels, scaling, side-by-side strips and
// contact sheets of 8-bit sRGB images. Everything works on core/image.h Image8 and draws text with
// its built-in bitmap font, so the pictures carry their own captions.
#pragma once

#include "core/image.h"

#include <string>
#include <vector>

namespace meridian::app {

// One picture with the caption drawn on it.
struct LabelledImage {
    Image8 image;
    std::string label;
};

// Draws `text` in the top-left corner of `image` on a dark translucent box (readable on any
// background). `scale` is drawText's font scale.
void drawLabel(Image8& image, const std::string& text, int scale = 1, int x = 4, int y = 4);

// Box-filtered resize to exactly width x height, averaging in linear light (an sRGB average of a
// bright and a dark pixel would come out too dark). Throws Error when the image is empty or a
// target side is 0.
Image8 resizeImage(const Image8& image, uint32_t width, uint32_t height);

// Copies `src` into `dst` with its top-left corner at (x, y), clipped to `dst`.
void blit(Image8& dst, const Image8& src, int x, int y);

// Frames side by side in one row, each with its label drawn on it, separated by `gap` pixels of
// `background`. Frames of different sizes are top-aligned; the strip is as tall as the tallest.
// Throws Error when `frames` is empty.
Image8 composeStrip(const std::vector<LabelledImage>& frames, int gap = 2,
                    Rgba8 background = {24, 24, 24, 255}, int labelScale = 1);

// A contact sheet: cells of equal size (the first image's) in rows of `columns`, each with its
// label under it in a caption band, and a title band on top when `title` is not empty. Images of
// another size are resized to the cell. Throws Error when `cells` is empty or columns < 1.
Image8 composeSheet(const std::vector<LabelledImage>& cells, int columns, const std::string& title,
                    int gap = 4, Rgba8 background = {24, 24, 24, 255});

} // namespace meridian::app
