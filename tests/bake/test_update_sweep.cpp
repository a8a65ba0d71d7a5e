// `--update` means the same as a full bake (docs/baker.md "Partial rebake"): over the unchanged
// harbour town, an update of any region gives back the very bytes of the full bake, for several
// regions (on and off the column and sector lattice, at the world's edge, one column) and
// settings (face resolution, spacing, grid placement). Before the fix, a region changed which
// columns shared an Embree packet in placement, and a grazing ray then found another surface:
// at 120 m, region -40..40, probes changed state.
#include "bake/baker.h"
#include "core/sun.h"
#include "scene/navmesh.h"
#include "scene/raytrace.h"
#include "scene/scene.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <memory>

namespace meridian::bake {

using scene::loadScene;
using scene::NavMesh;
using scene::RayScene;
using scene::SceneSpec;

namespace {

struct Town {
    World world;
    std::unique_ptr<FlatScene> flat;
    std::unique_ptr<RayScene> rays;
    std::unique_ptr<NavMesh> navmesh;
    BakeScene scene() const {
        BakeScene s;
        s.world = &world;
        s.flat = flat.get();
        s.rays = rays.get();
        s.navmesh = navmesh.get();
        const GeoLocation location = world.location;
        s.lightDirection = [location](double hour) { return mainLight(location, hour).direction; };
        return s;
    }
};

const Town& town() {
    static const Town* t = [] {
        auto* w = new Town;
        w->world = loadScene(SceneSpec{"town", 120.0f, 1});
        w->flat = std::make_unique<FlatScene>(flatten(w->world));
        w->rays = std::make_unique<RayScene>(*w->flat);
        w->navmesh = std::make_unique<NavMesh>(NavMesh::build(w->world));
        return w;
    }();
    return *t;
}

void sweep(const BakeSettings& settings, const std::vector<Region>& regions) {
    BakeRunOptions run;
    run.threads = 2;
    run.quiet = true;
    const Bake full = bakeWorld(town().scene(), settings, run).bake;
    const std::vector<uint8_t> expected = serializeBake(full);
    for (const Region& r : regions) {
        Bake updated = full;
        const BakeStats stats = updateBake(updated, town().scene(), r, run);
        const std::string what =
            fmt::format("region ({}, {}) - ({}, {}), face {}, spacing {}", r.min.x, r.min.y,
                        r.max.x, r.max.y, settings.faceResolution, settings.spacing);
        EXPECT_GT(stats.probes, 0u) << what << ": the region holds no probe (a vacuous case)";
        EXPECT_EQ(serializeBake(updated), expected) << what;
        // Where it differs: the probes' states, for the message.
        for (size_t s = 0; s < full.sectors.size() && s < updated.sectors.size(); ++s)
            for (size_t i = 0; i < full.sectors[s].probes.size(); ++i)
                if (full.sectors[s].probes[i].state != updated.sectors[s].probes[i].state ||
                    full.sectors[s].probes[i].z != updated.sectors[s].probes[i].z)
                    ADD_FAILURE() << what << ": sector " << s << " probe " << i << " differs";
    }
}

TEST(UpdateSweep, AnyRegionGivesTheFullBakesBytes) {
    BakeSettings s;
    s.faceResolution = 8;
    s.times = {6.0f, 12.0f, 18.0f};
    sweep(s, {Region{vec2(-40, -40), vec2(40, 40)}, Region{vec2(-13.7f, 5.2f), vec2(22.1f, 47.9f)},
              Region{vec2(-70, -70), vec2(-25, -20)}, Region{vec2(31, -3), vec2(31, -3)}});
}

TEST(UpdateSweep, OtherSettingsToo) {
    BakeSettings s;
    s.faceResolution = 12;
    s.spacing = 3.0f;
    s.sectorProbes = 8;
    s.times = {9.0f, 17.0f};
    sweep(s, {Region{vec2(-40, -40), vec2(40, 40)}, Region{vec2(-5, -60), vec2(60, 3)}});
    s.placement = Placement::Grid;
    sweep(s, {Region{vec2(-33, -12), vec2(17, 44)}});
}

} // namespace
} // namespace meridian::bake
