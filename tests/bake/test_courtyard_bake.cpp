// Navmesh placement on the two-level test courtyard (tests/data/courtyard/courtyard.glb, made by
// scripts/make-test-courtyard.sh from scene/courtyard.cpp): probes per level, none on a roof, and
// none left inside geometry. Expected counts come from the generator's floor rectangles.
#include "scene/courtyard.h"
#include "scene/scene.h"
#include "support/cli.h"
#include "worlds.h"

#include <gtest/gtest.h>

#include <string>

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

// Height layers (docs/baker.md, "Height layers"): with K = 2 the columns under the gallery and
// the bridge hold a second probe on the ground below; layer 0 is the one-layer placement.
TEST(CourtyardBake, HeightLayersPutAProbeUnderTheGalleryAndTheBridge) {
    const CourtyardInfo info = generateCourtyard().info;
    TestScene ts;
    ts.world = loadGltf(meridian::test::testDataDir() / "courtyard" / "courtyard.glb");
    ts.light = glm::normalize(vec3(0.3f, -0.4f, 0.85f));
    ts.build(false);
    ts.navmesh = std::make_unique<NavMesh>(NavMesh::build(ts.world));
    BakeSettings s;
    s.faceResolution = 4;
    s.times = {12.0f};
    s.captureDistance = 16.0f;
    s.sectorProbes = 8;
    s.layers = 2;
    BakeRunOptions run;
    run.quiet = true;
    run.keepFloat = true; // layer 0's probes
    const BakeResult r = bakeWorld(ts.scene(), s, run);
    const Bake& b = r.bake;

    // Layer 0 is the one-layer placement: every gallery and bridge column has its upper probe.
    auto inFloor = [](const CourtyardFloor& f, vec3 p) {
        return p.x > f.min.x && p.x < f.max.x && p.y > f.min.y && p.y < f.max.y &&
               std::abs(p.z - probeZ(f)) < 0.3f;
    };
    int gallery0 = 0, bridge0 = 0;
    for (const ProbeFloat& p : r.irradiance) {
        gallery0 += inFloor(info.gallery, p.position);
        bridge0 += inFloor(info.bridge, p.position);
    }
    EXPECT_EQ(gallery0, columnsIn(info.gallery.min, info.gallery.max));
    EXPECT_EQ(bridge0, columnsIn(info.bridge.min, info.bridge.max));

    // Layer 1: per level, and in the same column as an upper probe.
    const uint32_t n = s.sectorProbes;
    int arcade1 = 0, street1 = 0, other1 = 0, sameColumn = 0, inSolid = 0;
    for (const Sector& sec : b.sectors) {
        ASSERT_LE(sec.layers.size(), 1u);
        for (const Sector& layer : sec.layers)
            for (uint32_t p = 0; p < n * n; ++p) {
                const ProbeInfo& lo = layer.probes[p];
                if (lo.state == ProbeState::Empty) continue;
                EXPECT_EQ(lo.state, ProbeState::Baked);
                const ivec2 col = sec.index * int(n) + ivec2(int(p % n), int(p / n));
                const vec3 pos = columnPosition(b, col, lo.z);
                const vec3 up = columnPosition(b, col, sec.probes[p].z);
                EXPECT_NE(sec.probes[p].state, ProbeState::Empty);
                EXPECT_GE(up.z - pos.z, 2.0f) << "layers stand on different levels";
                const bool arcade = inFloor(info.arcade, pos), street = inFloor(info.street, pos);
                arcade1 += arcade;
                street1 += street;
                other1 += !arcade && !street;
                sameColumn += arcade && inFloor(info.gallery, up);
                for (const Aabb& box : info.solids) inSolid += inside(box, pos, 0.02f);
                EXPECT_LT(pos.z, info.gallery.ceiling) << "no layer probe on a roof";
            }
    }
    // Every arcade column but those of the gallery's pillars (their probes are inside geometry
    // and left out), every street column under the bridge.
    EXPECT_GE(arcade1, columnsIn(info.arcade.min, info.arcade.max) - 7);
    EXPECT_LE(arcade1, columnsIn(info.arcade.min, info.arcade.max));
    EXPECT_EQ(street1, columnsIn(info.street.min, info.street.max));
    EXPECT_EQ(other1, 0) << "a second probe only under the gallery and the bridge";
    EXPECT_EQ(sameColumn, arcade1) << "each arcade probe has the gallery's above it";
    EXPECT_EQ(inSolid, 0) << "no layer probe inside geometry";
    EXPECT_EQ(r.stats.layerProbes, uint64_t(arcade1 + street1));
    // bake --update over the arcade and the gallery, same world: the very same file.
    Bake same = b;
    updateBake(same, ts.scene(), Region{info.arcade.min - vec2(1.0f), info.arcade.max + vec2(1.0f)},
               run);
    EXPECT_EQ(serializeBake(same), serializeBake(b));
    RecordProperty("layer_probes", std::to_string(r.stats.layerProbes));
    RecordProperty("layer_collided", std::to_string(r.stats.layerCollided));
}

} // namespace
} // namespace meridian::bake::test
