// The export's texture files and BC6H encoder (src/probes/texture_file.*, src/probes/bc6h.*), read
// back with the test's own readers written from the specifications (support/texture_check.h).
#include "core/error.h"
#include "probes/bc6h.h"
#include "probes/export.h"
#include "probes/texture_file.h"
#include "support/texture_check.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace meridian::test {
namespace {

TEST(Half, EveryFiniteUnsignedHalfRoundTrips) {
    for (uint32_t h = 0; h <= 0x7BFF; ++h) {
        const float f = probes::halfToFloat(uint16_t(h));
        ASSERT_EQ(f, halfBitsToFloat(uint16_t(h))) << h;
        ASSERT_EQ(probes::floatToHalfUnsigned(f), h) << h;
    }
}

TEST(Half, RoundsToNearestAndClamps) {
    // 1 + 2^-11 is halfway between 1 and the next half (1 + 2^-10): ties go to the even (1.0).
    EXPECT_EQ(probes::floatToHalfUnsigned(1.0f + std::ldexp(1.0f, -11)), 0x3C00);
    EXPECT_EQ(probes::floatToHalfUnsigned(1.0f + 1.5f * std::ldexp(1.0f, -11)), 0x3C01);
    EXPECT_EQ(probes::floatToHalfUnsigned(1e9f), 0x7BFF);
    EXPECT_EQ(probes::floatToHalfUnsigned(-1.0f), 0);
    EXPECT_EQ(probes::floatToHalfUnsigned(std::nanf("")), 0);
    EXPECT_EQ(probes::floatToHalfUnsigned(std::ldexp(1.0f, -24)), 1); // smallest subnormal
    EXPECT_EQ(probes::floatToHalfUnsigned(std::ldexp(1.0f, -26)), 0); // below half of it
}

using Values = std::array<float, 16>;

// A block whose values lie within `octaves` of each other (2^-7 to 2^0.6 at the base).
Values smoothBlock(std::mt19937& rng, float octaves) {
    std::uniform_real_distribution<float> base(0.01f, 1.5f), t(0.0f, 1.0f);
    const float b = base(rng);
    Values v{};
    for (float& x : v) x = b * std::exp2(octaves * t(rng));
    return v;
}

Values ones() {
    Values w;
    w.fill(1.0f);
    return w;
}

TEST(Bc6h, SpecDecoderReadsWhatTheEncoderSays) {
    // Grey: the test's decoder (written from the specification) gives the encoder's values in
    // all three channels.
    std::mt19937 rng(7);
    for (int i = 0; i < 500; ++i) {
        const probes::Bc6hBlock b =
            probes::encodeBc6hGreyBlock(smoothBlock(rng, float(i % 7)), ones());
        float out[16][3];
        std::string why;
        ASSERT_TRUE(decodeBc6hUnsigned(b.bytes.data(), out, &why)) << why;
        for (int t = 0; t < 16; ++t)
            for (int k = 0; k < 3; ++k) ASSERT_EQ(out[t][k], b.decoded[t]) << i << " " << t;
    }
}

TEST(Bc6h, RelativeErrorFollowsTheBlocksRange) {
    // 16 levels evenly spaced on the half bit pattern over R octaves (1024 patterns each): a
    // value is at most half a level step, R * 1024 / 30 patterns, off, and d patterns are a
    // relative error of at most d / 1024 (at the bottom of a binade, where the significand is
    // 1): R / 30 (R = 1: 3.3 %); plus the endpoints' 10-bit rounding (half a step: 15.5
    // patterns, 1.5 %).
    for (const float octaves : {1.0f, 3.0f}) {
        std::mt19937 rng(11);
        std::vector<double> errors;
        for (int i = 0; i < 500; ++i) {
            const Values v = smoothBlock(rng, octaves);
            const probes::Bc6hBlock b = probes::encodeBc6hGreyBlock(v, ones());
            for (int t = 0; t < 16; ++t) errors.push_back(std::abs(b.decoded[t] - v[t]) / v[t]);
        }
        std::sort(errors.begin(), errors.end());
        const double p95 = errors[errors.size() * 95 / 100], max = errors.back();
        const double bound = octaves / 30.0 + 0.015;
        std::printf("BC6H grey blocks (%.0f octaves): p95 %.3f %%, max %.3f %%, bound %.3f %%\n",
                    octaves, 100 * p95, 100 * max, 100 * bound);
        EXPECT_LT(max, bound);
        EXPECT_LT(p95, octaves / 30.0);
    }
}

TEST(Bc6h, ZeroWeightTexelsDoNotSpoilTheOthers) {
    // Half the block is zero (empty probes) and marked as not mattering: the rest is fitted as
    // if alone. With weight 1 for the zeros the same block would be fitted from 0 up.
    std::mt19937 rng(3);
    Values v = smoothBlock(rng, 0.5f), w = ones();
    for (int t = 0; t < 8; ++t) v[t] = w[t] = 0.0f;
    const probes::Bc6hBlock masked = probes::encodeBc6hGreyBlock(v, w);
    const probes::Bc6hBlock plain = probes::encodeBc6hGreyBlock(v, ones());
    double maskedMax = 0.0, plainMax = 0.0;
    for (int t = 8; t < 16; ++t) {
        maskedMax = std::max(maskedMax, double(std::abs(masked.decoded[t] - v[t]) / v[t]));
        plainMax = std::max(plainMax, double(std::abs(plain.decoded[t] - v[t]) / v[t]));
    }
    EXPECT_LT(maskedMax, 0.03);
    EXPECT_GT(plainMax, maskedMax);
}

TEST(TextureFiles, DdsRgba8RoundTrips) {
    std::vector<uint8_t> data(6 * 5 * 4);
    for (size_t i = 0; i < data.size(); ++i) data[i] = uint8_t(i * 7);
    const ParsedTexture t = parseDds(probes::ddsFile(probes::TexelFormat::Rgba8Unorm, 6, 5, data));
    EXPECT_TRUE(t.problems.empty()) << t.problems.front();
    EXPECT_EQ(t.format, 28u);
    EXPECT_EQ(t.width, 6u);
    EXPECT_EQ(t.height, 5u);
    EXPECT_EQ(t.data, data);
}

TEST(TextureFiles, Ktx2FollowsTheFileRules) {
    std::vector<uint8_t> rgba(6 * 5 * 4, 9), blocks(2 * 2 * 16, 3);
    const ParsedTexture a =
        parseKtx2(probes::ktx2File(probes::TexelFormat::Rgba8Unorm, 6, 5, rgba));
    for (const std::string& p : a.problems) ADD_FAILURE() << "RGBA8: " << p;
    EXPECT_EQ(a.format, 37u);
    EXPECT_EQ(a.data, rgba);
    const ParsedTexture b =
        parseKtx2(probes::ktx2File(probes::TexelFormat::Bc6hUfloat, 6, 5, blocks));
    for (const std::string& p : b.problems) ADD_FAILURE() << "BC6H: " << p;
    EXPECT_EQ(b.format, 143u);
    EXPECT_EQ(b.width, 6u);
    EXPECT_EQ(b.data, blocks);
    const ParsedTexture d =
        parseDds(probes::ddsFile(probes::TexelFormat::Bc6hUfloat, 6, 5, blocks));
    for (const std::string& p : d.problems) ADD_FAILURE() << "DDS BC6H: " << p;
    EXPECT_EQ(d.format, 95u);
}

TEST(TextureFiles, ReadersCatchBrokenFiles) {
    // The readers are not lenient: a damaged header is reported.
    std::vector<uint8_t> f =
        probes::ktx2File(probes::TexelFormat::Rgba8Unorm, 2, 2, std::vector<uint8_t>(16, 1));
    f.push_back(0);
    EXPECT_FALSE(parseKtx2(f).problems.empty());
    f.pop_back();
    f[48] += 4; // dfdByteOffset
    EXPECT_FALSE(parseKtx2(f).problems.empty());
    std::vector<uint8_t> d =
        probes::ddsFile(probes::TexelFormat::Rgba8Unorm, 2, 2, std::vector<uint8_t>(16, 1));
    d[84] = 'X';
    EXPECT_FALSE(parseDds(d).problems.empty());
}

TEST(TextureFiles, WrongDataSizeIsAnError) {
    EXPECT_THROW(probes::ddsFile(probes::TexelFormat::Rgba8Unorm, 2, 2, std::vector<uint8_t>(15)),
                 std::exception);
    EXPECT_THROW(probes::ktx2File(probes::TexelFormat::Bc6hUfloat, 0, 2, std::vector<uint8_t>()),
                 std::exception);
}

} // namespace
} // namespace meridian::test

namespace meridian::test {
namespace {

// A sector of N = 6 probes (tile 8: two padding columns and rows per basis tile), 2 times, some
// empty probes, brightness varying smoothly (0.6 octave across the sector).
probes::Bake sixProbeBake() {
    probes::Bake b;
    b.settings.sectorProbes = 6;
    b.settings.times = {6.0f, 12.0f};
    b.grid.sectorsX = b.grid.sectorsY = 1;
    probes::Sector s;
    s.texture.resize(probes::sectorTextureBytes(6, 2));
    s.probes.resize(36);
    s.scales.assign(36, 0.0f);
    std::mt19937 rng(17);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (uint32_t v = 0; v < 6; ++v)
        for (uint32_t u = 0; u < 6; ++u) {
            const bool empty = (u + 2 * v) % 7 == 0;
            s.probes[v * 6 + u].state =
                empty ? probes::ProbeState::Empty : probes::ProbeState::Baked;
            if (empty) continue;
            // Not symmetric in u and v, different per direction and time: a layout mix-up shows.
            const float bright = 0.2f * std::exp2(0.6f * float(u + 2 * v) / 15.0f);
            probes::ProbeIrradiance p[2];
            for (uint32_t t = 0; t < 2; ++t)
                for (int k = 0; k < 4; ++k)
                    p[t].basis[k] = bright * (1.0f + 0.4f * float(k)) * (1.0f + 0.5f * float(t)) *
                                    vec3(0.95f + 0.05f * unit(rng), 0.95f + 0.05f * unit(rng),
                                         0.95f + 0.05f * unit(rng));
            probes::encodeProbe(s, 6, u, v, p, 2);
        }
    b.sectors.push_back(std::move(s));
    return b;
}

TEST(ExportBc6h, LayoutPaddingAndEmptyProbes) {
    const probes::Bake b = sixProbeBake();
    EXPECT_EQ(probes::bc6hTile(6), 8u);
    EXPECT_EQ(probes::bc6hTile(16), 16u);
    const probes::Bc6hSector c = probes::compressSectorBc6h(b, b.sectors[0]);
    ASSERT_EQ(c.width, 104u); // 13 planes (4 basis directions x 3 channels, a scale) x tile 8
    ASSERT_EQ(c.height, 16u); // 2 times x tile 8
    ASSERT_EQ(c.blocks.size(), size_t(26 * 4) * 16);
    // The texel at (x, y) as the test's decoder reads it: grey, R = G = B.
    auto texel = [&](uint32_t x, uint32_t y) {
        float texels[16][3];
        EXPECT_TRUE(decodeBc6hUnsigned(&c.blocks[((y / 4) * 26 + x / 4) * 16], texels, nullptr));
        const float* rgb = texels[(y % 4) * 4 + x % 4];
        EXPECT_TRUE(rgb[0] == rgb[1] && rgb[0] == rgb[2]) << x << " " << y;
        return rgb[0];
    };
    // Every stored value of a non-empty probe comes back where the layout says, as
    // texel(plane basis * 3 + channel) * texel(plane 12).
    size_t measured = 0;
    std::vector<double> errors;
    for (uint32_t t = 0; t < 2; ++t)
        for (uint32_t v = 0; v < 6; ++v)
            for (uint32_t u = 0; u < 6; ++u) {
                if (b.sectors[0].probes[v * 6 + u].state == probes::ProbeState::Empty) continue;
                const probes::ProbeIrradiance p = probes::decodeProbe(b.sectors[0], 6, u, v, t);
                const float scale = texel(12 * 8 + u, t * 8 + v);
                for (uint32_t k = 0; k < 4; ++k)
                    for (uint32_t ch = 0; ch < 3; ++ch) {
                        const float want = p.basis[k][ch];
                        const float got = texel((k * 3 + ch) * 8 + u, t * 8 + v) * scale;
                        errors.push_back(std::abs(got - want) / want);
                        ++measured;
                    }
            }
    // All values are far above 1 % of their probe's largest: each one is measured, once.
    EXPECT_EQ(c.relativeError.size(), measured);
    std::sort(errors.begin(), errors.end());
    EXPECT_LT(errors[errors.size() * 95 / 100], 0.015); // smooth: well under one octave a block
    EXPECT_LT(errors.back(), 0.03);
}

TEST(ExportBc6h, PngCannotBeCompressed) {
    const probes::Bake b = sixProbeBake();
    EXPECT_THROW(probes::exportBake(b, testing::TempDir(), probes::ExportFormat::Png,
                                    probes::ExportCompression::Bc6h, "six"),
                 Error);
}

} // namespace
} // namespace meridian::test
