// The pipeline's behaviour: collided probes take a neighbour's data, the result does not depend
// on the thread count, and --update rebakes a region leaving every other sector byte-identical.
#include "worlds.h"

#include <gtest/gtest.h>

namespace meridian::bake::test {
namespace {

// A walkable yard with a pillar standing exactly on a probe column, a closed building and a
// colonnade roof: navmesh placement, collisions, shadows.
void buildCourt(TestScene& ts, bool extraBox = false) {
    World& w = ts.world;
    addGround(w, 24.0f, 0.0f, addMaterial(w, vec3(0.5f, 0.45f, 0.4f)));
    // Columns sit at odd coordinates (spacing 2 from the origin -24): the pillar (0.4 m wide, so
    // that the navmesh hole around it stays within the 1 m search of placement) encloses (3, 3).
    addBox(w, vec3(2.8f, 2.8f, -0.5f), vec3(3.2f, 3.2f, 3.0f), addMaterial(w, vec3(0.9f)));
    addBox(w, vec3(-16, -16, 0), vec3(-8, -6, 8), addMaterial(w, vec3(0.7f, 0.2f, 0.1f)));
    addBox(w, vec3(6, -12, 2.8f), vec3(14, -4, 3.2f), addMaterial(w, vec3(0.2f, 0.4f, 0.8f)));
    if (extraBox)
        addBox(w, vec3(-20, 12, -0.5f), vec3(-14, 18, 5), addMaterial(w, vec3(0.9f, 0.9f, 0.2f)));
    ts.light = glm::normalize(vec3(0.4f, -0.35f, 0.8f));
    ts.build(true);
}

BakeSettings courtSettings() {
    BakeSettings s;
    s.sectorProbes = 4;
    s.times = {6.0f, 12.0f, 18.0f};
    s.captureDistance = 20.0f;
    return s;
}

TEST(Pipeline, CollidedProbeTakesANeighboursData) {
    TestScene ts;
    buildCourt(ts);
    BakeRunOptions run;
    run.quiet = true;
    run.keepFloat = true;
    BakeResult r = bakeWorld(ts.scene(), courtSettings(), run);
    EXPECT_GT(r.stats.gridProbes, r.stats.navmeshProbes); // the roofs and the building are trimmed
    EXPECT_GE(r.stats.collided, 1u);
    EXPECT_EQ(r.stats.replaced + r.stats.unresolved, r.stats.collided);
    const ProbeFloat* pillar = nullptr;
    for (const ProbeFloat& p : r.irradiance)
        if (glm::length(vec2(p.position) - vec2(3, 3)) < 0.01f) pillar = &p;
    ASSERT_NE(pillar, nullptr) << "the pillar column kept no probe";
    EXPECT_LT(pillar->position.z, 3.0f); // it stands inside the pillar
    ASSERT_EQ(pillar->state, ProbeState::Replaced);
    // The stored link names a baked neighbour, and the data is that neighbour's, byte for byte.
    const int n = int(r.bake.settings.sectorProbes);
    const ivec2 col = pillar->column;
    const Sector& sec = r.bake.sectors[size_t(r.bake.findSector(col / n))];
    const ProbeInfo& info = sec.probes[size_t(col.y % n) * n + size_t(col.x % n)];
    ASSERT_EQ(info.state, ProbeState::Replaced);
    const ivec2 src = col + ivec2(info.linkDx, info.linkDy);
    EXPECT_LE(std::max(std::abs(info.linkDx), std::abs(info.linkDy)), 2);
    const Sector& ssec = r.bake.sectors[size_t(r.bake.findSector(src / n))];
    EXPECT_EQ(ssec.probes[size_t(src.y % n) * n + size_t(src.x % n)].state, ProbeState::Baked);
    for (uint32_t t = 0; t < r.bake.timeCount(); ++t) {
        ProbeIrradiance a =
            decodeProbe(sec, uint32_t(n), uint32_t(col.x % n), uint32_t(col.y % n), t);
        ProbeIrradiance b =
            decodeProbe(ssec, uint32_t(n), uint32_t(src.x % n), uint32_t(src.y % n), t);
        for (int i = 0; i < 4; ++i) EXPECT_EQ(a.basis[i], b.basis[i]);
    }
    // The neighbour is lit: noon in an open yard gives the down direction the ground's bounce.
    ProbeIrradiance noon =
        decodeProbe(sec, uint32_t(n), uint32_t(col.x % n), uint32_t(col.y % n), 1);
    EXPECT_GT(noon.basis[3].x, 0.1f);
}

TEST(Pipeline, OutputDoesNotDependOnThreads) {
    TestScene ts;
    buildCourt(ts);
    std::vector<uint8_t> files[3];
    const int threads[3] = {1, 2, 3};
    for (int i = 0; i < 3; ++i) {
        BakeRunOptions run;
        run.quiet = true;
        run.threads = threads[i];
        BakeResult r = bakeWorld(ts.scene(), courtSettings(), run);
        EXPECT_EQ(r.stats.threads, threads[i]);
        files[i] = serializeBake(r.bake);
    }
    EXPECT_EQ(files[0], files[1]);
    EXPECT_EQ(files[0], files[2]);
}

TEST(Pipeline, UpdateRebakesOnlyTheRegion) {
    TestScene before;
    buildCourt(before);
    BakeRunOptions run;
    run.quiet = true;
    const BakeSettings settings = courtSettings();
    Bake original = bakeWorld(before.scene(), settings, run).bake;

    // The same world: an update of any region gives back the very same file.
    Bake same = original;
    updateBake(same, before.scene(), Region{vec2(-6, -6), vec2(6, 6)}, run);
    EXPECT_EQ(serializeBake(same), serializeBake(original));

    // A box added in the north-west: the region around it is rebaked, nothing else changes.
    TestScene after;
    buildCourt(after, true);
    const Region region{vec2(-22, 10), vec2(-12, 20)};
    Bake updated = original;
    BakeStats stats = updateBake(updated, after.scene(), region, run);
    EXPECT_GT(stats.probes, 0u);
    const float size = original.sectorSize();
    int touched = 0, untouched = 0;
    for (const Sector& s : original.sectors) {
        const vec2 lo = original.grid.origin + vec2(s.index) * size, hi = lo + vec2(size);
        const bool overlaps = lo.x <= region.max.x && hi.x >= region.min.x &&
                              lo.y <= region.max.y && hi.y >= region.min.y;
        const int idx = updated.findSector(s.index);
        ASSERT_GE(idx, 0);
        const Sector& u = updated.sectors[size_t(idx)];
        if (overlaps) {
            ++touched;
            continue;
        }
        ++untouched;
        EXPECT_EQ(u.texture, s.texture) << s.index.x << ", " << s.index.y;
        for (size_t i = 0; i < s.probes.size(); ++i) {
            EXPECT_EQ(u.probes[i].z, s.probes[i].z);
            EXPECT_EQ(u.probes[i].state, s.probes[i].state);
        }
    }
    EXPECT_GT(touched, 0);
    EXPECT_GT(untouched, 0);
    // Probes of the region that sit on the new box's roof are trimmed (not reachable), and what
    // changed is inside the region.
    bool changed = false;
    for (const Sector& s : original.sectors) {
        const Sector& u = updated.sectors[size_t(updated.findSector(s.index))];
        for (int v = 0; v < 4; ++v)
            for (int x = 0; x < 4; ++x) {
                const ProbeInfo& a = s.probes[size_t(v) * 4 + size_t(x)];
                const ProbeInfo& b = u.probes[size_t(v) * 4 + size_t(x)];
                const vec2 c = original.grid.origin +
                               (vec2(s.index * 4 + ivec2(x, v)) + 0.5f) * settings.spacing;
                const bool inRegion = c.x >= region.min.x && c.x <= region.max.x &&
                                      c.y >= region.min.y && c.y <= region.max.y;
                if (a.state != b.state || a.z != b.z) {
                    EXPECT_TRUE(inRegion) << c.x << ", " << c.y;
                    changed = true;
                }
            }
    }
    EXPECT_TRUE(changed);
}

} // namespace
} // namespace meridian::bake::test
