// `bake --walk-from` and the errors of navmesh placement as a user meets them: seeds outside the
// world or off walkable ground (usage, exit 2), a scene with no walkable surface (exit 1), and
// nothing written in either case.
#include "core/file.h"
#include "scene/courtyard.h"
#include "scene/scene.h"
#include "support/cli.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace meridian::test {
namespace {

namespace fs = std::filesystem;

std::string courtyard() {
    return (testDataDir() / "courtyard" / "courtyard.glb").string();
}

// Cheap bake settings: the tests look at placement only.
constexpr const char* kCheap = "--face-resolution 4 --times 12 --capture-distance 8 --threads 2";

TEST(WalkCli, SeedOnTheRoofPutsEveryProbeThere) {
    const fs::path dir = testOutDir("walk_cli");
    const scene::CourtyardInfo info = scene::generateCourtyard().info;
    auto r = runMeridian(fmt::format("bake --scene {} {} --walk-from 20,40,8 --out {} --stats {}",
                                     courtyard(), kCheap, (dir / "roof.mbake").string(),
                                     (dir / "roof.json").string()));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const auto j = nlohmann::json::parse(readTextFile(dir / "roof.json"));
    // Every 2 m column over the roof (x in [0, 44], y in [28, 44]) and nothing else.
    const int roofColumns = int((info.roof.max.x - info.roof.min.x) / 2.0f) *
                            int((info.roof.max.y - info.roof.min.y) / 2.0f);
    EXPECT_EQ(j.at("probes").at("navmesh").get<int>(), roofColumns) << r.output;
    // The default (the file's spawn node in the court) puts none there: many more probes.
    r = runMeridian(fmt::format("bake --scene {} {} --out {} --stats {}", courtyard(), kCheap,
                                (dir / "court.mbake").string(), (dir / "court.json").string()));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const auto k = nlohmann::json::parse(readTextFile(dir / "court.json"));
    EXPECT_GT(k.at("probes").at("navmesh").get<int>(), 2 * roofColumns);
}

TEST(WalkCli, BadSeedsAreUsageErrorsAndWriteNothing) {
    const fs::path dir = testOutDir("walk_cli_bad");
    const fs::path out = dir / "x.mbake";
    for (const char* seed : {"20,14", "20,14,zero", "500,14,0", "20,14,6"}) {
        auto r = runMeridian(fmt::format("bake --scene {} {} --walk-from {} --out {}", courtyard(),
                                         kCheap, seed, out.string()));
        EXPECT_EQ(r.exitCode, 2) << seed << ": " << r.output;
        EXPECT_NE(r.output.find("--walk-from"), std::string::npos) << r.output;
        EXPECT_NE(r.output.find(seed), std::string::npos) << r.output;
        EXPECT_FALSE(fs::exists(out)) << seed;
    }
    auto r = runMeridian(fmt::format("bake --scene {} {} --placement grid --walk-from 20,14,0 "
                                     "--out {}",
                                     courtyard(), kCheap, out.string()));
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_FALSE(fs::exists(out));
}

TEST(WalkCli, NoWalkableSurfaceIsOneClearError) {
    const fs::path dir = testOutDir("walk_cli_wall");
    // One vertical wall, 20 m by 10 m: triangles, but nothing to stand on.
    World wall;
    Mesh m;
    m.positions = {vec3(0, 0, 0), vec3(20, 0, 0), vec3(20, 0, 10), vec3(0, 0, 10)};
    m.normals.assign(4, vec3(0, -1, 0));
    m.uvs.assign(4, vec2(0.0f));
    m.indices = {0, 1, 2, 0, 2, 3};
    wall.meshes.push_back(m);
    wall.materials.push_back({});
    wall.instances.push_back({0, mat4(1.0f)});
    const fs::path file = dir / "wall.glb";
    scene::saveGltf(wall, file);
    const fs::path out = dir / "wall.mbake";
    auto r = runMeridian(
        fmt::format("bake --scene {} {} --out {}", file.string(), kCheap, out.string()));
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_NE(r.output.find("wall.glb: no walkable surface"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out));
    // Grid placement does not need one.
    r = runMeridian(fmt::format("bake --scene {} {} --placement grid --out {}", file.string(),
                                kCheap, out.string()));
    EXPECT_EQ(r.exitCode, 0) << r.output;
}

} // namespace
} // namespace meridian::test
