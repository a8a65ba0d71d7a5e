// The bake commands as a user runs them: bake, info, export, probe, --update, and their errors.
#include "core/file.h"
#include "core/image.h"
#include "probes/bakefile.h"
#include "probes/export.h"
#include "support/cli.h"
#include "support/texture_check.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>

namespace meridian::test {
namespace {

namespace fs = std::filesystem;

// A BC3 (DXT5) block decoder written here from the format specification, independent of the
// exporter's own (Khronos Data Format Specification 1.3, "S3TC Compressed Texture Image
// Formats", BC1 and BC3 sections; the same as Microsoft's "Block Compression (Direct3D 10)"):
//  - bytes 0, 1: alpha endpoints a0, a1; bytes 2..7: 16 3-bit alpha codes, little-endian,
//    texel i (row-major in the 4x4 block) at bits 3i..3i+2;
//    a0 > a1: code 0 = a0, 1 = a1, 2..7 = ((8 - c) a0 + (c - 1) a1) / 7;
//    otherwise: 2..5 = ((6 - c) a0 + (c - 1) a1) / 5, 6 = 0, 7 = 255.
//  - bytes 8..11: colour endpoints c0, c1 as RGB565, little-endian; a 5/6-bit component is
//    expanded to 8 bits by bit replication ((v << 3) | (v >> 2), (v << 2) | (v >> 4));
//    bytes 12..15: 16 2-bit codes, texel i at bits 2i..2i+1; BC3 always uses the 4-colour mode:
//    0 = c0, 1 = c1, 2 = (2 c0 + c1) / 3, 3 = (c0 + 2 c1) / 3.
// The specification defines the interpolated values as real numbers; they are rounded here to
// the nearest 8-bit value (an implementation may differ by one step).
void specDecodeBc3(const uint8_t* b, uint8_t out[64]) {
    const int a0 = b[0], a1 = b[1];
    double alpha[8];
    alpha[0] = a0;
    alpha[1] = a1;
    for (int c = 2; c < 8; ++c)
        alpha[c] = a0 > a1  ? ((8 - c) * a0 + (c - 1) * a1) / 7.0
                   : c < 6  ? ((6 - c) * a0 + (c - 1) * a1) / 5.0
                   : c == 6 ? 0.0
                            : 255.0;
    uint64_t alphaBits = 0;
    for (int i = 0; i < 6; ++i) alphaBits |= uint64_t(b[2 + i]) << (8 * i);
    auto endpoint = [](uint16_t v, double rgb[3]) {
        const int r = (v >> 11) & 31, g = (v >> 5) & 63, bl = v & 31;
        rgb[0] = (r << 3) | (r >> 2);
        rgb[1] = (g << 2) | (g >> 4);
        rgb[2] = (bl << 3) | (bl >> 2);
    };
    double colour[4][3];
    endpoint(uint16_t(b[8] | (b[9] << 8)), colour[0]);
    endpoint(uint16_t(b[10] | (b[11] << 8)), colour[1]);
    for (int k = 0; k < 3; ++k) {
        colour[2][k] = (2.0 * colour[0][k] + colour[1][k]) / 3.0;
        colour[3][k] = (colour[0][k] + 2.0 * colour[1][k]) / 3.0;
    }
    const uint32_t colourBits = uint32_t(b[12]) | (uint32_t(b[13]) << 8) | (uint32_t(b[14]) << 16) |
                                (uint32_t(b[15]) << 24);
    for (int i = 0; i < 16; ++i) {
        const int ci = int((colourBits >> (2 * i)) & 3);
        for (int k = 0; k < 3; ++k) out[i * 4 + k] = uint8_t(std::lround(colour[ci][k]));
        out[i * 4 + 3] = uint8_t(std::lround(alpha[(alphaBits >> (3 * i)) & 7]));
    }
}

TEST(Bc3Decoder, DecodesHandMadeBlocksAsTheSpecificationSays) {
    // 8-alpha mode (a0 = 255 > a1 = 0), texel 0 code 0, texel 1 code 1, texel 2 code 2, texel 3
    // code 7; colour c0 = pure red, c1 = pure blue, texel 0 code 0, 1 code 1, 2 code 2, 3 code 3.
    uint8_t block[16] = {255, 0, 0, 0, 0, 0, 0, 0, 0x00, 0xF8, 0x1F, 0x00, 0, 0, 0, 0};
    const uint64_t alphaCodes = 0u | (1u << 3) | (2u << 6) | (7u << 9);
    for (int i = 0; i < 6; ++i) block[2 + i] = uint8_t(alphaCodes >> (8 * i));
    block[12] = uint8_t(0 | (1 << 2) | (2 << 4) | (3 << 6));
    uint8_t t[64];
    specDecodeBc3(block, t);
    EXPECT_EQ(t[0 * 4 + 3], 255);
    EXPECT_EQ(t[1 * 4 + 3], 0);
    EXPECT_EQ(t[2 * 4 + 3], 219); // (6 * 255 + 0) / 7 = 218.57
    EXPECT_EQ(t[3 * 4 + 3], 36);  // (1 * 255 + 6 * 0) / 7 = 36.43
    EXPECT_EQ(t[0], 255);         // red endpoint, 31 -> 255 by bit replication
    EXPECT_EQ(t[2], 0);
    EXPECT_EQ(t[1 * 4 + 2], 255); // blue endpoint
    EXPECT_EQ(t[2 * 4 + 0], 170); // (2 * 255 + 0) / 3
    EXPECT_EQ(t[2 * 4 + 2], 85);
    EXPECT_EQ(t[3 * 4 + 0], 85);
    EXPECT_EQ(t[3 * 4 + 2], 170);
    EXPECT_EQ(t[15 * 4 + 0], 255); // the rest use code 0
    // 6-alpha mode (a0 = 10 <= a1 = 60): code 2 = (4 * 10 + 60) / 5 = 20, 6 = 0, 7 = 255; a
    // mid-range 565 value: r = 16 -> (16 << 3) | (16 >> 2) = 132.
    uint8_t six[16] = {10, 60, 0, 0, 0, 0, 0, 0, 0x00, 0x80, 0x00, 0x80, 0, 0, 0, 0};
    const uint64_t sixCodes = 2u | (6u << 3) | (7u << 6);
    for (int i = 0; i < 6; ++i) six[2 + i] = uint8_t(sixCodes >> (8 * i));
    specDecodeBc3(six, t);
    EXPECT_EQ(t[0 * 4 + 3], 20);
    EXPECT_EQ(t[1 * 4 + 3], 0);
    EXPECT_EQ(t[2 * 4 + 3], 255);
    EXPECT_EQ(t[3 * 4 + 3], 10);
    EXPECT_EQ(t[0], 132);
}

// A small town (80 m, 4 m spacing: a few hundred probes), baked once for the whole suite.
class BakeCli : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        dir_ = new fs::path(testOutDir("bake_cli"));
        CommandResult r = runMeridian(fmt::format(
            "bake --scene town --size 80 --seed 3 --spacing 4 --threads 2 --out {} --stats {}",
            (*dir_ / "town.mbake").string(), (*dir_ / "stats.json").string()));
        bakeOutput_ = new std::string(r.output);
        bakeExit_ = r.exitCode;
    }
    static void TearDownTestSuite() {
        delete dir_;
        delete bakeOutput_;
    }
    static fs::path file() { return *dir_ / "town.mbake"; }
    static fs::path* dir_;
    static std::string* bakeOutput_;
    static int bakeExit_;
};
fs::path* BakeCli::dir_ = nullptr;
std::string* BakeCli::bakeOutput_ = nullptr;
int BakeCli::bakeExit_ = -1;

TEST_F(BakeCli, BakeWritesFileAndStats) {
    ASSERT_EQ(bakeExit_, 0) << *bakeOutput_;
    probes::Bake b = probes::readBake(file());
    EXPECT_EQ(b.world.kind, "town");
    EXPECT_EQ(b.world.seed, 3u);
    EXPECT_EQ(b.settings.spacing, 4.0f);
    EXPECT_EQ(b.settings.times.size(), 8u);
    EXPECT_EQ(b.settings.placement, probes::Placement::Navmesh);
    EXPECT_DOUBLE_EQ(b.location.latitudeDeg, GeoLocation{}.latitudeDeg);
    EXPECT_GT(b.sectors.size(), 0u);
    nlohmann::json j = nlohmann::json::parse(readTextFile(*dir_ / "stats.json"));
    for (const char* k : {"grid", "navmesh", "replaced", "placed"})
        EXPECT_TRUE(j["probes"].contains(k)) << k;
    for (const char* k :
         {"placement", "capture", "shadows", "relight", "projection", "pack", "write", "total"})
        EXPECT_TRUE(j["seconds"].contains(k)) << k;
    EXPECT_GT(j["rays"]["total"].get<uint64_t>(), 0u);
    EXPECT_EQ(j["sectors"].get<uint64_t>(), b.sectors.size());
    EXPECT_EQ(j["bytes"].get<uint64_t>(), fs::file_size(file()));
    EXPECT_GE(j["probes"]["grid"].get<uint64_t>(), j["probes"]["navmesh"].get<uint64_t>());
    for (const auto& e : fs::directory_iterator(*dir_))
        EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
}

TEST_F(BakeCli, SameBytesWhateverTheThreads) {
    ASSERT_EQ(bakeExit_, 0);
    fs::path one = *dir_ / "one.mbake";
    CommandResult r = runMeridian(
        fmt::format("bake --scene town --size 80 --seed 3 --spacing 4 --threads 1 --quiet --out {}",
                    one.string()));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_EQ(r.output, ""); // --quiet: no progress, no summary
    EXPECT_EQ(readFile(one), readFile(file()));
}

// A damaged sector anywhere in the file, streamed or not, refuses the render before any work
// (issue 15): one error line naming the file and the sector, exit 1, no image written.
TEST_F(BakeCli, RenderRefusesAFileWithAnyBadSector) {
    std::vector<uint8_t> bytes = readFile(file());
    const probes::BakeHeader h = probes::parseBakeHeader(bytes, "bytes");
    ASSERT_GE(h.sectors.size(), 2u);
    bytes[h.sectors.back().offset + 5] ^= 0x01; // the last sector, far from the default camera
    const fs::path bad = *dir_ / "one_bad_sector.mbake", out = *dir_ / "bad_render.png";
    writeFileAtomic(bad, bytes);
    const CommandResult r = runMeridian(fmt::format(
        "render --bake {} --time 12 --resolution 16x9 --out {}", bad.string(), out.string()));
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_NE(r.output.find(bad.string()), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(fmt::format("sector ({}, {})", h.sectors.back().index.x,
                                        h.sectors.back().index.y)),
              std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("CRC"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out));
}

TEST_F(BakeCli, InfoPrintsTheSummary) {
    ASSERT_EQ(bakeExit_, 0);
    CommandResult r = runMeridian("info " + file().string());
    ASSERT_EQ(r.exitCode, 0) << r.output;
    for (const char* k :
         {"sectors:", "probes:", "times: 8", "town, seed 3", "spacing 4 m", "bytes"})
        EXPECT_NE(r.output.find(k), std::string::npos) << k << "\n" << r.output;
    r = runMeridian("info --json " + file().string());
    ASSERT_EQ(r.exitCode, 0);
    nlohmann::json j = nlohmann::json::parse(r.output);
    EXPECT_EQ(j["times"].size(), 8u);
    EXPECT_EQ(j["texture"]["width"], 48);
    EXPECT_EQ(j["texture"]["height"], 128);
}

TEST_F(BakeCli, ExportPngDdsKtx2Lossless) {
    ASSERT_EQ(bakeExit_, 0);
    probes::Bake b = probes::readBake(file());
    fs::path png = *dir_ / "png", dds = *dir_ / "dds", ktx2 = *dir_ / "ktx2";
    CommandResult r =
        runMeridian(fmt::format("export --bake {} --dir {}", file().string(), png.string()));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    nlohmann::json m = nlohmann::json::parse(readTextFile(png / "manifest.json"));
    ASSERT_EQ(m["sectors"].size(), b.sectors.size());
    EXPECT_EQ(m["texture"]["width"], 48);
    EXPECT_EQ(m["basis"].size(), 4u);
    EXPECT_EQ(m["image_format"], "png-rgba8");
    // The PNG holds the stored bytes unchanged.
    const probes::Sector& s = b.sectors.front();
    Image8 img = readPng(png / m["sectors"][0]["image"].get<std::string>());
    EXPECT_EQ(img.width, 48u);
    EXPECT_EQ(img.height, 128u);
    EXPECT_EQ(img.rgba, s.texture);
    EXPECT_EQ(m["sectors"][0]["heights"].size(), 256u);

    // DDS (DX10 header, R8G8B8A8_UNORM) and KTX2 (R8G8B8A8_UNORM): every sector's stored bytes
    // unchanged, read back by the test's own readers with the files' rules.
    for (const auto& [dir, format] : {std::pair{dds, "dds"}, std::pair{ktx2, "ktx2"}}) {
        r = runMeridian(fmt::format("export --bake {} --dir {} --format {}", file().string(),
                                    dir.string(), format));
        ASSERT_EQ(r.exitCode, 0) << r.output;
        nlohmann::json mf = nlohmann::json::parse(readTextFile(dir / "manifest.json"));
        EXPECT_EQ(mf["image_format"], fmt::format("{}-rgba8", format));
        ASSERT_EQ(mf["sectors"].size(), b.sectors.size());
        for (size_t i = 0; i < b.sectors.size(); ++i) {
            const std::vector<uint8_t> f =
                readFile(dir / mf["sectors"][i]["image"].get<std::string>());
            const ParsedTexture t = std::string(format) == "dds" ? parseDds(f) : parseKtx2(f);
            for (const std::string& p : t.problems) ADD_FAILURE() << format << ": " << p;
            EXPECT_EQ(t.format, std::string(format) == "dds" ? 28u : 37u);
            EXPECT_EQ(t.width, 48u);
            EXPECT_EQ(t.height, 128u);
            EXPECT_EQ(t.data, b.sectors[i].texture) << format << " sector " << i;
        }
    }
    EXPECT_EQ(runMeridian(fmt::format("export --bake {} --dir {} --format tga", file().string(),
                                      dds.string()))
                  .exitCode,
              2);
    r = runMeridian(
        fmt::format("export --bake {} --dir {} --compress bc6h", file().string(), png.string()));
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.output.find("--compress"), std::string::npos) << r.output;
}

// `--compress bc6h`: decoded with the test's BC6H decoder (written from the specification), the
// relative error of every colour value of a non-empty probe that is at least 1 % of the probe's
// largest value, and the manifest's summary of the same measurement.
TEST_F(BakeCli, ExportBc6hKeepsRelativeError) {
    ASSERT_EQ(bakeExit_, 0);
    probes::Bake b = probes::readBake(file());
    const uint32_t n = b.settings.sectorProbes, tile = (n + 3) / 4 * 4, times = b.timeCount();
    for (const char* format : {"dds", "ktx2"}) {
        const fs::path dir = *dir_ / fmt::format("bc6h_{}", format);
        CommandResult r = runMeridian(fmt::format("export --bake {} --dir {} --format {} "
                                                  "--compress bc6h",
                                                  file().string(), dir.string(), format));
        ASSERT_EQ(r.exitCode, 0) << r.output;
        EXPECT_NE(r.output.find("95th percentile"), std::string::npos) << r.output;
        nlohmann::json m = nlohmann::json::parse(readTextFile(dir / "manifest.json"));
        EXPECT_EQ(m["image_format"], fmt::format("{}-bc6h", format));
        EXPECT_EQ(m["texture"]["tile"], tile);
        EXPECT_EQ(m["texture"]["planes"], 13);
        std::vector<double> errors;
        for (size_t i = 0; i < b.sectors.size(); ++i) {
            const probes::Sector& s = b.sectors[i];
            const std::vector<uint8_t> f =
                readFile(dir / m["sectors"][i]["image"].get<std::string>());
            const ParsedTexture t = std::string(format) == "dds" ? parseDds(f) : parseKtx2(f);
            for (const std::string& p : t.problems) ADD_FAILURE() << format << ": " << p;
            ASSERT_EQ(t.format, std::string(format) == "dds" ? 95u : 143u);
            ASSERT_EQ(t.width, 13 * tile);
            ASSERT_EQ(t.height, times * tile);
            const uint32_t bw = t.width / 4;
            for (uint32_t v = 0; v < n; ++v)
                for (uint32_t u = 0; u < n; ++u) {
                    if (s.probes[v * n + u].state == probes::ProbeState::Empty) continue;
                    std::vector<probes::ProbeIrradiance> p;
                    float largest = 0.0f; // over all times, directions and channels
                    for (uint32_t time = 0; time < times; ++time) {
                        p.push_back(probes::decodeProbe(s, n, u, v, time));
                        for (const vec3& e : p.back().basis)
                            largest = std::max({largest, e.x, e.y, e.z});
                    }
                    // docs/export.md: grey texels (R = G = B); E = texel of plane basis * 3 +
                    // channel at (plane * tile + u, time * tile + v) times the texel of plane 12.
                    auto texel = [&](uint32_t plane, uint32_t time) {
                        const uint32_t x = plane * tile + u, y = time * tile + v;
                        float texels[16][3];
                        std::string why;
                        EXPECT_TRUE(decodeBc6hUnsigned(&t.data[(size_t(y / 4) * bw + x / 4) * 16],
                                                       texels, &why))
                            << why;
                        const float* rgb = texels[(y % 4) * 4 + x % 4];
                        EXPECT_TRUE(rgb[0] == rgb[1] && rgb[0] == rgb[2]) << x << " " << y;
                        return rgb[0];
                    };
                    for (uint32_t time = 0; time < times; ++time)
                        for (uint32_t k = 0; k < 4; ++k)
                            for (uint32_t c = 0; c < 3; ++c) {
                                const float stored = p[time].basis[k][c];
                                if (stored <= 0.0f || stored < 0.01f * largest) continue;
                                const float e = texel(k * 3 + c, time) * texel(12, time);
                                errors.push_back(std::abs(e - stored) / stored);
                            }
                }
        }
        ASSERT_GT(errors.size(), 1000u);
        std::sort(errors.begin(), errors.end());
        const double p50 = errors[errors.size() / 2], p95 = errors[errors.size() * 95 / 100];
        std::printf("%s BC6H: %zu values, relative error median %.2f %%, p95 %.2f %%, max "
                    "%.2f %%\n",
                    format, errors.size(), 100 * p50, 100 * p95, 100 * errors.back());
        // Issue 16: a 95th percentile of at most 3 % (the RGB layout reached 10.8 %, BC3 44 %).
        EXPECT_LE(p50, 0.02);
        EXPECT_LE(p95, 0.03);
        // The manifest's summary is the same measurement.
        EXPECT_EQ(m["compression"]["values"].get<size_t>(), errors.size());
        EXPECT_NEAR(m["compression"]["relative_error"]["p95"].get<double>(), p95, 0.002);
    }
}

TEST_F(BakeCli, ProbeJsonHasTheDocumentedKeys) {
    ASSERT_EQ(bakeExit_, 0);
    CommandResult r = runMeridian("probe --bake " + file().string() +
                                  " --at 0,0,3 --time 10.5 --normal 0,0,1 --json");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    nlohmann::json j = nlohmann::json::parse(r.output);
    EXPECT_EQ(j["position"].size(), 3u);
    EXPECT_EQ(j["sector"].size(), 2u);
    EXPECT_EQ(j["index"].size(), 2u);
    ASSERT_EQ(j["basis"].size(), 4u);
    EXPECT_FLOAT_EQ(j["basis"][3][2].get<float>(), -1.0f);
    ASSERT_EQ(j["irradiance"].size(), 4u);
    EXPECT_EQ(j["irradiance"][0].size(), 3u);
    EXPECT_EQ(j["normal_irradiance"].size(), 3u);
    EXPECT_EQ(j["main_light"]["direction"].size(), 3u);
    // The default basis is SH L1 (docs/probe-basis.md): straight up, the linear function through
    // the 4 values gives (1/sqrt(3) + m/sqrt(3)) (E_0 + E_1 + E_2) + m E_3 with
    // m = (1 - sqrt(3)) / (1 + sqrt(3)), clamped at 0.
    EXPECT_EQ(j["basis_kind"], "sh1");
    const double m = (1.0 - std::sqrt(3.0)) / (1.0 + std::sqrt(3.0));
    for (int c = 0; c < 3; ++c) {
        const double up = j["irradiance"][0][c].get<double>() +
                          j["irradiance"][1][c].get<double>() + j["irradiance"][2][c].get<double>();
        const double want = std::max(0.0, (1.0 + m) / std::sqrt(3.0) * up +
                                              m * j["irradiance"][3][c].get<double>());
        EXPECT_NEAR(j["normal_irradiance"][c].get<float>(), want, 1e-5);
    }
    // 10.5 h lies half-way between the baked 9 h and 12 h: the blend of the two.
    probes::Bake b = probes::readBake(file());
    const int s = b.findSector(ivec2(j["sector"][0].get<int>(), j["sector"][1].get<int>()));
    ASSERT_GE(s, 0);
    const uint32_t u = j["index"][0], v = j["index"][1];
    probes::ProbeIrradiance e9 = probes::decodeProbe(b.sectors[size_t(s)], 16, u, v, 3);
    probes::ProbeIrradiance e12 = probes::decodeProbe(b.sectors[size_t(s)], 16, u, v, 4);
    for (int i = 0; i < 4; ++i)
        EXPECT_NEAR(j["irradiance"][i][0].get<float>(), 0.5f * (e9.basis[i].x + e12.basis[i].x),
                    1e-5f);
    r = runMeridian("probe --bake " + file().string() + " --at 0,0 --time 3");
    EXPECT_EQ(r.exitCode, 2) << r.output;
}

TEST_F(BakeCli, UpdateLeavesOtherSectorsByteIdentical) {
    ASSERT_EQ(bakeExit_, 0);
    fs::path copy = *dir_ / "update.mbake";
    fs::copy_file(file(), copy, fs::copy_options::overwrite_existing);
    CommandResult r =
        runMeridian("bake --update " + copy.string() + " --region -10,-10,10,10 --quiet");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    // The same world: the rebaked region comes out as it was, so the whole file is unchanged.
    EXPECT_EQ(readFile(copy), readFile(file()));
    // Another seed's world in the region: only sectors that meet the region may change.
    r = runMeridian("bake --update " + copy.string() + " --seed 4 --region -10,-10,10,10 --quiet");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    probes::Bake a = probes::readBake(file()), b = probes::readBake(copy);
    const float size = a.sectorSize();
    int same = 0;
    for (const probes::Sector& s : a.sectors) {
        const vec2 lo = a.grid.origin + vec2(s.index) * size, hi = lo + vec2(size);
        if (lo.x <= 10 && hi.x >= -10 && lo.y <= 10 && hi.y >= -10) continue;
        const int i = b.findSector(s.index);
        ASSERT_GE(i, 0);
        EXPECT_EQ(b.sectors[size_t(i)].texture, s.texture);
        ++same;
    }
    EXPECT_GT(same, 0);
    EXPECT_NE(readFile(copy), readFile(file()));
    EXPECT_EQ(runMeridian("bake --update " + copy.string()).exitCode, 2); // --region missing
}

TEST_F(BakeCli, BadFilesAndOptionsGiveOneClearError) {
    ASSERT_EQ(bakeExit_, 0);
    std::vector<uint8_t> bytes = readFile(file());
    fs::path bad = *dir_ / "bad.mbake";
    writeFileAtomic(bad, std::span<const uint8_t>(bytes.data(), bytes.size() / 2));
    for (const std::string cmd :
         {"info " + bad.string(), "probe --bake " + bad.string() + " --at 0,0,0",
          "export --bake " + bad.string() + " --dir " + (*dir_ / "x").string()}) {
        CommandResult r = runMeridian(cmd);
        EXPECT_EQ(r.exitCode, 1) << cmd;
        EXPECT_NE(r.output.find("meridian: error: "), std::string::npos) << r.output;
        EXPECT_NE(r.output.find("truncated"), std::string::npos) << r.output;
        EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    }
    // A byte in the last sector block (format v2: the sector data, then the world maps).
    {
        const probes::BakeHeader h = probes::parseBakeHeader(bytes, "bytes");
        ASSERT_FALSE(h.sectors.empty());
        bytes[h.sectors.back().offset + h.sectors.back().bytes - 10] ^= 0xff;
    }
    writeFileAtomic(bad, bytes);
    CommandResult r = runMeridian("info " + bad.string());
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.output.find("CRC"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("sector ("), std::string::npos) << r.output;
    EXPECT_EQ(runMeridian("bake --placement sideways --out x.mbake").exitCode, 2);
    EXPECT_EQ(runMeridian("bake --times 3,25 --out x.mbake").exitCode, 2);
    EXPECT_EQ(runMeridian("bake --spacing 0 --out x.mbake").exitCode, 2);
    EXPECT_EQ(runMeridian("bake --basis sh2 --out x.mbake").exitCode, 2);
    EXPECT_EQ(runMeridian("bake --lat 95 --out x.mbake").exitCode, 2);
    EXPECT_EQ(runMeridian("bake").exitCode, 2); // --out missing
    EXPECT_FALSE(fs::exists("x.mbake"));
}

// `--basis seed` keeps the seed's basis (docs/probe-basis.md), and the file says so; the default
// is SH L1.
TEST(BakeCliBasis, TheFileRecordsTheChosenBasis) {
    const fs::path dir = testOutDir("bake_cli_basis");
    const std::string args = "bake --scene town --size 40 --seed 1 --spacing 4 --times 12 "
                             "--face-resolution 4 --bounces 1 --threads 2 --quiet --out ";
    const fs::path seed = dir / "seed.mbake", sh1 = dir / "sh1.mbake";
    ASSERT_EQ(runMeridian(args + seed.string() + " --basis seed").exitCode, 0);
    ASSERT_EQ(runMeridian(args + sh1.string()).exitCode, 0);
    EXPECT_EQ(probes::readBake(seed).settings.basis, 0u);
    EXPECT_EQ(probes::readBake(sh1).settings.basis, 1u);
}

} // namespace
} // namespace meridian::test
