// Images: sRGB transfer function, PNG and EXR round trips through files, the bitmap font.
#include "core/error.h"
#include "core/file.h"
#include "core/image.h"
#include "support/cli.h"

#include <gtest/gtest.h>

#include <cmath>

namespace meridian {
namespace {

TEST(Colour, SrgbTransferMatchesIec61966) {
    // Reference points of the piecewise curve: the ends, the linear segment, and mid-grey
    // (sRGB 0.5 is linear 0.214041...).
    EXPECT_FLOAT_EQ(srgbToLinear(0.0f), 0.0f);
    EXPECT_FLOAT_EQ(srgbToLinear(1.0f), 1.0f);
    EXPECT_NEAR(srgbToLinear(0.5f), 0.2140411f, 1e-6f);
    EXPECT_NEAR(srgbToLinear(0.04f), 0.04f / 12.92f, 1e-7f);
    EXPECT_NEAR(linearToSrgb(0.2140411f), 0.5f, 1e-6f);
    EXPECT_NEAR(linearToSrgb(0.002f), 0.002f * 12.92f, 1e-7f);
    // The two pieces meet: continuous at the break points.
    EXPECT_NEAR(linearToSrgb(0.0031308f - 1e-7f), linearToSrgb(0.0031308f + 1e-7f), 1e-5f);
    for (int i = 0; i <= 255; ++i) {
        float s = i / 255.0f;
        EXPECT_NEAR(linearToSrgb(srgbToLinear(s)), s, 2e-6f) << i;
        EXPECT_EQ(linearToSrgb8(srgb8ToLinear(uint8_t(i))), i);
    }
    EXPECT_EQ(linearToSrgb8(-1.0f), 0);
    EXPECT_EQ(linearToSrgb8(7.0f), 255);
    EXPECT_EQ(linearToSrgb8(std::nanf("")), 0);
}

TEST(Image, PngRoundTrip) {
    auto dir = test::testOutDir("image_png");
    Image8 image = makeImage8(7, 5, {10, 20, 30, 255});
    for (uint32_t y = 0; y < image.height; ++y)
        for (uint32_t x = 0; x < image.width; ++x) {
            uint8_t* p = image.pixel(x, y);
            p[0] = uint8_t(x * 30), p[1] = uint8_t(y * 50), p[2] = uint8_t(x ^ y), p[3] = 200;
        }
    writePng(dir / "a.png", image);
    Image8 back = readPng(dir / "a.png");
    EXPECT_EQ(back.width, 7u);
    EXPECT_EQ(back.height, 5u);
    EXPECT_EQ(back.rgba, image.rgba);
    // Only the final file is left: the temporary was renamed into place.
    int files = 0;
    for (auto& entry : std::filesystem::directory_iterator(dir)) files += entry.is_regular_file();
    EXPECT_EQ(files, 1);
}

TEST(Image, PngLinearConvertsToSrgbAndClamps) {
    auto dir = test::testOutDir("image_png_linear");
    ImageF image = makeImageF(3, 1);
    float values[3] = {srgb8ToLinear(128), 4.0f, -1.0f};
    for (uint32_t x = 0; x < 3; ++x) {
        float* p = image.pixel(x, 0);
        p[0] = p[1] = p[2] = values[x];
        p[3] = 1.0f;
    }
    writePngLinear(dir / "l.png", image);
    Image8 back = readPng(dir / "l.png");
    EXPECT_EQ(back.pixel(0, 0)[0], 128);
    EXPECT_EQ(back.pixel(1, 0)[1], 255);
    EXPECT_EQ(back.pixel(2, 0)[2], 0);
    EXPECT_EQ(back.pixel(2, 0)[3], 255);
}

TEST(Image, ExrRoundTripFloatAndHalf) {
    auto dir = test::testOutDir("image_exr");
    ImageF image = makeImageF(4, 3);
    for (uint32_t y = 0; y < 3; ++y)
        for (uint32_t x = 0; x < 4; ++x) {
            float* p = image.pixel(x, y);
            p[0] = 0.1f * x + 1e-3f;
            p[1] = 100.0f * y + 0.25f; // HDR values survive
            p[2] = 0.333333f;
            p[3] = 0.5f;
        }
    writeExr(dir / "f.exr", image, ExrPixel::Float);
    ImageF f = readExr(dir / "f.exr");
    ASSERT_EQ(f.width, 4u);
    ASSERT_EQ(f.height, 3u);
    EXPECT_EQ(f.rgba, image.rgba); // float is exact

    writeExr(dir / "h.exr", image, ExrPixel::Half);
    ImageF h = readExr(dir / "h.exr");
    ASSERT_EQ(h.rgba.size(), image.rgba.size());
    for (size_t i = 0; i < h.rgba.size(); ++i)
        EXPECT_NEAR(h.rgba[i], image.rgba[i], std::abs(image.rgba[i]) * 1e-3f + 1e-4f) << i;
    EXPECT_LT(std::filesystem::file_size(dir / "h.exr"), std::filesystem::file_size(dir / "f.exr"));
}

TEST(Image, ErrorsNameTheFile) {
    auto dir = test::testOutDir("image_errors");
    Image8 bad{4, 4, std::vector<uint8_t>(10)};
    try {
        writePng(dir / "bad.png", bad);
        FAIL() << "expected an error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("bad.png"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "bad.png"));
    EXPECT_THROW(writeExr(dir / "empty.exr", ImageF{}), Error);

    writeFileAtomic(dir / "junk.png", std::string("not a png at all"));
    try {
        readPng(dir / "junk.png");
        FAIL() << "expected an error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("junk.png"), std::string::npos) << e.what();
    }
    writeFileAtomic(dir / "junk.exr", std::string("not an exr"));
    EXPECT_THROW(readExr(dir / "junk.exr"), Error);
    EXPECT_THROW(readPng(dir / "missing.png"), Error);
    // Writing into a folder that cannot be created fails with the path in the message.
    writeFileAtomic(dir / "file", std::string("x"));
    EXPECT_THROW(writePng(dir / "file" / "sub.png", makeImage8(1, 1)), Error);
}

TEST(Image, DrawTextInksGlyphsAndClips) {
    Image8 image = makeImage8(64, 16, {0, 0, 0, 255});
    drawText(image, 1, 1, " ", {255, 255, 255, 255});
    int lit = 0;
    for (size_t i = 0; i < image.rgba.size(); i += 4) lit += image.rgba[i] != 0;
    EXPECT_EQ(lit, 0); // a space has no ink

    drawText(image, 0, 0, "I", {255, 255, 255, 255});
    // 'I': top row .###., middle rows ..#..
    EXPECT_EQ(image.pixel(0, 0)[0], 0);
    EXPECT_EQ(image.pixel(1, 0)[0], 255);
    EXPECT_EQ(image.pixel(3, 0)[0], 255);
    EXPECT_EQ(image.pixel(2, 3)[0], 255);
    EXPECT_EQ(image.pixel(1, 3)[0], 0);

    // Every printable character is distinct from every other and (but space) has ink.
    std::vector<std::vector<uint8_t>> seen;
    for (char c = 33; c < 127; ++c) {
        Image8 g = makeImage8(6, 8);
        drawText(g, 0, 0, std::string(1, c), {255, 255, 255, 255});
        int ink = 0;
        for (size_t i = 0; i < g.rgba.size(); i += 4) ink += g.rgba[i] != 0;
        EXPECT_GT(ink, 0) << c;
        for (const auto& other : seen) EXPECT_NE(other, g.rgba) << c;
        seen.push_back(g.rgba);
    }

    // Scale and size; drawing off the edges clips instead of writing out of bounds.
    EXPECT_EQ(textWidth("AB", 2), 24);
    EXPECT_EQ(textWidth("ABC\nD", 1), 18);
    EXPECT_EQ(textHeight("A\nB", 3), 48);
    drawText(image, -5, -5, "Meridian 12:00 {weather}", {255, 0, 0, 128}, 3);
    drawText(image, 60, 12, "edge", {0, 255, 0, 255}, 2);
    fillRect(image, -10, 0, 1000, 3, {1, 2, 3, 255});
    EXPECT_EQ(image.pixel(63, 2)[2], 3);
}

TEST(File, Crc32CheckValue) {
    // The standard check value of CRC-32/ISO-HDLC.
    std::string s = "123456789";
    EXPECT_EQ(crc32(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(s.data()), s.size())),
              0xCBF43926u);
    // Incremental use gives the same result.
    auto bytes = std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(s.data()), s.size());
    EXPECT_EQ(crc32(bytes.subspan(4), crc32(bytes.first(4))), 0xCBF43926u);
}

} // namespace
} // namespace meridian
