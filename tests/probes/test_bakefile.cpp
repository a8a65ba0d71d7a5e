// The .mbake format: round trip, and one clear error for every kind of damage (every truncation
// length, a flipped byte in each sector and in the header, wrong magic, wrong version).
#include "core/error.h"
#include "core/file.h"
#include "probes/bakefile.h"
#include "support/cli.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

namespace meridian::probes {
namespace {

// A small bake: 2 x 2 probes per sector, 3 times, 2 sectors, every probe state present.
Bake smallBake() {
    Bake b;
    b.settings.sectorProbes = 2;
    b.settings.times = {0.0f, 8.0f, 16.0f};
    b.settings.placement = Placement::Grid;
    b.world.kind = "town";
    b.world.seed = 7;
    b.world.size = 120.0f;
    b.world.contentHash = 0x0123456789abcdefull;
    b.location.latitudeDeg = 18.5;
    b.grid.origin = vec2(-10.0f, -6.0f);
    b.grid.sectorsX = 3;
    b.grid.sectorsY = 2;
    for (ivec2 idx : {ivec2(1, 0), ivec2(0, 1)}) {
        Sector s;
        s.index = idx;
        s.texture.resize(sectorTextureBytes(2, 3));
        for (size_t i = 0; i < s.texture.size(); ++i) s.texture[i] = uint8_t(i * 7 + idx.x * 3);
        s.probes.resize(4);
        s.probes[0] = {1.5f, ProbeState::Baked, 0, 0};
        s.probes[1] = {2.5f, ProbeState::Replaced, -1, 0};
        s.probes[3] = {3.0f, ProbeState::Baked, 0, 0};
        s.scales = {0.5f, 0.75f, 0.0f, 1.25f + 0.5f * float(idx.x)}; // probe 2 is empty: scale 0
        b.sectors.push_back(s);
    }
    return b;
}

std::string errorOf(const std::vector<uint8_t>& bytes) {
    try {
        parseBake(bytes, "x.mbake");
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

TEST(BakeFile, RoundTrip) {
    Bake b = smallBake();
    std::vector<uint8_t> bytes = serializeBake(b);
    Bake r = parseBake(bytes, "mem");
    EXPECT_EQ(r.settings.times, b.settings.times);
    EXPECT_EQ(r.world.kind, "town");
    EXPECT_EQ(r.world.seed, 7u);
    EXPECT_EQ(r.world.contentHash, b.world.contentHash);
    EXPECT_EQ(r.location.latitudeDeg, 18.5);
    EXPECT_EQ(r.grid.sectorsX, 3u);
    ASSERT_EQ(r.sectors.size(), 2u);
    EXPECT_EQ(r.sectors[1].index, ivec2(0, 1));
    EXPECT_EQ(r.sectors[0].texture, b.sectors[0].texture);
    EXPECT_EQ(r.sectors[0].scales, b.sectors[0].scales);
    EXPECT_EQ(r.sectors[1].scales, b.sectors[1].scales);
    EXPECT_EQ(r.sectors[0].probes[1].state, ProbeState::Replaced);
    EXPECT_EQ(r.sectors[0].probes[1].linkDx, -1);
    EXPECT_EQ(serializeBake(r), bytes);

    // The documented layout (docs/bake-format.md): magic, version 2, header size, file size; the
    // sector blocks, then the scale blocks (PSCL), the final one ending the file (no maps in this
    // bake).
    EXPECT_EQ(std::memcmp(bytes.data(), "MRDNBAKE", 8), 0);
    EXPECT_EQ(bytes[8], 2);
    uint64_t declared = 0;
    for (int i = 0; i < 8; ++i) declared |= uint64_t(bytes[16 + i]) << (8 * i);
    EXPECT_EQ(declared, bytes.size());
    BakeHeader h = parseBakeHeader(bytes, "mem");
    ASSERT_EQ(h.sectors.size(), 2u);
    const size_t secBytes = sectorTextureBytes(2, 3) + 4 * 8;
    EXPECT_EQ(h.sectors[0].bytes, secBytes);
    const size_t pscl = (h.sectors[1].offset + secBytes + 7) & ~size_t(7);
    const size_t scaleBlock = 4 * 4 + 4; // N^2 f32 and a CRC
    EXPECT_EQ(pscl + 2 * scaleBlock, bytes.size());
    EXPECT_EQ(h.sectors[0].crc,
              crc32(std::span<const uint8_t>(bytes.data() + h.sectors[0].offset, secBytes)));
    // PSCL: sector 1's block holds its 4 scales, little-endian f32, then their CRC-32.
    for (int p = 0; p < 4; ++p) {
        float m;
        std::memcpy(&m, bytes.data() + pscl + scaleBlock + 4 * size_t(p), 4);
        EXPECT_EQ(m, b.sectors[1].scales[size_t(p)]) << p;
    }
    uint32_t stored;
    std::memcpy(&stored, bytes.data() + pscl + scaleBlock + 16, 4);
    EXPECT_EQ(stored, crc32(std::span<const uint8_t>(bytes.data() + pscl + scaleBlock, 16)));
}

// The sky sets (SKYS, docs/bake-format.md): round trip, byte layout, CRC, range checks, and a
// bake without them (no section, sectors read back without sky sets).
TEST(BakeFile, SkySetsRoundTripAndAreChecked) {
    Bake b = smallBake();
    const ProbeIrradiance sky{{vec3(0.9f, 0.8f, 0.7f), vec3(0.45f, 0.4f, 0.3f),
                               vec3(0.05f, 0.04f, 0.03f), vec3(0.11f, 0.1f, 0.09f)}};
    for (Sector& s : b.sectors) {
        s.skyScales.assign(4, 0.0f);
        s.skyTexture.assign(skyTextureBytes(2), 0);
        for (uint32_t p : {0u, 1u, 3u}) encodeProbeSky(s, 2, p % 2, p / 2, sky);
    }
    const std::vector<uint8_t> bytes = serializeBake(b);
    const Bake r = parseBake(bytes, "mem");
    ASSERT_TRUE(r.sectors[1].hasSky());
    EXPECT_EQ(r.sectors[1].skyScales, b.sectors[1].skyScales);
    EXPECT_EQ(r.sectors[1].skyTexture, b.sectors[1].skyTexture);
    EXPECT_EQ(serializeBake(r), bytes);
    EXPECT_TRUE(parseBakeHeader(bytes, "mem").hasSky);
    // The scale is the largest value rounded up (8 mantissa bits): 0.9 -> 0.900390625; the
    // decoded values are within the cube-root curve's half step of the truth.
    EXPECT_EQ(b.sectors[0].skyScales[0], 0.900390625f);
    const ProbeIrradiance back = decodeProbeSky(r.sectors[0], 2, 1, 1);
    for (int k = 0; k < 4; ++k)
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(back.basis[k][c], sky.basis[k][c], 0.03f * sky.basis[k][c] + 1e-4f);
    // Layout: SKYS follows PSCL (after its padding) and ends the file: per sector 4 scales, the
    // (3N) x N RGBA8 texels, their CRC.
    const BakeHeader h = parseBakeHeader(bytes, "mem");
    const size_t pscl = (h.sectors[1].offset + h.sectors[1].bytes + 7) & ~size_t(7);
    const size_t skys = (pscl + 2 * 20 + 7) & ~size_t(7);
    const size_t block = 4 * 4 + 3 * 2 * 2 * 4 + 4;
    EXPECT_EQ(skys + 2 * block, bytes.size());
    float m;
    std::memcpy(&m, bytes.data() + skys + block + 12, 4);
    EXPECT_EQ(m, b.sectors[1].skyScales[3]);
    EXPECT_EQ(bytes[skys + block + 16 + sectorTexelOffset(2, 1, 1, 2, 0) + 1],
              b.sectors[1].skyTexture[sectorTexelOffset(2, 1, 1, 2, 0) + 1]);
    uint32_t stored;
    std::memcpy(&stored, bytes.data() + skys + block + block - 4, 4);
    EXPECT_EQ(stored, crc32(std::span<const uint8_t>(bytes.data() + skys + block, block - 4)));
    // A flipped texel byte: the block's CRC names the sector.
    std::vector<uint8_t> bad = bytes;
    bad[skys + block + 20] ^= 0x10;
    const std::string err = errorOf(bad);
    EXPECT_NE(err.find("sector (0, 1) sky set: is corrupt"), std::string::npos) << err;
    // The writer refuses what the reader would: a sky scale on an empty probe, one out of range,
    // one sector with sky sets and one without.
    Bake w = b;
    w.sectors[0].skyScales[2] = 0.5f;
    EXPECT_THROW(serializeBake(w), Error);
    w = b;
    w.sectors[0].skyScales[0] = 4.5f;
    EXPECT_THROW(serializeBake(w), Error);
    w = b;
    w.sectors[1].skyScales.clear();
    EXPECT_THROW(serializeBake(w), Error);
    // Without sky sets: no SKYS, sectors without them.
    const Bake plain = parseBake(serializeBake(smallBake()), "mem");
    EXPECT_FALSE(plain.sectors[0].hasSky());
    EXPECT_EQ(decodeProbeSky(plain.sectors[0], 2, 0, 0).basis[0], vec3(0.0f));
}

TEST(BakeFile, ScalesAreCheckedAndRequired) {
    const std::vector<uint8_t> bytes = serializeBake(smallBake());
    BakeHeader h = parseBakeHeader(bytes, "mem");
    const size_t pscl = (h.sectors[1].offset + h.sectors[1].bytes + 7) & ~size_t(7);
    // A flipped scale byte: the block's CRC names the sector.
    std::vector<uint8_t> bad = bytes;
    bad[pscl + 20 + 5] ^= 0x04;
    std::string err = errorOf(bad);
    EXPECT_NE(err.find("sector (0, 1) scales: are corrupt"), std::string::npos) << err;
    // INFO's encoding curve (offset 88) is 2: the cube root over the probe's scale.
    uint64_t infoAt = 0;
    for (int i = 0; i < 8; ++i) infoAt |= uint64_t(bytes[40 + i]) << (8 * i);
    EXPECT_EQ(bytes[infoAt + 88], 2);
    // The writer refuses what the reader would: a scale on an empty probe, one out of range, none.
    Bake b = smallBake();
    b.sectors[0].scales[2] = 0.5f; // probe 2 is empty
    EXPECT_THROW(serializeBake(b), Error);
    b = smallBake();
    b.sectors[0].scales[0] = 3.0f;
    EXPECT_THROW(serializeBake(b), Error);
    b = smallBake();
    b.sectors[0].scales.clear();
    EXPECT_THROW(serializeBake(b), Error);
}

TEST(BakeFile, EveryTruncationIsAClearError) {
    std::vector<uint8_t> bytes = serializeBake(smallBake());
    for (size_t len = 0; len < bytes.size(); ++len) {
        std::vector<uint8_t> cut(bytes.begin(), bytes.begin() + long(len));
        std::string err = errorOf(cut);
        ASSERT_FALSE(err.empty()) << len;
        EXPECT_NE(err.find("x.mbake"), std::string::npos) << err;
        const bool clear = err.find("truncated") != std::string::npos ||
                           err.find("empty file") != std::string::npos;
        EXPECT_TRUE(clear) << len << ": " << err;
    }
    EXPECT_EQ(errorOf(bytes), "");
}

TEST(BakeFile, StreamingReaderMatchesAndDetectsTruncation) {
    auto dir = meridian::test::testOutDir("bakefile_stream");
    Bake b = smallBake();
    writeBake(dir / "a.mbake", b);
    BakeReader reader(dir / "a.mbake");
    EXPECT_EQ(reader.header().sectors.size(), 2u);
    int idx = reader.header().findSector(ivec2(0, 1));
    ASSERT_EQ(idx, 1);
    Sector s = reader.readSector(size_t(idx));
    EXPECT_EQ(s.texture, b.sectors[1].texture);
    EXPECT_EQ(reader.header().findSector(ivec2(2, 1)), -1);

    std::vector<uint8_t> bytes = readFile(dir / "a.mbake");
    for (size_t len : {size_t(0), size_t(5), size_t(15), size_t(100), bytes.size() - 1}) {
        std::vector<uint8_t> cut(bytes.begin(), bytes.begin() + long(len));
        writeFileAtomic(dir / "t.mbake", cut);
        try {
            readBakeHeader(dir / "t.mbake");
            FAIL() << "no error at length " << len;
        } catch (const Error& e) {
            std::string m = e.what();
            EXPECT_TRUE(m.find("truncated") != std::string::npos ||
                        m.find("empty") != std::string::npos)
                << m;
        }
    }
}

TEST(BakeFile, FlippedByteNamesTheSector) {
    std::vector<uint8_t> bytes = serializeBake(smallBake());
    BakeHeader h = parseBakeHeader(bytes, "mem");
    for (size_t s = 0; s < h.sectors.size(); ++s) {
        for (size_t at :
             {size_t(0), size_t(h.sectors[s].bytes / 2), size_t(h.sectors[s].bytes - 1)}) {
            std::vector<uint8_t> bad = bytes;
            bad[h.sectors[s].offset + at] ^= 0x10;
            std::string err = errorOf(bad);
            const std::string name = "sector (" + std::to_string(h.sectors[s].index.x) + ", " +
                                     std::to_string(h.sectors[s].index.y) + ")";
            EXPECT_NE(err.find(name), std::string::npos) << err;
            EXPECT_NE(err.find("CRC"), std::string::npos) << err;
        }
    }
    // A flipped byte in the section directory is caught by the header CRC, one in the INFO
    // section (the town seed, 8 bytes in) by that section's CRC.
    std::vector<uint8_t> bad = bytes;
    bad[36] ^= 0x01;
    EXPECT_NE(errorOf(bad).find("header is corrupt"), std::string::npos) << errorOf(bad);
    bad = bytes;
    uint64_t infoAt = 0;
    for (int i = 0; i < 8; ++i) infoAt |= uint64_t(bytes[40 + i]) << (8 * i);
    bad[infoAt + 8] ^= 0x01;
    EXPECT_NE(errorOf(bad).find("section INFO is corrupt"), std::string::npos) << errorOf(bad);
}

TEST(BakeFile, WrongMagicAndVersion) {
    std::vector<uint8_t> bytes = serializeBake(smallBake());
    std::vector<uint8_t> bad = bytes;
    bad[0] = 'X';
    EXPECT_NE(errorOf(bad).find("bad magic"), std::string::npos) << errorOf(bad);
    bad = bytes;
    bad[8] = 3;
    EXPECT_NE(errorOf(bad).find("unsupported bake file version 3"), std::string::npos)
        << errorOf(bad);
    bad[8] = 1;
    EXPECT_NE(errorOf(bad).find("re-bake: version 1 is no longer read"), std::string::npos)
        << errorOf(bad);
    std::string text = "hello, this is not a bake file at all";
    EXPECT_NE(errorOf(std::vector<uint8_t>(text.begin(), text.end())).find("bad magic"),
              std::string::npos);
    bad = bytes;
    bad.push_back(0);
    EXPECT_NE(errorOf(bad).find("unexpected bytes"), std::string::npos);
}

TEST(BakeFile, WriteIsAtomicAndValidates) {
    auto dir = meridian::test::testOutDir("bakefile_atomic");
    Bake b = smallBake();
    writeBake(dir / "a.mbake", b);
    std::vector<uint8_t> before = readFile(dir / "a.mbake");
    b.sectors[0].texture.pop_back(); // malformed: refused before anything is written
    EXPECT_THROW(writeBake(dir / "a.mbake", b), Error);
    EXPECT_EQ(readFile(dir / "a.mbake"), before);
    for (const auto& entry : std::filesystem::directory_iterator(dir))
        EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos);
}

TEST(BakeFile, SettingsValidation) {
    BakeSettings s;
    EXPECT_NO_THROW(validateSettings(s, "s"));
    s.times = {3.0f, 3.0f};
    EXPECT_THROW(validateSettings(s, "s"), Error);
    s.times = {24.0f};
    EXPECT_THROW(validateSettings(s, "s"), Error);
    s.times = {};
    EXPECT_THROW(validateSettings(s, "s"), Error);
    s = BakeSettings{};
    s.spacing = 0.0f;
    EXPECT_THROW(validateSettings(s, "s"), Error);
}

TEST(BakeFile, DecodeHelpersAndNearestProbe) {
    Bake b = smallBake();
    ProbeIrradiance v;
    v.basis = {vec3(0.1f, 0.2f, 0.3f), vec3(0.4f, 0.5f, 0.6f), vec3(0.7f, 0.8f, 0.9f),
               vec3(1.0f, 1.1f, 1.2f)};
    ProbeIrradiance times[3];
    times[0].basis[2] = vec3(0.05f);
    times[2] = v;
    encodeProbe(b.sectors[0], 2, 1, 0, times, 3);
    // The scale is the probe's largest value over its times (1.2), rounded up to 8 mantissa bits:
    // 1 + 52/256 (docs/bake-format.md, "PSCL").
    const float m = b.sectors[0].scales[1];
    EXPECT_EQ(m, 1.203125f);
    // Encoding what was decoded gives the same bytes and scale (a partial rebake relies on it).
    Sector again = b.sectors[0];
    ProbeIrradiance back[3];
    for (uint32_t t = 0; t < 3; ++t) back[t] = decodeProbe(b.sectors[0], 2, 1, 0, t);
    encodeProbe(again, 2, 1, 0, back, 3);
    EXPECT_EQ(again.scales, b.sectors[0].scales);
    EXPECT_EQ(again.texture, b.sectors[0].texture);
    ProbeIrradiance d = decodeProbe(b.sectors[0], 2, 1, 0, 2);
    for (int i = 0; i < 4; ++i)
        for (int c = 0; c < 3; ++c) {
            // Half a step of u = cbrt(E / M) (encoding.h): M ((u + h)^3 - u^3), h = 0.5 / 255.
            const float u = std::cbrt(v.basis[i][c] / m), h = 0.5f / 255.0f;
            EXPECT_NEAR(d.basis[i][c], v.basis[i][c], m * (std::pow(u + h, 3.0f) - u * u * u));
        }
    EXPECT_NEAR(decodeProbe(b.sectors[0], 2, 1, 0, 0).basis[2].x, 0.05f, 0.001f);
    // The texel layout of docs/bake-format.md: x = u * 3 + channel, y = time * N + v; RGBA = basis
    // 0..3.
    const size_t off = sectorTexelOffset(2, 1, 0, 1, 2); // green of probe (1, 0) at time 2
    EXPECT_EQ(off, size_t((2 * 2 + 0) * 6 + 1 * 3 + 1) * 4);
    EXPECT_EQ(b.sectors[0].texture[off + 3], shared::encodeIrradianceScaled(1.1f, m));

    // Sector (1, 0), probe (1, 0) = column (3, 0), centred at origin + 3.5 * spacing.
    ProbeLocation loc = nearestProbe(b, vec3(-10.0f + 3.5f * 2.0f, -6.0f + 0.5f * 2.0f, 2.0f));
    EXPECT_EQ(loc.sectorIndex, ivec2(1, 0));
    EXPECT_EQ(loc.probe, uvec2(1, 0));
    EXPECT_EQ(loc.column, ivec2(3, 0));
    EXPECT_FLOAT_EQ(loc.position.z, 2.5f);
}

// One settings type (review of issue 16): every field the program sets is what the file carries
// and reads back, with no conversion that could leave a new field behind.
TEST(BakeFile, SettingsRoundTripEveryField) {
    Bake b = smallBake();
    BakeSettings& s = b.settings;
    s.placement = Placement::Navmesh;
    s.spacing = 3.25f;
    s.probeHeight = 1.75f;
    s.faceResolution = 12;
    s.captureDistance = 41.0f;
    s.shadowTexel = 0.3f;
    s.ambient = 0.125f;
    s.bounces = 3;
    const Bake r = parseBake(serializeBake(b), "mem");
    // mbake::Settings has no operator==: compare the fields through the base type, all of them.
    const mbake::Settings& a = s;
    const mbake::Settings& c = r.settings;
    EXPECT_EQ(c.placement, a.placement);
    EXPECT_EQ(c.spacing, a.spacing);
    EXPECT_EQ(c.sectorProbes, a.sectorProbes);
    EXPECT_EQ(c.probeHeight, a.probeHeight);
    EXPECT_EQ(c.faceResolution, a.faceResolution);
    EXPECT_EQ(c.captureDistance, a.captureDistance);
    EXPECT_EQ(c.shadowTexel, a.shadowTexel);
    EXPECT_EQ(c.ambient, a.ambient);
    EXPECT_EQ(c.irradianceMax, a.irradianceMax);
    EXPECT_EQ(c.encodingCurve, a.encodingCurve);
    EXPECT_EQ(c.bounces, a.bounces);
    EXPECT_EQ(c.basis, a.basis);
    EXPECT_EQ(c.times, a.times);
    // The program's default hours are the baker's (docs/baker.md), a reader's start empty.
    EXPECT_EQ(BakeSettings{}.times.size(), 8u);
    EXPECT_TRUE(mbake::Settings{}.times.empty());
}

// mbake::Sampler keeps at most SampleSettings::cacheSectors decoded sectors (least recently used
// out) and samples the same with any bound.
TEST(BakeFile, SamplerCacheIsBoundedLru) {
    Bake b = smallBake();
    b.grid.sectorsX = 4;
    b.grid.sectorsY = 3;
    b.sectors.clear();
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 4; ++i) {
            Sector s;
            s.index = ivec2(i, j);
            s.texture.resize(sectorTextureBytes(2, 3));
            for (size_t k = 0; k < s.texture.size(); ++k)
                s.texture[k] = uint8_t(k * 13 + size_t(i) * 31 + size_t(j) * 17);
            s.probes.assign(4, ProbeInfo{1.5f, ProbeState::Baked, 0, 0});
            // Every baked probe needs its encoding scale (PSCL); a different one per sector and
            // probe, so that a sample read from the wrong cached sector would differ.
            for (int p = 0; p < 4; ++p)
                s.scales.push_back(0.25f + 0.125f * float(j * 4 + i) + 0.03125f * float(p));
            b.sectors.push_back(s);
        }
    const std::vector<uint8_t> bytes = serializeBake(b);
    const mbake::File file = mbake::File::openMemory(bytes.data(), bytes.size(), "lru.mbake");
    EXPECT_EQ(mbake::SampleSettings{}.cacheSectors, mbake::kDefaultCacheSectors);
    mbake::SampleSettings one;
    one.cacheSectors = 1;
    mbake::SampleSettings two;
    two.cacheSectors = 2;
    const mbake::Sampler all(file), tiny(file, one), small(file, two);
    const float n[3] = {0.2f, 0.3f, 0.93f};
    // Points all over the 4 x 3 sectors (each 2 columns of 2 m), many straddling sector edges.
    int lit = 0;
    for (int k = 0; k < 200; ++k) {
        const float p[3] = {-10.0f + float((k * 37) % 160) * 0.1f,
                            -6.0f + float((k * 53) % 120) * 0.1f, 0.2f};
        const float hour = float(k % 24) + 0.3f;
        const mbake::Sample a = all.sample(p, hour, n), t = tiny.sample(p, hour, n),
                            s = small.sample(p, hour, n);
        for (int c = 0; c < 3; ++c) {
            ASSERT_EQ(a.normalized[c], t.normalized[c]) << k;
            ASSERT_EQ(a.normalized[c], s.normalized[c]) << k;
        }
        ASSERT_LE(tiny.cachedSectors(), 1u);
        ASSERT_LE(small.cachedSectors(), 2u);
        float decoded = 0.0f; // the probes' light (0 with no probe or a scale of 0)
        for (const auto& basis : a.basis) decoded += basis[0] + basis[1] + basis[2];
        lit += decoded > 0.0f;
    }
    EXPECT_GT(lit, 150); // the samples compared are decoded probe values, not the neutral fallback
    EXPECT_EQ(all.cachedSectors(), 12u); // 12 sectors, bound 16: all of them kept
    // Least recently used goes: after touching sectors A, B, A then C, A stays and B goes (a
    // bound that evicted the oldest insertion instead would drop A). Counted by re-reads.
    const float pa[3] = {-9.0f, -5.0f, 0.2f}, pb[3] = {-5.0f, -5.0f, 0.2f},
                pc[3] = {-1.0f, -5.0f, 0.2f};
    const mbake::Sampler lru(file, two);
    lru.sample(pa, 1.0f, n);
    lru.sample(pb, 1.0f, n);
    lru.sample(pa, 1.0f, n);
    lru.sample(pc, 1.0f, n);
    EXPECT_EQ(lru.cachedSectors(), 2u);
    EXPECT_EQ(lru.readCount(), 3u);
    lru.sample(pa, 1.0f, n); // still cached
    EXPECT_EQ(lru.readCount(), 3u);
    lru.sample(pb, 1.0f, n); // was evicted: read again
    EXPECT_EQ(lru.readCount(), 4u);
    mbake::SampleSettings none;
    none.cacheSectors = 0;
    try {
        mbake::Sampler bad(file, none);
        FAIL() << "a cache of 0 sectors was accepted";
    } catch (const mbake::Error& e) {
        EXPECT_NE(std::string(e.what()).find("lru.mbake: sampler cache of 0"), std::string::npos)
            << e.what();
    }
}

} // namespace
} // namespace meridian::probes
