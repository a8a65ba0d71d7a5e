// Alpha-masked materials in the baker: a roof whose texture has holes (west half transparent)
// over a lit ground. The baker's shadow maps let the light through the holes only, placement's
// rays see the ground through them, and a probe under the holes sees a lit floor.
#include "bake/stages.h"
#include "worlds.h"

#include <gtest/gtest.h>

namespace meridian::bake::test {
namespace {

// Ground (albedo 0.5) over [-24, 24]^2; at z = 4 over [-8, 8]^2 a roof whose 8 x 8 texture is
// transparent where u < 0.5 (x < 0) and opaque elsewhere.
void buildRoofWithHoles(TestScene& ts, bool masked) {
    World& w = ts.world;
    addGround(w, 24.0f, 0.0f, addMaterial(w, vec3(0.5f)));
    const uint32_t roof = addMaterial(w, vec3(0.6f), true);
    w.materials[roof].baseColorTexture = 0;
    w.materials[roof].alphaCutoff = masked ? 0.5f : 0.0f;
    Texture t;
    t.width = t.height = 8;
    t.rgba.resize(8 * 8 * 4, 255);
    for (uint32_t y = 0; y < 8; ++y)
        for (uint32_t x = 0; x < 4; ++x) t.rgba[(y * 8 + x) * 4 + 3] = 0;
    w.textures.push_back(t);
    addQuad(w, vec3(-8, -8, 4), vec3(8, -8, 4), vec3(8, 8, 4), vec3(-8, 8, 4), roof);
    ts.light = vec3(0, 0, 1);
    ts.build(false);
}

TEST(AlphaBake, ShadowMapLetsLightThroughTheHolesOnly) {
    for (bool masked : {true, false}) {
        TestScene ts;
        buildRoofWithHoles(ts, masked);
        std::vector<vec3> points;
        for (float x = -7.0f; x <= 7.0f; x += 1.0f)
            for (float y = -7.0f; y <= 7.0f; y += 1.0f) points.push_back(vec3(x, y, 0.0f));
        detail::ShadowMap map;
        detail::buildShadowMap(*ts.rays, ts.flat->bounds, ts.light, 0.25f, points, map);
        for (const vec3& p : points) {
            if (std::abs(p.x) < 0.6f) continue; // the bilinear edge of the texture
            const float v = map.visibility(p, vec3(0, 0, 1), 1.0f);
            EXPECT_FLOAT_EQ(v, masked && p.x < 0.0f ? 1.0f : 0.0f)
                << (masked ? "masked" : "opaque") << " at " << p.x << ", " << p.y;
        }
    }
}

TEST(AlphaBake, ProbesUnderTheHolesSeeALitFloor) {
    TestScene ts;
    buildRoofWithHoles(ts, true);
    BakeSettings s;
    s.placement = Placement::Grid;
    s.sectorProbes = 4;
    s.times = {12.0f};
    s.faceResolution = 16;
    s.captureDistance = 20.0f;
    BakeRunOptions run;
    run.quiet = true;
    run.keepFloat = true;
    run.onlyRegion = Region{vec2(-6, -2), vec2(6, 2)};
    const BakeResult r = bakeWorld(ts.scene(), s, run);
    // Grid placement's ray goes through the holes to the ground (probe 1.5 m up) and stops on
    // the opaque half of the roof (probe 1.5 m above it).
    float westDown = 0.0f, eastDown = 0.0f;
    int west = 0, east = 0;
    for (const ProbeFloat& p : r.irradiance) {
        if (std::abs(p.position.x) < 1.0f) continue;
        const bool hole = p.position.x < 0.0f;
        EXPECT_NEAR(p.position.z, hole ? 1.5f : 5.5f, 1e-3f) << p.position.x;
        // The downward basis direction (shaders/shared/basis.h: the last one points down).
        const vec3 down = p.times[0].basis[3];
        (hole ? westDown : eastDown) += down.x + down.y + down.z;
        (hole ? west : east)++;
    }
    ASSERT_GT(west, 0);
    ASSERT_GT(east, 0);
    // Under the holes the floor is lit through the roof: albedo 0.5 lit from the zenith gives
    // E_down close to 0.5 per channel (the roof's shadow on the east half is at least 73 degrees
    // from the nadir); with the roof casting a full shadow it would be under 0.15.
    EXPECT_GT(westDown / float(3 * west), 0.3f);
}

} // namespace
} // namespace meridian::bake::test
