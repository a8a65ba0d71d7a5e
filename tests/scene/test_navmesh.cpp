// Navmesh (Recast/Detour) on hand-made scenes whose walkable region is known, and on the town.
#include "core/error.h"
#include "core/file.h"
#include "core/image.h"
#include "scene/navmesh.h"
#include "scene/town.h"
#include "support/cli.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

namespace meridian {

using scene::generateTownWithInfo;
using scene::NavAgent;
using scene::NavMesh;
using scene::NavPolygon;
using scene::NavRegion;
using scene::ReachRule;
using scene::Town;

namespace {

// Appends the quad a-b-c-d (counter-clockwise seen from its front) as two triangles.
void addQuad(FlatScene& s, vec3 a, vec3 b, vec3 c, vec3 d) {
    const uint32_t base = uint32_t(s.positions.size());
    const vec3 n = glm::normalize(glm::cross(b - a, c - a));
    for (vec3 p : {a, b, c, d}) {
        s.positions.push_back(p);
        s.normals.push_back(n);
        s.tangents.push_back(vec4(1, 0, 0, 1));
        s.uvs.push_back(vec2(0.0f));
        s.bounds.extend(p);
    }
    for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) s.indices.push_back(base + i);
    s.triangleMaterial.push_back(0);
    s.triangleMaterial.push_back(0);
}

// A closed box with outward-facing sides.
void addBox(FlatScene& s, vec3 lo, vec3 hi) {
    addQuad(s, {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z});
    addQuad(s, {lo.x, lo.y, lo.z}, {lo.x, hi.y, lo.z}, {hi.x, hi.y, lo.z}, {hi.x, lo.y, lo.z});
    addQuad(s, {lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, lo.y, hi.z}, {lo.x, lo.y, hi.z});
    addQuad(s, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z}, {lo.x, hi.y, hi.z}, {hi.x, hi.y, hi.z});
    addQuad(s, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {hi.x, hi.y, hi.z}, {hi.x, lo.y, hi.z});
    addQuad(s, {lo.x, hi.y, lo.z}, {lo.x, lo.y, lo.z}, {lo.x, lo.y, hi.z}, {lo.x, hi.y, hi.z});
}

FlatScene plane(float half = 20.0f, float z = 0.0f) {
    FlatScene s;
    addQuad(s, {-half, -half, z}, {half, -half, z}, {half, half, z}, {-half, half, z});
    return s;
}

// A platform of the given height at x in [4, 12], y in [-4, 4], reached from the plane by a ramp
// of the given slope rising eastwards to its west edge.
FlatScene rampToPlatform(float slopeDeg, float top) {
    FlatScene s = plane();
    addBox(s, {4, -4, 0}, {12, 4, top});
    float run = top / std::tan(glm::radians(slopeDeg));
    addQuad(s, {4 - run, -2, 0}, {4, -2, top}, {4, 2, top}, {4 - run, 2, 0});
    return s;
}

TEST(NavMesh, BoxFootprintIsNotWalkableAndThePlaneIs) {
    FlatScene s = plane();
    addBox(s, {-2, -2, 0}, {2, 2, 3});
    NavMesh nav = NavMesh::build(s);
    ASSERT_FALSE(nav.polygons().empty());
    EXPECT_TRUE(nav.isReachable({10, 10, 0}));
    EXPECT_TRUE(nav.isReachable({-15, 3, 0}));
    // At ground level inside the footprint nothing is walkable within a metre up or down.
    vec3 q;
    EXPECT_FALSE(nav.nearestPoint({0, 0, 0}, 1.0f, 1.0f, false, &q));
    EXPECT_FALSE(nav.isReachable({0, 0, 0}, 1.0f, 1.0f));
    // The top of the box is walkable but nobody gets up there: it is its own component.
    ASSERT_TRUE(nav.nearestPoint({0, 0, 3}, 0.5f, 0.5f, false, &q));
    EXPECT_NEAR(q.z, 3.0f, 0.25f);
    EXPECT_FALSE(nav.isReachable({0, 0, 3}));
    EXPECT_GE(nav.componentCount(), 2);

    // Without the closed-interior test Recast sees a 3 m high room inside the box: walkable,
    // but walled in, so it is not reachable either.
    NavAgent agent;
    agent.solidInteriors = false;
    NavMesh hollow = NavMesh::build(s, agent);
    EXPECT_TRUE(hollow.nearestPoint({0, 0, 0}, 1.0f, 1.0f, false, &q));
    EXPECT_FALSE(hollow.isReachable({0, 0, 0}, 1.0f, 1.0f));
    EXPECT_TRUE(hollow.isReachable({10, 10, 0}));
}

TEST(NavMesh, WalkableAreaIsPlaneMinusGrownFootprint) {
    FlatScene s = plane();
    addBox(s, {-2, -2, 0}, {2, 2, 3});
    NavAgent agent;
    NavMesh nav = NavMesh::build(s, agent);
    // The agent keeps its radius from the box and from the plane's outer edge (a drop). Recast
    // erodes by ceil(r / cs) voxels (0.6 m for 0.4 m at 0.3 m), rounds contours to voxels and
    // simplifies them by up to 1.3 voxels, so allow about one voxel along every edge.
    const float r = agent.radius;
    const float outer = (40 - 2 * r) * (40 - 2 * r);
    const float footprint = (4 + 2 * r) * (4 + 2 * r);
    const float expected = outer - footprint;
    const float perimeter = 4 * (40 - 2 * r) + 4 * (4 + 2 * r);
    const float tolerance = perimeter * agent.cellSize * 1.5f;
    float groundArea = 0.0f;
    for (const NavPolygon& p : nav.polygons())
        if (p.reachable) groundArea += p.area;
    EXPECT_NEAR(groundArea, expected, tolerance) << "walkable " << nav.walkableArea();
    EXPECT_FLOAT_EQ(groundArea, nav.reachableArea());
    EXPECT_LT(nav.reachableArea(), 1600.0f - 16.0f);
    // The rest of the walkable area is the top of the box (4 m square, eroded at its edges).
    const float top = nav.walkableArea() - nav.reachableArea();
    EXPECT_GT(top, 4.0f);
    EXPECT_LT(top, 16.0f);
}

TEST(NavMesh, PolygonsAreInWorldAxes) {
    FlatScene s = plane(20.0f, 2.5f);
    NavMesh nav = NavMesh::build(s);
    ASSERT_FALSE(nav.polygons().empty());
    for (const NavPolygon& p : nav.polygons()) {
        ASSERT_GE(p.vertices.size(), 3u);
        for (const vec3& v : p.vertices) {
            EXPECT_NEAR(v.z, 2.5f, 0.21f); // heights are voxel-quantized
            EXPECT_LE(std::abs(v.x), 20.0f);
            EXPECT_LE(std::abs(v.y), 20.0f);
        }
        EXPECT_TRUE(p.reachable);
        EXPECT_EQ(p.component, 0);
    }
    // One component over all tiles: the 40 m plane spans 2 x 2 tiles of 38.4 m.
    EXPECT_EQ(nav.componentCount(), 1);
    EXPECT_GE(nav.tileCount(), 4);
}

TEST(NavMesh, SmallTilesLinkIntoOneRegion) {
    FlatScene s = plane();
    addBox(s, {-2, -2, 0}, {2, 2, 3});
    NavMesh big = NavMesh::build(s);
    NavAgent agent;
    agent.tileCells = 32; // 9.6 m tiles: 5 x 5 of them
    NavMesh small = NavMesh::build(s, agent);
    EXPECT_GE(small.tileCount(), 16);
    // Links across tile edges join the ground into one region of the same area.
    EXPECT_NEAR(small.reachableArea(), big.reachableArea(), 0.02f * big.reachableArea());
    EXPECT_TRUE(small.isReachable({-15, -15, 0}));
    EXPECT_TRUE(small.isReachable({15, 15, 0}));
    EXPECT_TRUE(small.isReachable({0.5f, -12, 0}));
}

TEST(NavMesh, NearestPointLiesOnThePlane) {
    FlatScene s = plane();
    addBox(s, {-2, -2, 0}, {2, 2, 3});
    NavMesh nav = NavMesh::build(s);
    vec3 q;
    ASSERT_TRUE(nav.nearestPoint({7.3f, -5.1f, 1.2f}, 1.0f, 2.0f, true, &q));
    EXPECT_NEAR(q.x, 7.3f, 1e-3f);
    EXPECT_NEAR(q.y, -5.1f, 1e-3f);
    EXPECT_NEAR(q.z, 0.0f, 0.25f);
    // Next to the box the nearest walkable point is pushed out by at least the agent radius.
    ASSERT_TRUE(nav.nearestPoint({2.1f, 0, 0}, 2.0f, 1.0f, true, &q));
    EXPECT_GE(q.x, 2.0f + 0.4f - 0.05f);
    EXPECT_NEAR(q.y, 0.0f, 0.3f);
    // Too far from anything: no point.
    EXPECT_FALSE(nav.nearestPoint({60, 60, 0}, 1.0f, 1.0f, false, &q));
    EXPECT_FALSE(nav.nearestPoint({5, 5, 10}, 1.0f, 2.0f, false, &q));
}

TEST(NavMesh, WalledCourtyardIsUnreachable) {
    FlatScene s = plane();
    // Walls 4 m high, 0.3 m thick, round a 10 m courtyard at x, y in [4, 14].
    addBox(s, {3.7f, 3.7f, 0}, {14.3f, 4, 4});
    addBox(s, {3.7f, 14, 0}, {14.3f, 14.3f, 4});
    addBox(s, {3.7f, 4, 0}, {4, 14, 4});
    addBox(s, {14, 4, 0}, {14.3f, 14, 4});
    NavMesh nav = NavMesh::build(s);
    vec3 q;
    ASSERT_TRUE(nav.nearestPoint({9, 9, 0}, 0.5f, 1.0f, false, &q)) << "the courtyard is walkable";
    EXPECT_FALSE(nav.isReachable({9, 9, 0}));
    EXPECT_FALSE(nav.nearestPoint({9, 9, 0}, 0.5f, 1.0f, true, &q));
    EXPECT_TRUE(nav.isReachable({-10, -10, 0}));
    EXPECT_TRUE(nav.isReachable({9, 2, 0}));  // just south of the wall, outside
    EXPECT_TRUE(nav.isReachable({16, 9, 0})); // east of it
    EXPECT_GE(nav.componentCount(), 2);
    // The courtyard's area (about 9 m square after erosion) is the unreachable part.
    float unreachable = nav.walkableArea() - nav.reachableArea();
    EXPECT_GT(unreachable, 70.0f);
    EXPECT_LT(unreachable, 100.0f);
    for (const NavPolygon& p : nav.polygons()) {
        vec3 c(0.0f);
        for (const vec3& v : p.vertices) c += v / float(p.vertices.size());
        bool inCourtyard = c.x > 4 && c.x < 14 && c.y > 4 && c.y < 14 && c.z < 1;
        if (inCourtyard) {
            EXPECT_FALSE(p.reachable);
            EXPECT_GT(p.component, 0);
        }
    }
}

TEST(NavMesh, OpenCourtyardIsReachable) {
    FlatScene s = plane();
    // The same walls with a 2 m gate in the south wall.
    addBox(s, {3.7f, 3.7f, 0}, {8, 4, 4});
    addBox(s, {10, 3.7f, 0}, {14.3f, 4, 4});
    addBox(s, {3.7f, 14, 0}, {14.3f, 14.3f, 4});
    addBox(s, {3.7f, 4, 0}, {4, 14, 4});
    addBox(s, {14, 4, 0}, {14.3f, 14, 4});
    NavMesh nav = NavMesh::build(s);
    EXPECT_TRUE(nav.isReachable({9, 9, 0}));
}

TEST(NavMesh, LowStepIsClimbedAndHighStepIsNot) {
    for (float step : {0.4f, 1.0f}) {
        FlatScene s = plane();
        addBox(s, {4, -4, 0}, {12, 4, step});
        NavMesh nav = NavMesh::build(s);
        vec3 q;
        ASSERT_TRUE(nav.nearestPoint({8, 0, step}, 0.5f, 0.3f, false, &q)) << "step " << step;
        EXPECT_NEAR(q.z, step, 0.25f); // detail heights sit up to 2 voxels high
        EXPECT_EQ(nav.isReachable({8, 0, step}, 0.5f, 0.3f), step < 0.5f) << "step " << step;
    }
}

TEST(NavMesh, GentleRampIsWalkableAndSteepRampIsNot) {
    for (float slope : {30.0f, 60.0f}) {
        NavMesh nav = NavMesh::build(rampToPlatform(slope, 3.0f));
        vec3 q;
        ASSERT_TRUE(nav.nearestPoint({9, 0, 3}, 0.5f, 0.3f, false, &q)) << "slope " << slope;
        EXPECT_EQ(nav.isReachable({9, 0, 3}, 0.5f, 0.3f), slope < 45.0f) << "slope " << slope;
        // Half way up the ramp.
        float run = 3.0f / std::tan(glm::radians(slope));
        vec3 mid(4 - run / 2, 0, 1.5f);
        EXPECT_EQ(nav.nearestPoint(mid, 0.3f, 0.3f, false, &q), slope < 45.0f) << "slope " << slope;
    }
}

TEST(NavMesh, SeaIsNotWalkable) {
    // An island 1 m high on a sea-level plane; with World::hasSea the plane is water.
    World world;
    Mesh m;
    FlatScene s = plane(30.0f, 0.0f);
    addBox(s, {-10, -10, 0}, {10, 10, 1});
    m.positions = s.positions;
    m.normals = s.normals;
    m.indices = s.indices;
    world.meshes.push_back(m);
    world.materials.push_back({});
    world.instances.push_back({0, mat4(1.0f)});
    world.hasSea = true;
    world.seaLevel = 0.0f;
    NavMesh nav = NavMesh::build(world);
    EXPECT_TRUE(nav.isReachable({0, 0, 1}));
    EXPECT_FALSE(nav.nearestPoint({20, 20, 0}, 1.0f, 1.0f, false, nullptr));
    EXPECT_GT(nav.walkableArea(), 300.0f);
    EXPECT_LT(nav.walkableArea(), 400.0f);
    world.hasSea = false;
    NavMesh dry = NavMesh::build(world);
    EXPECT_TRUE(dry.isReachable({20, 20, 0}));
}

TEST(NavMesh, EmptySceneHasNoPolygons) {
    NavMesh nav = NavMesh::build(FlatScene{});
    EXPECT_TRUE(nav.polygons().empty());
    EXPECT_EQ(nav.walkableArea(), 0.0f);
    EXPECT_FALSE(nav.isReachable({0, 0, 0}));
    EXPECT_FALSE(nav.nearestPoint({0, 0, 0}, 10.0f, 10.0f, false, nullptr));
}

TEST(NavMesh, NonsenseAgentIsAnError) {
    FlatScene s = plane();
    NavAgent a;
    a.cellSize = 0.0f;
    EXPECT_THROW(NavMesh::build(s, a), Error);
    a = {};
    a.slopeDeg = 95.0f;
    EXPECT_THROW(NavMesh::build(s, a), Error);
    a = {};
    a.height = -1.0f;
    EXPECT_THROW(NavMesh::build(s, a), Error);
}

TEST(NavMesh, TownHasAMainRegionAndClosedCourtyardsAreUnreachable) {
    Town town = generateTownWithInfo({1, 200.0f});
    NavMesh nav = NavMesh::build(town.world);
    const float open = town.info.openGroundArea;
    // The streets, quay and plazas are one region; the agent keeps its radius from every wall
    // and kerb, so it is a good part of the open ground but not all of it.
    EXPECT_GT(nav.reachableArea(), 0.5f * open);
    EXPECT_LT(nav.reachableArea(), open);
    EXPECT_GT(nav.walkableArea() - nav.reachableArea(), 0.0f) << "roofs, courtyards";
    EXPECT_TRUE(nav.isReachable({0.0f, town.info.shoreY + 2.0f, town.info.quayHeight}, 1.0f, 1.0f))
        << "the quay promenade";
    ASSERT_FALSE(town.info.closedCourtyards.empty());
    int walkableCourtyards = 0;
    for (const Aabb& c : town.info.closedCourtyards) {
        // Nothing anywhere in the courtyard's ground is reachable.
        const vec3 centre(c.center().x, c.center().y, c.min.z + 1.0f);
        const float half = 0.5f * std::min(c.extent().x, c.extent().y) - 0.1f;
        EXPECT_FALSE(nav.nearestPoint(centre, half, 1.5f, true, nullptr))
            << "courtyard at " << centre.x << ", " << centre.y;
        walkableCourtyards += nav.nearestPoint(centre, half, 1.5f, false, nullptr);
    }
    EXPECT_GT(walkableCourtyards, 0) << "courtyards are walkable ground of their own";
    // No roof is connected to the streets.
    for (const Aabb& b : town.info.buildings) {
        const vec3 top(b.center().x, b.center().y, b.max.z);
        EXPECT_FALSE(nav.isReachable(top, 0.5f, 0.5f)) << "roof at " << top.x << ", " << top.y;
    }
}

// An atrium-like scene whose walkable roof is larger than its floor: a 36 m square building on a
// 44 m square of ground. The old rule (the single largest region) put every probe on the roof.
FlatScene roofLargerThanGround() {
    FlatScene s = plane(22.0f);
    addBox(s, {-18, -18, -0.5f}, {18, 18, 6});
    return s;
}

TEST(NavMesh, DefaultKeepsTheLowestLargeLevelNotTheLargestRegion) {
    NavMesh nav = NavMesh::build(roofLargerThanGround());
    const std::vector<NavRegion>& regions = nav.regions();
    ASSERT_GE(regions.size(), 2u);
    // Region 0 (the largest) is the roof; the ground ring is smaller but large enough.
    EXPECT_GT(regions[0].minZ, 5.0f);
    EXPECT_FALSE(regions[0].kept) << regions[0].why;
    EXPECT_TRUE(regions[0].large);
    EXPECT_TRUE(nav.isReachable({20, 0, 0}));
    EXPECT_TRUE(nav.isReachable({-20, -20, 0}));
    EXPECT_FALSE(nav.isReachable({0, 0, 6}, 0.5f, 0.5f));
    float ground = 0.0f;
    for (const NavRegion& r : regions)
        if (r.maxZ < 1.0f) ground += r.area;
    EXPECT_GT(ground, 0.2f * regions[0].area);
    EXPECT_FLOAT_EQ(nav.reachableArea(), ground);
}

TEST(NavMesh, SeedsChooseTheRegions) {
    ReachRule rule;
    rule.seeds = {{vec3(0, 0, 6), "the roof seed"}};
    NavMesh roofOnly = NavMesh::build(roofLargerThanGround(), NavAgent{}, rule);
    EXPECT_TRUE(roofOnly.isReachable({0, 0, 6}, 0.5f, 0.5f));
    EXPECT_FALSE(roofOnly.isReachable({20, 0, 0}));
    EXPECT_NE(roofOnly.regions()[0].why.find("the roof seed"), std::string::npos);
    // Two seeds: both levels.
    rule.seeds.push_back({vec3(20, 0, 0.2f), "the ground seed"});
    roofOnly.chooseRegions(rule);
    EXPECT_TRUE(roofOnly.isReachable({0, 0, 6}, 0.5f, 0.5f));
    EXPECT_TRUE(roofOnly.isReachable({20, 0, 0}));
    EXPECT_NEAR(roofOnly.reachableArea(), roofOnly.walkableArea(), 1e-3f * roofOnly.walkableArea());
    // A seed in mid-air, or off the world, is an error that names it.
    rule.seeds = {{vec3(0, 0, 12), "--walk-from 0,0,12"}};
    try {
        roofOnly.chooseRegions(rule);
        ADD_FAILURE() << "a seed 6 m above the roof was accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("--walk-from 0,0,12"), std::string::npos) << e.what();
    }
    rule.seeds = {{vec3(100, 0, 0), "far"}};
    EXPECT_THROW(NavMesh::build(roofLargerThanGround(), NavAgent{}, rule), Error);
    EXPECT_THROW(NavMesh::build(FlatScene{}, NavAgent{}, rule), Error);
}

TEST(NavMesh, WorldSpawnPointsAreTheSeeds) {
    World world;
    Mesh m;
    FlatScene s = roofLargerThanGround();
    m.positions = s.positions;
    m.normals = s.normals;
    m.indices = s.indices;
    world.meshes.push_back(m);
    world.materials.push_back({});
    world.instances.push_back({0, mat4(1.0f)});
    world.spawns.push_back({"meridian_spawn_roof", vec3(0, 0, 6)});
    NavMesh nav = NavMesh::build(world);
    EXPECT_TRUE(nav.isReachable({0, 0, 6}, 0.5f, 0.5f));
    EXPECT_FALSE(nav.isReachable({20, 0, 0}));
    // Seeds given explicitly replace the spawn points; useWorldSpawns = false ignores them.
    ReachRule rule;
    rule.seeds = {{vec3(20, 0, 0), "ground"}};
    EXPECT_TRUE(NavMesh::build(world, NavAgent{}, rule).isReachable({20, 0, 0}));
    rule = {};
    rule.useWorldSpawns = false;
    EXPECT_FALSE(NavMesh::build(world, NavAgent{}, rule).isReachable({0, 0, 6}, 0.5f, 0.5f));
}

// The town keeps its result: the default rule keeps exactly the region the old rule kept (the
// largest), so its probe counts do not change.
TEST(NavMesh, TownDefaultKeepsOnlyItsMainRegion) {
    for (uint32_t seed : {1u, 2u, 3u}) {
        Town town = generateTownWithInfo({seed, 200.0f});
        NavMesh nav = NavMesh::build(town.world);
        ASSERT_FALSE(nav.regions().empty());
        EXPECT_TRUE(nav.regions()[0].kept) << "seed " << seed;
        for (size_t i = 1; i < nav.regions().size(); ++i)
            EXPECT_FALSE(nav.regions()[i].kept)
                << "seed " << seed << " region " << i << ": " << nav.regions()[i].area << " m², z "
                << nav.regions()[i].minZ << " to " << nav.regions()[i].maxZ << ", "
                << nav.regions()[i].why;
        for (const NavPolygon& p : nav.polygons()) ASSERT_EQ(p.reachable, p.component == 0);
    }
}

TEST(NavMesh, InspectWritesStatsAndATopdownPicture) {
    auto dir = test::testOutDir("inspect_town");
    auto stats = dir / "stats.json";
    auto png = dir / "topdown.png";
    auto r = test::runMeridian(fmt::format("inspect --scene town --size 100 --seed 3 --stats {} "
                                           "--topdown {} --resolution 0.5",
                                           stats.string(), png.string()));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("reachable area:"), std::string::npos) << r.output;
    auto j = nlohmann::json::parse(readTextFile(stats));
    EXPECT_GT(j.at("triangles").get<int>(), 1000);
    EXPECT_GT(j.at("navmesh_polygons").get<int>(), 10);
    const float walkable = j.at("walkable_area_m2").get<float>();
    const float reachable = j.at("reachable_area_m2").get<float>();
    EXPECT_GT(reachable, 0.0f);
    EXPECT_GE(walkable, reachable);
    EXPECT_NEAR(j.at("unreachable_area_m2").get<float>(), walkable - reachable, 1.0f);
    EXPECT_TRUE(j.at("has_sea").get<bool>());
    const auto& mn = j.at("bounds").at("min");
    const auto& mx = j.at("bounds").at("max");
    Image8 img = readPng(png);
    // One texel per 0.5 m over the bounds.
    EXPECT_EQ(img.width,
              uint32_t(std::ceil((mx[0].get<float>() - mn[0].get<float>()) / 0.5f - 1e-4f)));
    EXPECT_EQ(img.height,
              uint32_t(std::ceil((mx[1].get<float>() - mn[1].get<float>()) / 0.5f - 1e-4f)));
    // The picture shows green (reachable), red (unreachable) and blue (sea) pixels.
    int green = 0, red = 0, blue = 0;
    for (uint32_t y = 0; y < img.height; ++y)
        for (uint32_t x = 0; x < img.width; ++x) {
            const uint8_t* p = img.pixel(x, y);
            green += p[1] > p[0] + 40 && p[1] > p[2] + 40;
            red += p[0] > p[1] + 40 && p[0] > p[2] + 40;
            blue += p[2] > p[0] + 60 && p[2] > p[1] + 40;
        }
    EXPECT_GT(green, 100);
    EXPECT_GT(red, 100);
    EXPECT_GT(blue, 100);
    // The regions and which were kept, printed and in the JSON.
    EXPECT_NE(r.output.find("region   0:"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("kept"), std::string::npos) << r.output;
    const auto& regions = j.at("regions");
    ASSERT_EQ(regions.size(), j.at("navmesh_components").get<size_t>());
    float kept = 0.0f;
    for (const auto& reg : regions)
        if (reg.at("kept").get<bool>()) kept += reg.at("area_m2").get<float>();
    EXPECT_NEAR(kept, reachable, 1.0f);
}

TEST(NavMesh, InspectRejectsNonsense) {
    auto r = test::runMeridian("inspect --scene town --resolution 0");
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_NE(r.output.find("--resolution"), std::string::npos) << r.output;
    r = test::runMeridian("inspect --scene town --size -5");
    EXPECT_EQ(r.exitCode, 2) << r.output;
    auto dir = test::testOutDir("inspect_missing");
    r = test::runMeridian(fmt::format("inspect --scene {} --stats {}",
                                      (dir / "missing.glb").string(), (dir / "s.json").string()));
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_NE(r.output.find("missing.glb"), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "s.json"));
    // Seeds that are not X,Y,Z, or lie outside the world: usage errors, nothing written.
    for (const char* seed : {"1,2", "a,b,c", "1e6,0,0"}) {
        r = test::runMeridian(
            fmt::format("inspect --scene town --size 60 --walk-from {} --stats {}", seed,
                        (dir / "s.json").string()));
        EXPECT_EQ(r.exitCode, 2) << seed << ": " << r.output;
        EXPECT_NE(r.output.find("--walk-from"), std::string::npos) << r.output;
        EXPECT_FALSE(std::filesystem::exists(dir / "s.json"));
    }
}

} // namespace
} // namespace meridian
