// The two-level test courtyard (scene/courtyard.h): the committed glTF is what the generator
// makes, spawn nodes load, and the navmesh keeps the levels people walk on and not the roofs.
#include "core/error.h"
#include "core/file.h"
#include "scene/courtyard.h"
#include "scene/navmesh.h"
#include "scene/scene.h"
#include "support/cli.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace meridian {

using scene::Courtyard;
using scene::CourtyardFloor;
using scene::CourtyardInfo;
using scene::CourtyardParams;
using scene::generateCourtyard;
using scene::hashWorld;
using scene::loadGltf;
using scene::loadGltfFromMemory;
using scene::NavAgent;
using scene::NavMesh;
using scene::ReachRule;

namespace {

std::filesystem::path courtyardFile() {
    return test::testDataDir() / "courtyard" / "courtyard.glb";
}

vec2 centre(const CourtyardFloor& f) {
    return 0.5f * (f.min + f.max);
}

// A point 0.2 m above the middle of a floor (away from the pillars, which stand at y 28.7-29.3).
vec3 onFloor(const CourtyardFloor& f, float dx = 0.0f) {
    const vec2 c = centre(f) + vec2(dx, 0.0f);
    const float y = f.name == "gallery" || f.name == "arcade" ? 31.5f : c.y;
    return vec3(c.x, y, f.z + 0.2f);
}

TEST(Courtyard, CommittedFileIsWhatTheGeneratorMakes) {
    // scripts/make-test-courtyard.sh writes the file; a stale file fails here.
    const Courtyard made = generateCourtyard();
    const World loaded = loadGltf(courtyardFile());
    const FlatScene a = flatten(made.world), b = flatten(loaded);
    ASSERT_EQ(a.indices.size(), b.indices.size());
    ASSERT_EQ(a.positions.size(), b.positions.size());
    for (size_t i = 0; i < a.positions.size(); ++i)
        ASSERT_LT(glm::length(a.positions[i] - b.positions[i]), 1e-4f) << "vertex " << i;
    ASSERT_EQ(loaded.spawns.size(), 1u);
    EXPECT_EQ(loaded.spawns[0].name, "meridian_spawn_court");
    EXPECT_LT(glm::length(loaded.spawns[0].position - made.info.spawn), 1e-4f);
    // The spawn point is part of the content hash.
    World noSpawn = loaded;
    noSpawn.spawns.clear();
    EXPECT_NE(hashWorld(loaded), hashWorld(noSpawn));
}

TEST(Courtyard, EveryLevelPeopleWalkOnIsReachableAndNoRoofIs) {
    const Courtyard c = generateCourtyard();
    const World loaded = loadGltf(courtyardFile());
    const CourtyardInfo& in = c.info;
    for (const World* w : {&c.world, &loaded}) {
        // With the spawn node, and with the default rule (no seeds): the same answer.
        for (bool spawns : {true, false}) {
            ReachRule rule;
            rule.useWorldSpawns = spawns;
            const NavMesh nav = NavMesh::build(*w, NavAgent{}, rule);
            for (const CourtyardFloor* f : {&in.court, &in.arcade, &in.gallery, &in.bridge,
                                            &in.street, &in.terrace, &in.room})
                EXPECT_TRUE(nav.isReachable(onFloor(*f), 1.0f, 0.5f))
                    << f->name << (spawns ? " (spawn)" : " (default)");
            EXPECT_TRUE(nav.isReachable(vec3(41.5f, 23.0f, 2.2f), 0.5f, 0.5f)) << "the ramp";
            for (const CourtyardFloor* f : {&in.roof, &in.roomRoof}) {
                vec3 q;
                ASSERT_TRUE(nav.nearestPoint(onFloor(*f), 1.0f, 0.5f, false, &q))
                    << f->name << " is walkable";
                EXPECT_FALSE(nav.isReachable(onFloor(*f), 1.0f, 0.5f)) << f->name;
            }
        }
    }
}

TEST(Courtyard, WithoutTheRampTheGalleryIsItsOwnRegionAndNotKept) {
    CourtyardParams p;
    p.ramp = false;
    Courtyard c = generateCourtyard(p);
    c.world.spawns.clear();
    const CourtyardInfo& in = c.info;
    const NavMesh nav = NavMesh::build(c.world);
    // The upper level (gallery, bridge, terrace) is one region of its own: not kept. Neither is
    // the roof, which is large (over 20 % of the ground's area) but above the ground's level.
    const int upper = nav.regionNear(onFloor(in.gallery), 1.0f, 0.5f);
    ASSERT_GE(upper, 0);
    EXPECT_EQ(nav.regionNear(onFloor(in.terrace), 1.0f, 0.5f), upper);
    EXPECT_NE(nav.regionNear(onFloor(in.court), 1.0f, 0.5f), upper);
    EXPECT_FALSE(nav.regions()[size_t(upper)].kept) << nav.regions()[size_t(upper)].why;
    const int roof = nav.regionNear(onFloor(in.roof), 1.0f, 0.5f);
    ASSERT_GE(roof, 0);
    EXPECT_TRUE(nav.regions()[size_t(roof)].large);
    EXPECT_FALSE(nav.regions()[size_t(roof)].kept);
    EXPECT_EQ(nav.regions()[size_t(roof)].why, "large, above the lowest level");
    EXPECT_FALSE(nav.isReachable(onFloor(in.gallery), 1.0f, 0.5f));
    EXPECT_TRUE(nav.isReachable(onFloor(in.arcade), 1.0f, 0.5f));
    EXPECT_TRUE(nav.isReachable(onFloor(in.court), 1.0f, 0.5f));
    // A seed on the gallery and one in the court: both levels.
    ReachRule rule;
    rule.seeds = {{onFloor(in.gallery), "gallery"}, {c.info.spawn, "court"}};
    const NavMesh both = NavMesh::build(c.world, NavAgent{}, rule);
    EXPECT_TRUE(both.isReachable(onFloor(in.gallery), 1.0f, 0.5f));
    EXPECT_TRUE(both.isReachable(onFloor(in.court), 1.0f, 0.5f));
    EXPECT_FALSE(both.isReachable(onFloor(in.roof), 1.0f, 0.5f));
}

TEST(Courtyard, SpawnNodesByNameOrExtrasLoad) {
    // A minimal glTF: one triangle, a node named meridian_spawn_a and one tagged by extras.
    const std::string gltf = R"({
      "asset": {"version": "2.0"},
      "buffers": [{"byteLength": 36,
        "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAAAAAAIC/"}],
      "bufferViews": [{"buffer": 0, "byteLength": 36}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                     "min": [0, 0, -1], "max": [1, 0, 0]}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
      "nodes": [{"mesh": 0}, {"name": "meridian_spawn_a", "translation": [1, 2, 3]},
                {"name": "door", "translation": [4, 5, 6], "extras": {"meridian": "spawn"}},
                {"name": "other", "extras": {"meridian": "something else"}}],
      "scenes": [{"nodes": [0, 1, 2, 3]}]
    })";
    const World w = loadGltfFromMemory(
        std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(gltf.data()), gltf.size()),
        "spawns.gltf");
    ASSERT_EQ(w.spawns.size(), 2u);
    EXPECT_EQ(w.spawns[0].name, "meridian_spawn_a");
    // glTF (x, y, z) is Meridian (x, -z, y).
    EXPECT_LT(glm::length(w.spawns[0].position - vec3(1, -3, 2)), 1e-5f);
    EXPECT_EQ(w.spawns[1].name, "door");
    EXPECT_LT(glm::length(w.spawns[1].position - vec3(4, -6, 5)), 1e-5f);
}

TEST(Courtyard, InspectShowsTheRegionsAndSeedsAreChecked) {
    auto dir = test::testOutDir("courtyard_inspect");
    const std::string file = courtyardFile().string();
    auto stats = dir / "stats.json";
    auto r = test::runMeridian(fmt::format("inspect --scene {} --stats {} --topdown {}", file,
                                           stats.string(), (dir / "top.png").string()));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("seed: spawn node 'meridian_spawn_court'"), std::string::npos)
        << r.output;
    auto j = nlohmann::json::parse(readTextFile(stats));
    int kept = 0;
    for (const auto& reg : j.at("regions")) kept += reg.at("kept").get<bool>();
    EXPECT_EQ(kept, 1) << r.output;
    // --walk-from on the roof replaces the spawn node.
    r = test::runMeridian(fmt::format("inspect --scene {} --walk-from 20,40,8", file));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("seed: --walk-from 20,40,8"), std::string::npos) << r.output;
    // In the air above the court, and outside the world: usage errors naming the seed.
    r = test::runMeridian(fmt::format("inspect --scene {} --walk-from 20,14,6", file));
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_NE(r.output.find("20,14,6: no walkable ground"), std::string::npos) << r.output;
    r = test::runMeridian(fmt::format("inspect --scene {} --walk-from 200,14,0", file));
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_NE(r.output.find("outside the world"), std::string::npos) << r.output;
}

} // namespace
} // namespace meridian
