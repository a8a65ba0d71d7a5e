// Navmesh placement on the two-level test courtyard (tests/data/courtyard/courtyard.glb, made by
// scripts/make-test-courtyard.sh from scene/courtyard.cpp): probes per level, none on a roof, and
// none left inside geometry. Expected counts come from the generator's floor rectangles.
#include "scene/courtyard.h"
#include "scene/scene.h"
#include "support/cli.h"
#include "worlds.h"

#include <gtest/gtest.h>

namespace meridian::bake::test {

using scene::CourtyardFloor;
using scene::CourtyardInfo;
using scene::generateCourtyard;
using scene::loadGltf;
using scene::NavMesh;

namespace {

// Probe columns of a 2 m grid from the origin whose centre lies in [lo, hi] (the courtyard's
// bounds start at x = y = 0, so column centres are at odd metres).
int columnsIn(vec2 lo, vec2 hi) {
    int n = 0;
    for (int gy = 0; gy < 22; ++gy)
        for (int gx = 0; gx < 30; ++gx) {
            const vec2 c(2.0f * float(gx) + 1.0f, 2.0f * float(gy) + 1.0f);
            n += c.x > lo.x && c.x < hi.x && c.y > lo.y && c.y < hi.y;
        }
    return n;
}

bool inside(const Aabb& b, vec3 p, float margin) {
    return p.x > b.min.x + margin && p.x < b.max.x - margin && p.y > b.min.y + margin &&
           p.y < b.max.y - margin && p.z > b.min.z + margin && p.z < b.max.z - margin;
}

// Where a probe over a floor stands: 1.5 m up, or half the headroom under a low ceiling.
float probeZ(const CourtyardFloor& f) {
    return f.z + std::min(1.5f, 0.5f * (f.ceiling - f.z));
}

TEST(CourtyardBake, ProbesPerLevelNoneOnARoofNoneInsideGeometry) {
    const CourtyardInfo info = generateCourtyard().info;
    TestScene ts;
    ts.world = loadGltf(meridian::test::testDataDir() / "courtyard" / "courtyard.glb");
    ts.light = glm::normalize(vec3(0.3f, -0.4f, 0.85f));
    ts.build(false);
    ts.navmesh = std::make_unique<NavMesh>(NavMesh::build(ts.world)); // seeded by the spawn node
    BakeSettings s;
    s.faceResolution = 8;
    s.times = {12.0f};
    s.captureDistance = 16.0f;
    s.sectorProbes = 8;
    BakeRunOptions run;
    run.quiet = true;
    run.keepFloat = true;
    const BakeResult r = bakeWorld(ts.scene(), s, run);
    ASSERT_FALSE(r.irradiance.empty());

    auto count = [&](const CourtyardFloor& f) {
        int n = 0;
        for (const ProbeFloat& p : r.irradiance) {
            const vec2 c = vec2(p.position);
            n += c.x > f.min.x && c.x < f.max.x && c.y > f.min.y && c.y < f.max.y &&
                 std::abs(p.position.z - probeZ(f)) < 0.3f;
        }
        return n;
    };
    // One probe per column (no height layers yet): where a gallery or a bridge covers the ground,
    // the upper level takes the column; every column of each walkable rectangle has its probe.
    EXPECT_EQ(count(info.gallery), columnsIn(info.gallery.min, info.gallery.max));
    EXPECT_EQ(count(info.bridge), columnsIn(info.bridge.min, info.bridge.max));
    EXPECT_EQ(count(info.terrace), columnsIn(info.terrace.min, info.terrace.max));
    EXPECT_EQ(count(info.room), columnsIn(info.room.min, info.room.max)) << "inside the room";
    EXPECT_EQ(count(info.arcade), 0) << "the gallery above takes these columns";
    EXPECT_EQ(count(info.street), 0) << "the bridge above takes these columns";
    // The court: every column more than 1 m from a solid's footprint and from the world's edge
    // has a ground probe, and no ground probe stands over a solid's footprint.
    int courtExpected = 0, courtOverSolid = 0;
    for (int gy = 0; gy < 14; ++gy)
        for (int gx = 0; gx < 22; ++gx) {
            const vec2 c(2.0f * float(gx) + 1.0f, 2.0f * float(gy) + 1.0f);
            bool clear = c.x > 1.0f && c.y > 1.0f && c.x < info.court.max.x - 1.0f &&
                         c.y < info.court.max.y - 1.0f;
            std::vector<Aabb> near = info.solids;
            near.push_back(info.rampFootprint);
            for (const Aabb& b : near)
                if (c.x > b.min.x - 1.0f && c.x < b.max.x + 1.0f && c.y > b.min.y - 1.0f &&
                    c.y < b.max.y + 1.0f)
                    clear = false;
            courtExpected += clear;
        }
    int courtGround = 0;
    for (const ProbeFloat& p : r.irradiance) {
        const vec2 c = vec2(p.position);
        if (!(c.x < info.court.max.x && c.y < info.court.max.y)) continue;
        if (std::abs(p.position.z - 1.5f) > 0.3f) continue;
        const bool inRoom = c.x > info.room.min.x && c.x < info.room.max.x &&
                            c.y > info.room.min.y && c.y < info.room.max.y;
        if (!inRoom) ++courtGround;
        std::vector<Aabb> under = info.solids;
        under.push_back(info.rampFootprint);
        for (const Aabb& b : under)
            if (c.x > b.min.x && c.x < b.max.x && c.y > b.min.y && c.y < b.max.y && !inRoom)
                ++courtOverSolid;
    }
    EXPECT_GE(courtGround, courtExpected);
    EXPECT_LE(courtGround, columnsIn(info.court.min, info.court.max));
    EXPECT_EQ(courtOverSolid, 0);

    // No probe on a roof: nothing above the gallery's ceiling, nothing over the room's roof.
    int inSolid = 0;
    for (const ProbeFloat& p : r.irradiance) {
        EXPECT_LT(p.position.z, info.gallery.ceiling) << p.position.x << ", " << p.position.y;
        const vec2 c = vec2(p.position);
        if (c.x > info.roomRoof.min.x && c.x < info.roomRoof.max.x && c.y > info.roomRoof.min.y &&
            c.y < info.roomRoof.max.y) {
            EXPECT_LT(p.position.z, info.room.ceiling) << "on the room's roof";
        }
        // A probe inside a solid (the pillars stand on probe columns) must not keep its own data.
        bool in = false;
        for (const Aabb& b : info.solids) in = in || inside(b, p.position, 0.02f);
        if (in) {
            ++inSolid;
            EXPECT_NE(p.state, ProbeState::Baked) << "probe inside geometry at " << p.position.x
                                                  << ", " << p.position.y << ", " << p.position.z;
        }
    }
    EXPECT_GE(inSolid, 7) << "the seven gallery pillars each hold a placed probe";
    EXPECT_EQ(r.stats.collided, r.stats.replaced + r.stats.unresolved);
    EXPECT_GE(r.stats.collided, uint64_t(inSolid));
}

} // namespace
} // namespace meridian::bake::test
