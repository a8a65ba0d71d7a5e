// Height layers in the .mbake file (docs/bake-format.md, "LAYR"): K = 1 writes no LAYR section,
// layers round-trip, a damaged or truncated layer block is a clear error, and the reader's
// sampler takes the layer the renderer takes (shaders/shared/probe_gi.h probeLayerCovers).
#include "core/error.h"
#include "probes/bakefile.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace meridian::probes {
namespace {

ProbeIrradiance uniform(vec3 e) {
    ProbeIrradiance p;
    for (vec3& b : p.basis) b = e;
    return p;
}

Sector blankSector(ivec2 index, uint32_t n, uint32_t times) {
    Sector s;
    s.index = index;
    s.texture.assign(sectorTextureBytes(n, times), 0);
    s.probes.assign(size_t(n) * n, ProbeInfo{});
    s.scales.assign(size_t(n) * n, 0.0f);
    return s;
}

// One sector of 2 x 2 columns of 2 m from (0, 0), 2 baked times: every column has a gallery probe
// (layer 0, z = 6, value `gallery`), and `lower` of them an arcade probe (layer 1, z = 1.5).
Bake galleryBake(vec3 gallery, vec3 arcade, int lower = 4) {
    Bake b;
    b.settings.sectorProbes = 2;
    b.settings.times = {6.0f, 18.0f};
    b.settings.layers = 2;
    b.world.kind = "town";
    b.grid.sectorsX = b.grid.sectorsY = 1;
    Sector s = blankSector(ivec2(0), 2, 2), layer = blankSector(ivec2(0), 2, 2);
    const std::vector<ProbeIrradiance> top(2, uniform(gallery)), low(2, uniform(arcade));
    for (uint32_t p = 0; p < 4; ++p) {
        s.probes[p] = {6.0f, ProbeState::Baked, 0, 0};
        encodeProbe(s, 2, p % 2, p / 2, top.data(), 2);
        if (int(p) >= lower) continue;
        layer.probes[p] = {1.5f, ProbeState::Baked, 0, 0};
        encodeProbe(layer, 2, p % 2, p / 2, low.data(), 2);
    }
    s.layers.push_back(layer);
    b.sectors.push_back(s);
    return b;
}

bool hasTag(const std::vector<uint8_t>& bytes, uint32_t tag) {
    const mbake::File f = mbake::File::openMemory(bytes.data(), bytes.size(), "t.mbake");
    return f.header().section(tag) != nullptr;
}

std::string errorOf(const std::vector<uint8_t>& bytes) {
    try {
        parseBake(bytes, "x.mbake");
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

TEST(BakeLayers, OneLayerWritesNoSectionAndLayersRoundTrip) {
    Bake b = galleryBake(vec3(0.8f, 0.3f, 0.1f), vec3(0.1f, 0.6f, 0.2f));
    const std::vector<uint8_t> bytes = serializeBake(b);
    EXPECT_TRUE(hasTag(bytes, mbake::kTagLayers));
    const Bake r = parseBake(bytes, "mem");
    EXPECT_EQ(r.settings.layers, 2u);
    ASSERT_EQ(r.sectors.size(), 1u);
    ASSERT_EQ(r.sectors[0].layers.size(), 1u);
    const Sector &got = r.sectors[0].layers[0], &want = b.sectors[0].layers[0];
    EXPECT_EQ(got.texture, want.texture);
    EXPECT_EQ(got.scales, want.scales);
    for (size_t p = 0; p < 4; ++p) {
        EXPECT_EQ(got.probes[p].z, want.probes[p].z);
        EXPECT_EQ(got.probes[p].state, want.probes[p].state);
    }
    EXPECT_EQ(serializeBake(r), bytes) << "read and written again: the same bytes";

    // The section: its 16-byte header, one table entry, one block (texels, records, scales, CRC).
    const mbake::File f = mbake::File::openMemory(bytes.data(), bytes.size(), "m");
    const size_t block = sectorTextureBytes(2, 2) + 4 * mbake::kProbeRecordBytes + 4 * 4 + 4;
    EXPECT_EQ(f.header().layerBlockBytes(), block);
    EXPECT_EQ(f.header().section(mbake::kTagLayers)->bytes,
              mbake::kLayerHeaderBytes + mbake::kLayerEntryBytes + block);

    // K = 1: no LAYR section (tests/app/test_example_bake.cpp checks that such a file has the
    // bytes of the bakes before height layers).
    Bake one = b;
    one.settings.layers = 1;
    one.sectors[0].layers.clear();
    const std::vector<uint8_t> flat = serializeBake(one);
    EXPECT_FALSE(hasTag(flat, mbake::kTagLayers));
    EXPECT_EQ(parseBake(flat, "mem").settings.layers, 1u);
    // K > 1 with no column on two levels: LAYR holds K and no block.
    Bake none = one;
    none.settings.layers = 3;
    const std::vector<uint8_t> empty = serializeBake(none);
    const mbake::File e = mbake::File::openMemory(empty.data(), empty.size(), "e");
    EXPECT_EQ(e.header().section(mbake::kTagLayers)->bytes, mbake::kLayerHeaderBytes);
    EXPECT_EQ(parseBake(empty, "mem").settings.layers, 3u);
    // A layer in a bake of one layer, too many layers, a replaced layer probe: refused.
    Bake bad = b;
    bad.settings.layers = 1;
    EXPECT_THROW(serializeBake(bad), Error);
    bad = b;
    bad.sectors[0].layers.push_back(bad.sectors[0].layers[0]);
    EXPECT_THROW(serializeBake(bad), Error);
    bad = b;
    bad.sectors[0].layers[0].probes[0].state = ProbeState::Replaced;
    bad.sectors[0].layers[0].probes[0].linkDx = 1;
    EXPECT_THROW(serializeBake(bad), Error);
}

TEST(BakeLayers, DamageAndTruncationAreClearErrors) {
    const std::vector<uint8_t> bytes = serializeBake(galleryBake(vec3(0.5f), vec3(0.25f)));
    for (size_t len = 0; len < bytes.size(); ++len) {
        const std::string err =
            errorOf(std::vector<uint8_t>(bytes.begin(), bytes.begin() + long(len)));
        ASSERT_FALSE(err.empty()) << len;
        EXPECT_TRUE(err.find("truncated") != std::string::npos ||
                    err.find("empty file") != std::string::npos)
            << len << ": " << err;
    }
    // A flipped texel byte in the layer block (the last block of the file, before its scales).
    const mbake::File f = mbake::File::openMemory(bytes.data(), bytes.size(), "m");
    std::vector<uint8_t> flipped = bytes;
    flipped[size_t(f.header().layerDataOffset) + 5] ^= 0x40;
    const std::string err = errorOf(flipped);
    EXPECT_NE(err.find("layer 1"), std::string::npos) << err;
    EXPECT_NE(err.find("corrupt"), std::string::npos) << err;
    // A table entry naming a sector that is not stored (table CRC fixed up would still fail the
    // check; unfixed, the CRC names it).
    std::vector<uint8_t> table = bytes;
    table[size_t(f.header().layerDataOffset) - 16] ^= 1;
    EXPECT_NE(errorOf(table).find("LAYR"), std::string::npos) << errorOf(table);
}

TEST(BakeLayers, SamplerTakesTheLayerOfThePointsHeight) {
    const vec3 gallery(0.8f, 0.3f, 0.1f), arcade(0.1f, 0.6f, 0.2f);
    const Bake b = galleryBake(gallery, arcade);
    const std::vector<uint8_t> bytes = serializeBake(b);
    const mbake::File file = mbake::File::openMemory(bytes.data(), bytes.size(), "g.mbake");
    const mbake::Sampler sampler(file);
    // The values the probes hold, decoded from their own bytes (uniform basis values reconstruct
    // to themselves for any normal).
    const ProbeIrradiance top = decodeProbe(b.sectors[0], 2, 0, 0, 0);
    const ProbeIrradiance low = decodeProbe(b.sectors[0].layers[0], 2, 0, 0, 0);
    const float n[3] = {0.0f, 0.0f, 1.0f};
    auto at = [&](float z) {
        const float p[3] = {2.0f, 2.0f, z}; // between the 4 columns
        return sampler.sample(p, 6.0f, n);
    };
    // On the gallery (its ground at 6 - 1.5 = 4.5 m) and just under its tolerance: layer 0.
    for (float z : {4.5f, 4.4f, 7.0f}) {
        const mbake::Sample s = at(z);
        EXPECT_FLOAT_EQ(s.weight, 1.0f) << z;
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(s.normalized[c], top.basis[0][c], 1e-6f) << z;
    }
    // The arcade floor, the gallery's underside above it, a point below every level: layer 1.
    for (float z : {0.0f, 4.0f, -0.5f}) {
        const mbake::Sample s = at(z);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(s.normalized[c], low.basis[0][c], 1e-6f) << z;
    }
    // A column without the lower layer gives its gallery probe to the floor, faded by height
    // (dz = 4.5 m: 1 - (4.5 - 3) / 5 = 0.7), exactly as a bake of one layer does.
    const std::vector<uint8_t> partBytes = serializeBake(galleryBake(gallery, arcade, 3));
    const mbake::File part = mbake::File::openMemory(partBytes.data(), partBytes.size(), "p");
    const float corner[3] = {3.0f, 3.0f, 0.0f}; // on column (1, 1), the one without layer 1
    EXPECT_NEAR(mbake::Sampler(part).sample(corner, 6.0f, n).weight, 0.7f, 1e-5f);
}

} // namespace
} // namespace meridian::probes
