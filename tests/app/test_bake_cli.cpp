// The bake commands as a user runs them: bake, info, export, probe, --update, and their errors.
#include "probes/bakefile.h"
#include "probes/export.h"
#include "core/file.h"
#include "core/image.h"
#include "support/cli.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>

namespace meridian::test {
namespace {

namespace fs = std::filesystem;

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

TEST_F(BakeCli, ExportPngAndDds) {
    ASSERT_EQ(bakeExit_, 0);
    probes::Bake b = probes::readBake(file());
    fs::path png = *dir_ / "png", dds = *dir_ / "dds";
    CommandResult r =
        runMeridian(fmt::format("export --bake {} --dir {}", file().string(), png.string()));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    nlohmann::json m = nlohmann::json::parse(readTextFile(png / "manifest.json"));
    ASSERT_EQ(m["sectors"].size(), b.sectors.size());
    EXPECT_EQ(m["texture"]["width"], 48);
    EXPECT_EQ(m["basis"].size(), 4u);
    // The PNG holds the stored bytes unchanged.
    const probes::Sector& s = b.sectors.front();
    Image8 img = readPng(png / m["sectors"][0]["image"].get<std::string>());
    EXPECT_EQ(img.width, 48u);
    EXPECT_EQ(img.height, 128u);
    EXPECT_EQ(img.rgba, s.texture);
    EXPECT_EQ(m["sectors"][0]["heights"].size(), 256u);

    r = runMeridian(
        fmt::format("export --bake {} --dir {} --format dds", file().string(), dds.string()));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    std::vector<uint8_t> d = readFile(dds / fmt::format("sector_{}_{}.dds", s.index.x, s.index.y));
    ASSERT_EQ(d.size(), 128u + 12 * 32 * 16); // header + 12 x 32 BC3 blocks
    EXPECT_EQ(std::string(d.begin(), d.begin() + 4), "DDS ");
    EXPECT_EQ(std::string(d.begin() + 84, d.begin() + 88), "DXT5");
    // Every block decodes close to the stored texels (BC3: alpha exact-ish, colour 565-ish).
    double err = 0.0;
    for (uint32_t by = 0; by < 32; ++by)
        for (uint32_t bx = 0; bx < 12; ++bx) {
            uint8_t texels[64];
            probes::decodeBc3Block(&d[128 + (by * 12 + bx) * 16], texels);
            for (int y = 0; y < 4; ++y)
                for (int x = 0; x < 4; ++x)
                    for (int c = 0; c < 4; ++c)
                        err += std::abs(int(texels[(y * 4 + x) * 4 + c]) -
                                        int(s.texture[((by * 4 + y) * 48 + bx * 4 + x) * 4 + c]));
        }
    EXPECT_LT(err / (48.0 * 128 * 4), 6.0); // mean absolute error in 8-bit steps
    EXPECT_EQ(runMeridian(fmt::format("export --bake {} --dir {} --format tga", file().string(),
                                      dds.string()))
                  .exitCode,
              2);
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
    // Straight up, the reconstruction is the mean of the three upper directions.
    for (int c = 0; c < 3; ++c) {
        const float mean =
            (j["irradiance"][0][c].get<float>() + j["irradiance"][1][c].get<float>() +
             j["irradiance"][2][c].get<float>()) /
            3.0f;
        EXPECT_NEAR(j["normal_irradiance"][c].get<float>(), mean, 1e-5f);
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
    bytes[bytes.size() - 10] ^= 0xff;
    writeFileAtomic(bad, bytes);
    CommandResult r = runMeridian("info " + bad.string());
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.output.find("CRC"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("sector ("), std::string::npos) << r.output;
    EXPECT_EQ(runMeridian("bake --placement sideways --out x.mbake").exitCode, 2);
    EXPECT_EQ(runMeridian("bake --times 3,25 --out x.mbake").exitCode, 2);
    EXPECT_EQ(runMeridian("bake --spacing 0 --out x.mbake").exitCode, 2);
    EXPECT_EQ(runMeridian("bake --lat 95 --out x.mbake").exitCode, 2);
    EXPECT_EQ(runMeridian("bake").exitCode, 2); // --out missing
    EXPECT_FALSE(fs::exists("x.mbake"));
}

} // namespace
} // namespace meridian::test
