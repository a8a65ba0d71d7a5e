// Sharded bakes as a user runs them (docs/baker.md, "Shards"): `bake --shard I/N` for several N,
// `merge` of the parts, compared byte for byte with the single-process bake; and the parts merge
// refuses (missing, repeated, of another N, world or settings, a full bake), with nothing written.
#include "core/file.h"
#include "probes/bakefile.h"
#include "support/cli.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <set>
#include <string>
#include <vector>

namespace meridian::test {
namespace {

namespace fs = std::filesystem;

// A 5 x 5 grid of sectors of 4 x 4 columns: small, and with collided probes next to sector edges.
const std::string kArgs = "bake --scene town --size 80 --seed 3 --spacing 4 --sector-probes 4 "
                          "--face-resolution 8 --times 6,12,18 --threads 1 --quiet";

std::string q(const fs::path& p) {
    return "'" + p.string() + "'";
}

// Bakes the N parts of `args` into dir/partI-of-N.mbake.
std::vector<fs::path> bakeParts(const fs::path& dir, uint32_t n, const std::string& args = kArgs) {
    std::vector<fs::path> parts;
    for (uint32_t i = 0; i < n; ++i) {
        const fs::path p = dir / fmt::format("part{}-of-{}.mbake", i, n);
        CommandResult r = runMeridian(fmt::format("{} --shard {}/{} --out {}", args, i, n, q(p)));
        EXPECT_EQ(r.exitCode, 0) << r.output;
        parts.push_back(p);
    }
    return parts;
}

CommandResult merge(const std::vector<fs::path>& parts, const fs::path& out) {
    std::string cmd = "merge";
    for (const fs::path& p : parts) cmd += " " + q(p);
    return runMeridian(cmd + " --out " + q(out));
}

// Replaced probes whose source column lies in another sector: those are the links a shard
// boundary can cut.
int linksAcrossSectors(const probes::Bake& bake) {
    const int n = int(bake.settings.sectorProbes);
    int count = 0;
    for (const probes::Sector& s : bake.sectors)
        for (int v = 0; v < n; ++v)
            for (int u = 0; u < n; ++u) {
                const probes::ProbeInfo& p = s.probes[size_t(v * n + u)];
                if (p.state != probes::ProbeState::Replaced) continue;
                const ivec2 src = s.index * n + ivec2(u + p.linkDx, v + p.linkDy);
                if (ivec2(src.x / n, src.y / n) != s.index) ++count;
            }
    return count;
}

TEST(ShardedBake, MergeOfAnyShardCountIsTheSingleBake) {
    const fs::path dir = testOutDir("shard");
    const fs::path single = dir / "single.mbake";
    CommandResult r = runMeridian(kArgs + " --out " + q(single));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const std::vector<uint8_t> expected = readFile(single);
    const probes::Bake full = probes::readBake(single);
    ASSERT_FALSE(full.shard.has_value()) << "a full bake has no SHRD section";
    const uint32_t gridSectors = full.grid.sectorsX * full.grid.sectorsY;
    ASSERT_GE(gridSectors, 16u);
    // Otherwise the halo capture and the merge's copy would not be exercised.
    ASSERT_GT(linksAcrossSectors(full), 0);

    uint64_t crossTotal = 0;
    for (uint32_t n : {1u, 2u, 3u, 7u}) {
        SCOPED_TRACE(fmt::format("{} shards", n));
        std::vector<fs::path> parts = bakeParts(dir, n);
        std::set<std::pair<int, int>> held;
        for (uint32_t i = 0; i < n; ++i) {
            const std::optional<probes::ShardInfo> s = probes::readShardInfo(parts[i]);
            ASSERT_TRUE(s.has_value());
            EXPECT_EQ(s->index, i);
            EXPECT_EQ(s->count, n);
            EXPECT_EQ(s->worldHash, full.world.contentHash);
            for (ivec2 c : s->sectors) EXPECT_TRUE(held.insert({c.x, c.y}).second);
            // Every stored sector of the full bake that this shard holds is in the part.
            const probes::BakeHeader h = probes::readBakeHeader(parts[i]);
            for (const probes::Sector& sec : full.sectors)
                if (std::count(s->sectors.begin(), s->sectors.end(), sec.index))
                    EXPECT_GE(h.findSector(sec.index), 0);
        }
        EXPECT_EQ(held.size(), gridSectors) << "every sector in exactly one part";
        std::reverse(parts.begin(), parts.end()); // any order
        const fs::path merged = dir / fmt::format("merged-{}.mbake", n);
        r = merge(parts, merged);
        ASSERT_EQ(r.exitCode, 0) << r.output;
        EXPECT_TRUE(readFile(merged) == expected) << "merge of " << n << " parts != single bake";
        const size_t at = r.output.find("sectors, ");
        ASSERT_NE(at, std::string::npos) << r.output;
        crossTotal += std::stoull(r.output.substr(at + 9));
    }
    EXPECT_GT(crossTotal, 0u) << "no replaced probe linked across parts: the halo is untested";
}

// A town larger than a shard's reach (capture distance 4 m, one bounce, noon only: the region a
// shard needs is its band of sectors plus some 50 m), so a shard of its own world
// (--shard-world local) builds only part of it.
const std::string kLocalArgs =
    "bake --scene town --size 240 --seed 2 --spacing 4 --sector-probes 4 --face-resolution 4 "
    "--capture-distance 4 --bounces 1 --times 12 --threads 1";

TEST(ShardedBake, AShardOfItsOwnWorldBuildsOnlyItsRegion) {
    const fs::path dir = testOutDir("shard-local");
    const fs::path single = dir / "single.mbake";
    CommandResult r = runMeridian(kLocalArgs + " --quiet --out " + q(single));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const uint32_t n = 4;
    std::vector<fs::path> parts, local;
    uint64_t worldTriangles = 0;
    for (uint32_t i = 0; i < n; ++i) {
        // The default (the whole world in every shard): the single bake's bytes once merged.
        const fs::path p = dir / fmt::format("part{}.mbake", i);
        r = runMeridian(fmt::format("{} --quiet --shard {}/{} --out {}", kLocalArgs, i, n, q(p)));
        ASSERT_EQ(r.exitCode, 0) << r.output;
        parts.push_back(p);
        // Its own region: fewer triangles than the world (its log line: "M of N triangles").
        const fs::path l = dir / fmt::format("local{}.mbake", i);
        const fs::path js = dir / fmt::format("local{}.json", i);
        r = runMeridian(fmt::format("{} --shard {}/{} --shard-world local --out {} --stats {}",
                                    kLocalArgs, i, n, q(l), q(js)));
        ASSERT_EQ(r.exitCode, 0) << r.output;
        const size_t at = r.output.find(" triangles\n");
        const size_t of = r.output.rfind(" of ", at);
        ASSERT_TRUE(at != std::string::npos && of != std::string::npos) << r.output;
        const uint64_t whole = std::stoull(r.output.substr(of + 4, at - of - 4));
        worldTriangles = whole;
        const nlohmann::json j = nlohmann::json::parse(readTextFile(js));
        const uint64_t mine = j["shard"]["world_triangles"].get<uint64_t>();
        EXPECT_GT(mine, 0u);
        EXPECT_LT(double(mine), 0.85 * double(whole))
            << "shard " << i << " built " << mine << " of the world's " << whole;
        local.push_back(l);
    }
    const fs::path merged = dir / "merged.mbake";
    r = merge(parts, merged);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_TRUE(readFile(merged) == readFile(single)) << "merge of 4 parts != single bake";
    // The parts of shards of their own worlds merge into the single bake's bytes as well: the
    // ray scene is made of the same cells (docs/baker.md, "A shard's own world").
    const fs::path mergedLocal = dir / "merged-local.mbake";
    r = merge(local, mergedLocal);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_TRUE(readFile(mergedLocal) == readFile(single)) << "merge of 4 local parts != single";

    // With grid placement a shard builds its own world by default (--shard-world auto): the
    // parts merge into the single bake's bytes.
    const std::string grid = kLocalArgs + " --placement grid --quiet";
    ASSERT_EQ(runMeridian(grid + " --out " + q(dir / "grid.mbake")).exitCode, 0);
    std::vector<fs::path> gridParts;
    for (uint32_t i = 0; i < n; ++i) {
        gridParts.push_back(dir / fmt::format("grid{}.mbake", i));
        const fs::path js = dir / fmt::format("grid{}.json", i);
        r = runMeridian(fmt::format("{} --shard {}/{} --out {} --stats {}", grid, i, n,
                                    q(gridParts.back()), q(js)));
        ASSERT_EQ(r.exitCode, 0) << r.output;
        const nlohmann::json j = nlohmann::json::parse(readTextFile(js));
        EXPECT_LT(double(j["shard"]["world_triangles"].get<uint64_t>()),
                  0.85 * double(worldTriangles))
            << "grid shard " << i << " did not build its own world";
    }
    ASSERT_EQ(merge(gridParts, dir / "grid-merged.mbake").exitCode, 0);
    EXPECT_TRUE(readFile(dir / "grid-merged.mbake") == readFile(dir / "grid.mbake"))
        << "merge of 4 grid parts (auto: local) != single";

    // The memory estimate is the shard's own: a limit the single bake is refused under lets a
    // shard of its own world bake.
    const std::string limit = " --memory-limit 95M --out " + q(dir / "limited.mbake");
    r = runMeridian(kLocalArgs + limit);
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_NE(r.output.find("refused"), std::string::npos) << r.output;
    r = runMeridian(kLocalArgs + " --shard 1/4 --shard-world local" + limit);
    EXPECT_EQ(r.exitCode, 0) << r.output;
}

TEST(ShardedBake, MergeRefusesPartsThatDoNotMakeOneBake) {
    const fs::path dir = testOutDir("shard");
    const std::vector<fs::path> p = bakeParts(dir, 3);
    const fs::path otherN = dir / "other-n.mbake", otherWorld = dir / "other-world.mbake",
                   otherSettings = dir / "other-settings.mbake", full = dir / "full.mbake";
    ASSERT_EQ(runMeridian(kArgs + " --shard 0/2 --out " + q(otherN)).exitCode, 0);
    std::string world = kArgs;
    world.replace(world.find("--seed 3"), 8, "--seed 4");
    ASSERT_EQ(runMeridian(world + " --shard 1/3 --out " + q(otherWorld)).exitCode, 0);
    std::string settings = kArgs;
    settings.replace(settings.find("--times 6,12,18"), 15, "--times 6,12");
    ASSERT_EQ(runMeridian(settings + " --shard 1/3 --out " + q(otherSettings)).exitCode, 0);
    ASSERT_EQ(runMeridian(kArgs + " --out " + q(full)).exitCode, 0);

    // A good merge first: a refused merge must leave this file as it is.
    const fs::path out = dir / "out.mbake";
    ASSERT_EQ(merge(p, out).exitCode, 0);
    const std::vector<uint8_t> good = readFile(out);
    const fs::path fresh = dir / "never.mbake";
    struct Case {
        std::vector<fs::path> parts;
        std::string names, says;
    };
    const std::vector<Case> cases = {
        {{p[0], p[1]}, "shard 2 of 3", "missing"},
        {{p[0], p[1], p[1], p[2]}, p[1].string(), "again"},
        {{p[0], p[1], otherN}, otherN.string(), "differently split"},
        {{p[0], otherWorld, p[2]}, otherWorld.string(), "another world"},
        {{p[0], otherSettings, p[2]}, otherSettings.string(), "other settings"},
        {{p[0], full, p[2]}, full.string(), "not a part"},
        {{p[0], dir / "absent.mbake", p[2]}, (dir / "absent.mbake").string(), ""},
    };
    for (const Case& c : cases) {
        for (const fs::path& target : {out, fresh}) {
            CommandResult r = merge(c.parts, target);
            EXPECT_EQ(r.exitCode, 1) << r.output;
            EXPECT_NE(r.output.find(c.names), std::string::npos) << r.output;
            EXPECT_NE(r.output.find(c.says), std::string::npos) << r.output;
            EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
        }
        EXPECT_TRUE(readFile(out) == good) << "a refused merge changed " << out;
        EXPECT_FALSE(fs::exists(fresh)) << "a refused merge wrote " << fresh;
    }
    // Usage errors: exit 2.
    EXPECT_EQ(runMeridian("merge --out " + q(fresh)).exitCode, 2);
    EXPECT_EQ(runMeridian("merge " + q(p[0])).exitCode, 2);
    EXPECT_EQ(merge({p[0], p[1], p[2]}, p[1]).exitCode, 2);
    for (const char* bad : {"3/3", "1", "a/4", "0/0", "-1/2"}) {
        CommandResult r = runMeridian(kArgs + " --shard " + bad + " --out " + q(fresh));
        EXPECT_EQ(r.exitCode, 2) << bad << ": " << r.output;
        EXPECT_NE(r.output.find("--shard"), std::string::npos) << r.output;
    }
    // A part is not a bake to update: merge first.
    CommandResult r =
        runMeridian("bake --update " + q(p[0]) + " --region 0,0,4,4 --out " + q(fresh));
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_NE(r.output.find("shard 0 of 3"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(fresh));
}

} // namespace
} // namespace meridian::test
