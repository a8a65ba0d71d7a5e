// The procedural harbour town: determinism, structure (overhangs, closed courtyards, closed
// building shells, sea, hill, lights, colours) and mesh validity.
#include "core/error.h"
#include "scene/navmesh.h"
#include "scene/raytrace.h"
#include "scene/scene.h"
#include "scene/town.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

namespace meridian {

using scene::generateTown;
using scene::generateTownWithInfo;
using scene::hashWorld;
using scene::loadScene;
using scene::NavMesh;
using scene::RayHit;
using scene::RayScene;
using scene::Town;
using scene::TownInfo;

namespace {

// One shared 200 m town (seed 1) with its ray scene: building it once keeps the suite quick.
struct TownFixture {
    Town town = generateTownWithInfo({1, 200.0f});
    FlatScene flat = flatten(town.world);
    RayScene rays{flat};
};

const TownFixture& fixture() {
    static const TownFixture f;
    return f;
}

bool insideXY(const Aabb& b, vec3 p, float margin = 0.0f) {
    return p.x > b.min.x - margin && p.x < b.max.x + margin && p.y > b.min.y - margin &&
           p.y < b.max.y + margin;
}

bool materialUsed(const World& world, const std::string& prefix, std::set<uint32_t>* used) {
    bool any = false;
    for (const Mesh& m : world.meshes) {
        if (m.indices.empty()) continue;
        if (world.materials[m.material].name.rfind(prefix, 0) == 0) {
            any = true;
            if (used) used->insert(m.material);
        }
    }
    return any;
}

TEST(Town, SameParametersGiveTheSameBytes) {
    const World a = generateTown({1, 200.0f});
    const World b = generateTown({1, 200.0f});
    ASSERT_EQ(a.meshes.size(), b.meshes.size());
    for (size_t i = 0; i < a.meshes.size(); ++i) {
        EXPECT_EQ(a.meshes[i].positions, b.meshes[i].positions);
        EXPECT_EQ(a.meshes[i].indices, b.meshes[i].indices);
        EXPECT_EQ(a.meshes[i].normals, b.meshes[i].normals);
    }
    EXPECT_EQ(a.lights.size(), b.lights.size());
    EXPECT_EQ(a.identity.contentHash, b.identity.contentHash);
    EXPECT_EQ(a.identity.contentHash, hashWorld(a));
    EXPECT_EQ(a.identity.kind, "town");
    EXPECT_EQ(a.identity.seed, 1u);
    EXPECT_EQ(a.identity.size, 200.0f);
}

TEST(Town, GoldenHashOfTheDefaultTown) {
    // The default world of every command. This value changes only when the generator (or the
    // hash) is changed on purpose; a difference on another machine means the output is not
    // portable (a libm call or FMA contraction crept into the geometry).
    EXPECT_EQ(fixture().town.world.identity.contentHash, 0xd53316d8dd27d67full)
        << std::hex << fixture().town.world.identity.contentHash;
}

TEST(Town, SeedsAndSizesDiffer) {
    const uint64_t h1 = generateTown({1, 200.0f}).identity.contentHash;
    const uint64_t h2 = generateTown({2, 200.0f}).identity.contentHash;
    const uint64_t h3 = generateTown({1, 240.0f}).identity.contentHash;
    EXPECT_NE(h1, h2);
    EXPECT_NE(h1, h3);
    EXPECT_NE(h2, h3);
}

TEST(Town, HashCoversLightsAndMaterialsButNotNames) {
    World w = generateTown({3, 80.0f});
    const uint64_t h = hashWorld(w);
    World renamed = w;
    renamed.materials[0].name = "something else";
    renamed.meshes[0].name = "another";
    EXPECT_EQ(hashWorld(renamed), h);
    World light = w;
    ASSERT_FALSE(light.lights.empty());
    light.lights[0].intensity += 1.0f;
    EXPECT_NE(hashWorld(light), h);
    World mat = w;
    mat.materials[0].roughness = 0.5f;
    EXPECT_NE(hashWorld(mat), h);
    World geo = w;
    geo.meshes[0].positions[0].z += 0.001f;
    EXPECT_NE(hashWorld(geo), h);
}

TEST(Town, MeshesAreValid) {
    const World& w = fixture().town.world;
    std::set<uint32_t> materials;
    for (const Mesh& m : w.meshes) {
        EXPECT_TRUE(materials.insert(m.material).second) << "one mesh per material";
        ASSERT_LT(m.material, w.materials.size());
        ASSERT_EQ(m.normals.size(), m.positions.size());
        ASSERT_EQ(m.tangents.size(), m.positions.size());
        ASSERT_EQ(m.uvs.size(), m.positions.size());
        ASSERT_EQ(m.indices.size() % 3, 0u);
        for (size_t i = 0; i < m.positions.size(); ++i) {
            const vec3 p = m.positions[i], n = m.normals[i];
            const vec4 t = m.tangents[i];
            ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
            ASSERT_TRUE(std::isfinite(m.uvs[i].x) && std::isfinite(m.uvs[i].y));
            ASSERT_NEAR(glm::length(n), 1.0f, 1e-4f);
            ASSERT_NEAR(glm::length(vec3(t)), 1.0f, 1e-4f);
            ASSERT_LT(std::fabs(glm::dot(vec3(t), n)), 1e-3f);
            ASSERT_TRUE(t.w == 1.0f || t.w == -1.0f);
        }
        for (size_t k = 0; k < m.indices.size(); k += 3) {
            const uint32_t a = m.indices[k], b = m.indices[k + 1], c = m.indices[k + 2];
            ASSERT_LT(std::max({a, b, c}), m.positions.size());
            const vec3 cr =
                glm::cross(m.positions[b] - m.positions[a], m.positions[c] - m.positions[a]);
            const float len = glm::length(cr);
            ASSERT_GT(len, 1e-7f) << "degenerate triangle in " << m.name;
            // Counter-clockwise winding agrees with the stored (flat) normals.
            for (uint32_t v : {a, b, c})
                ASSERT_GT(glm::dot(cr / len, m.normals[v]), 0.999f) << m.name;
        }
    }
    ASSERT_EQ(w.instances.size(), w.meshes.size());
    for (const Instance& inst : w.instances) EXPECT_EQ(inst.transform, mat4(1.0f));
    EXPECT_GT(w.triangleCount(), 20000u);
}

TEST(Town, HasStrongVariedWallColours) {
    const World& w = fixture().town.world;
    std::set<uint32_t> walls;
    ASSERT_TRUE(materialUsed(w, "plaster_", &walls));
    std::set<std::tuple<float, float, float>> colours;
    for (uint32_t m : walls) {
        const vec4 c = w.materials[m].baseColor;
        const float albedo = std::max({c.x, c.y, c.z});
        EXPECT_GE(albedo, 0.3f) << w.materials[m].name;
        EXPECT_LE(albedo, 0.8f) << w.materials[m].name;
        EXPECT_NEAR(w.materials[m].roughness, 0.9f, 0.05f);
        colours.insert({c.x, c.y, c.z});
    }
    EXPECT_GE(colours.size(), 5u);
    // Pitched tile roofs and flat roofs, cloth awnings, water.
    EXPECT_TRUE(materialUsed(w, "roof_tiles", nullptr));
    EXPECT_TRUE(materialUsed(w, "flat_roof", nullptr));
    std::set<uint32_t> cloth;
    materialUsed(w, "cloth_", &cloth);
    EXPECT_GE(cloth.size(), 3u);
    EXPECT_TRUE(materialUsed(w, "palm_trunk", nullptr));
    EXPECT_TRUE(materialUsed(w, "crate_wood", nullptr));
}

TEST(Town, OverhangsCoverOpenGround) {
    const TownFixture& f = fixture();
    const TownInfo& info = f.town.info;
    ASSERT_GE(info.overhangs.size(), 20u);
    int checked = 0;
    for (const Aabb& o : info.overhangs) {
        const vec3 p(0.5f * (o.min.x + o.max.x), 0.5f * (o.min.y + o.max.y), o.min.z + 0.3f);
        for (const Aabb& b : info.buildings)
            ASSERT_FALSE(insideXY(b, p)) << "overhang over a building";
        // Standing on the ground ...
        const RayHit down = f.rays.intersect(p, vec3(0, 0, -1));
        ASSERT_TRUE(down.hit());
        EXPECT_LT(down.t, 0.45f);
        // ... with a roof or a balcony above, seen from below (a front face).
        const RayHit up = f.rays.intersect(p, vec3(0, 0, 1));
        ASSERT_TRUE(up.hit());
        EXPECT_GT(up.t, 1.5f);
        EXPECT_LT(up.t, o.max.z - p.z + 0.05f);
        EXPECT_LT(up.geometricNormal.z, 0.0f);
        ++checked;
    }
    EXPECT_GT(checked, 0);
    // A downward ray from the sky over an overhang stops well above the ground below it.
    const Aabb& o = info.overhangs.front();
    const vec3 top(0.5f * (o.min.x + o.max.x), 0.5f * (o.min.y + o.max.y), 200.0f);
    const RayHit first = f.rays.intersect(top, vec3(0, 0, -1));
    ASSERT_TRUE(first.hit());
    EXPECT_GT(200.0f - first.t, o.min.z + 2.0f);
}

TEST(Town, ClosedCourtyardsAreWalledAllRound) {
    const TownFixture& f = fixture();
    const TownInfo& info = f.town.info;
    ASSERT_GE(info.closedCourtyards.size(), 2u);
    for (const Aabb& c : info.closedCourtyards) {
        const vec3 centre(0.5f * (c.min.x + c.max.x), 0.5f * (c.min.y + c.max.y), 0.0f);
        const float g = info.groundHeight(centre.y);
        const vec3 p(centre.x, centre.y, g + 1.5f);
        const float reach = glm::length(vec2(c.max - c.min)) + 0.5f;
        for (int k = 0; k < 32; ++k) {
            // Directions at k * 11.25 degrees from rational points on the unit circle would need
            // trig; a square spiral of directions is enough to sweep every wall.
            const float a = float(k) / 32.0f;
            const vec2 d2 = a < 0.25f   ? vec2(1.0f, -1.0f + 8.0f * a)
                            : a < 0.5f  ? vec2(1.0f - 8.0f * (a - 0.25f), 1.0f)
                            : a < 0.75f ? vec2(-1.0f, 1.0f - 8.0f * (a - 0.5f))
                                        : vec2(-1.0f + 8.0f * (a - 0.75f), -1.0f);
            const vec3 d = glm::normalize(vec3(d2, 0.0f));
            const RayHit h = f.rays.intersect(p, d);
            ASSERT_TRUE(h.hit()) << "a ray escapes the closed courtyard";
            EXPECT_LT(h.t, reach);
            EXPECT_LT(glm::dot(h.geometricNormal, d), 0.0f) << "hit from inside a wall";
        }
        // Open to the sky.
        EXPECT_FALSE(f.rays.intersect(p, vec3(0, 0, 1)).hit());
        EXPECT_LT(c.min.z + 4.0f, c.max.z);
    }
}

TEST(Town, ClosedCourtyardsAreNotReachable) {
    const TownFixture& f = fixture();
    // From the world, as the baker builds it: the sea is not walkable (World::hasSea). Built from
    // the flat triangles alone the sea surface would be a large walkable region below the quay,
    // and the default rule (docs/navmesh.md, "Reachability") would keep it instead of the streets.
    const NavMesh nav = NavMesh::build(f.town.world);
    ASSERT_GT(nav.reachableArea(), 5000.0f);
    // The quay is reachable, the closed courtyards are not.
    const TownInfo& info = f.town.info;
    EXPECT_TRUE(
        nav.isReachable(vec3(0.0f, 0.5f * (info.shoreY + info.quayNorthY), info.quayHeight)));
    for (const Aabb& c : info.closedCourtyards) {
        const vec3 p(0.5f * (c.min.x + c.max.x), 0.5f * (c.min.y + c.max.y),
                     info.groundHeight(0.5f * (c.min.y + c.max.y)));
        EXPECT_FALSE(nav.isReachable(p));
    }
}

TEST(Town, BuildingsAreClosedShells) {
    const TownFixture& f = fixture();
    const TownInfo& info = f.town.info;
    ASSERT_GE(info.buildings.size(), 50u);
    for (size_t i = 0; i < info.buildings.size(); i += 5) {
        const Aabb& b = info.buildings[i];
        const vec3 p(0.5f * (b.min.x + b.max.x), 0.5f * (b.min.y + b.max.y), b.min.z + 2.0f);
        // Ceiling above and floor below are seen from behind: the probe is inside geometry.
        for (const vec3 d : {vec3(0, 0, 1), vec3(0, 0, -1)}) {
            const RayHit h = f.rays.intersect(p, d);
            ASSERT_TRUE(h.hit());
            EXPECT_GT(glm::dot(h.geometricNormal, d), 0.0f);
        }
        for (const vec3 d : {vec3(1, 0, 0), vec3(-1, 0, 0), vec3(0, 1, 0), vec3(0, -1, 0)}) {
            const RayHit h = f.rays.intersect(p, d);
            ASSERT_TRUE(h.hit());
            EXPECT_LT(h.t, glm::length(b.max - b.min));
        }
    }
}

TEST(Town, SeaHillAndPiers) {
    const TownFixture& f = fixture();
    const World& w = f.town.world;
    const TownInfo& info = f.town.info;
    EXPECT_TRUE(w.hasSea);
    EXPECT_EQ(w.seaLevel, 0.0f);
    // The sea is south, a low-roughness surface at z = 0.
    const vec3 o(0.0f, -info.halfSize + 1.0f, 50.0f);
    const RayHit sea = f.rays.intersect(o, vec3(0, 0, -1));
    ASSERT_TRUE(sea.hit());
    EXPECT_NEAR(50.0f - sea.t, 0.0f, 1e-3f);
    EXPECT_LE(w.materials[f.rays.material(sea)].roughness, 0.1f);
    // Land is above the sea, rising inland; the edge street follows the hill.
    EXPECT_GT(info.quayHeight, 0.5f);
    EXPECT_GT(info.groundHeight(info.halfSize) - info.groundHeight(info.shoreY), 3.0f);
    for (float y : {info.quayNorthY + 10.0f, 0.0f, info.halfSize - 1.0f}) {
        const vec3 street(-info.halfSize + 2.0f, y, 100.0f);
        const RayHit h = f.rays.intersect(street, vec3(0, 0, -1));
        ASSERT_TRUE(h.hit());
        EXPECT_NEAR(100.0f - h.t, info.groundHeight(y), 0.02f);
    }
    ASSERT_FALSE(info.piers.empty());
    for (const Aabb& p : info.piers) {
        EXPECT_LT(p.min.y, info.shoreY - 5.0f);
        EXPECT_GT(p.max.z, 0.5f);
    }
    ASSERT_FALSE(info.plazas.empty());
    // Streets, quay, plazas and piers are a good share of the land.
    const float land = 2.0f * info.halfSize * (info.halfSize - info.shoreY);
    EXPECT_GT(info.openGroundArea, 0.4f * land);
}

TEST(Town, NightLightsAtLanternsWindowsAndPiers) {
    const TownFixture& f = fixture();
    const World& w = f.town.world;
    ASSERT_GE(w.lights.size(), 24u);
    ASSERT_LE(w.lights.size(), 150u);
    int spots = 0, points = 0;
    for (const Light& l : w.lights) {
        EXPECT_TRUE(l.nightOnly);
        EXPECT_GE(l.intensity, 50.0f);
        EXPECT_LE(l.intensity, 200.0f);
        EXPECT_GT(l.range, 5.0f);
        EXPECT_LE(l.range, 20.0f);
        EXPECT_GE(l.color.x, l.color.y);
        EXPECT_GE(l.color.y, l.color.z);
        (l.type == Light::Type::Spot ? spots : points)++;
        // The light is in open air above the ground, not inside its lantern.
        const RayHit down = f.rays.intersect(l.position, vec3(0, 0, -1));
        ASSERT_TRUE(down.hit());
        EXPECT_GT(down.t, 1.0f);
        EXPECT_LT(down.t, 20.0f);
        EXPECT_LT(glm::dot(down.geometricNormal, vec3(0, 0, -1)), 0.0f);
    }
    EXPECT_GT(spots, 0);
    EXPECT_GT(points, 0);
    // Lights on the piers.
    int onPiers = 0;
    for (const Light& l : w.lights)
        for (const Aabb& p : f.town.info.piers) onPiers += insideXY(p, l.position, 0.8f) ? 1 : 0;
    EXPECT_GE(onPiers, 2);
}

TEST(Town, LargeTownStaysBounded) {
    const size_t small = fixture().town.world.triangleCount();
    const Town big = generateTownWithInfo({1, 1000.0f});
    const size_t tris = big.world.triangleCount();
    EXPECT_GT(tris, 10 * small);
    EXPECT_LE(tris, 4000000u);
    EXPECT_GE(big.info.closedCourtyards.size(), 20u);
    EXPECT_GE(big.info.plazas.size(), 4u);
    const Aabb b = big.world.bounds();
    EXPECT_NEAR(b.max.x - b.min.x, 1000.0f, 1.0f);
    EXPECT_NEAR(b.max.y - b.min.y, 1000.0f, 1.0f);
}

TEST(Town, SmallTownsWork) {
    for (float size : {40.0f, 64.0f, 100.5f}) {
        const World w = generateTown({7, size});
        EXPECT_GT(w.triangleCount(), 500u) << size;
        EXPECT_EQ(w.identity.contentHash, hashWorld(w));
    }
}

TEST(Town, RejectsBadSizes) {
    EXPECT_THROW(generateTown({1, 10.0f}), Error);
    EXPECT_THROW(generateTown({1, 1e6f}), Error);
    EXPECT_THROW(generateTown({1, NAN}), Error);
}

TEST(LoadScene, TownAndBadNames) {
    const World w = loadScene({"town", 80.0f, 5});
    EXPECT_EQ(w.identity.kind, "town");
    EXPECT_EQ(w.identity.seed, 5u);
    EXPECT_EQ(w.identity.size, 80.0f);
    EXPECT_EQ(w.identity.contentHash, generateTown({5, 80.0f}).identity.contentHash);
    try {
        loadScene({"harbour.obj", 200.0f, 1});
        FAIL() << "expected an error";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), "harbour.obj: not 'town' and not a .gltf/.glb file");
    }
    EXPECT_THROW(loadScene({"/nonexistent/dir/world.glb", 200.0f, 1}), Error);
}

} // namespace
} // namespace meridian
