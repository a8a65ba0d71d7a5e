// Several bounces and the sky set (docs/baker.md, "Bounces" and "The sky set") against answers
// known in closed form, and against the extended Monte Carlo reference (src/bake/reference.cpp),
// which path traces the same N bounces and the same sky with exact shadow rays.
#include "bake/baker.h"
#include "bake/reference.h"
#include "scene/scene.h"
#include "support/cli.h"
#include "worlds.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace meridian::bake::test {
namespace {

BakeSettings wideSettings() {
    BakeSettings s;
    s.placement = Placement::Grid;
    s.spacing = 50.0f;
    s.sectorProbes = 2;
    s.captureDistance = 1000.0f;
    s.shadowTexel = 4.0f;
    s.times = {12.0f};
    return s;
}

ProbeFloat bakeAt(const TestScene& ts, const BakeSettings& s, uint32_t bounces, vec3 position) {
    BakeRunOptions run;
    run.quiet = true;
    run.bounces = bounces;
    return bakeProbeAt(ts.scene(), s, position, run);
}

// Two facing planes of albedo rho (a floor and a ceiling 4 m above it, each seeing only the
// other), every surface given the constant irradiance A (the light is horizontal, so n.l = 0 on
// both). A surface then receives E_1 = A, E_{k+1} = A + rho E_k (the other plane fills its
// hemisphere with radiance rho E_k / pi), and a probe between them sees radiance rho E_N / pi in
// every direction: E_b = A (rho + rho^2 + ... + rho^N) for every basis direction b.
TEST(Bounces, FacingPlanesSumTheGeometricSeries) {
    const float rho = 0.6f, A = 0.5f;
    TestScene ts;
    const uint32_t mat = addMaterial(ts.world, vec3(rho));
    addGround(ts.world, 3000.0f, 0.0f, mat);
    const float h = 3000.0f, top = 4.0f;
    addQuad(ts.world, vec3(-h, -h, top), vec3(-h, h, top), vec3(h, h, top), vec3(h, -h, top), mat);
    ts.light = vec3(1, 0, 0);
    ts.build();
    BakeSettings s = wideSettings();
    s.ambient = A;
    for (uint32_t n : {1u, 2u, 3u, 6u}) {
        const ProbeFloat p = bakeAt(ts, s, n, vec3(0, 0, 1.5f));
        ASSERT_EQ(p.state, ProbeState::Baked);
        double series = 0.0;
        for (uint32_t k = 1; k <= n; ++k) series += A * std::pow(double(rho), double(k));
        for (int b = 0; b < 4; ++b)
            EXPECT_NEAR(p.times[0].basis[b].x, series, 0.01 * series)
                << "bounces " << n << " basis " << b;
    }
}

// A uniform sky of unit radiance over an infinite plane of albedo rho, probe at height h: an
// upper direction at elevation e sees the sky over (1 + sin e) / 2 of its cosine lobe and the
// ground (radiance rho, divided by pi: rho) over the rest; the down direction sees the ground,
// rho (1 - h^2 / D^2) with capture distance D. The ground sees nothing but the sky, so further
// bounces add nothing.
TEST(Bounces, UniformSkyOverAnInfinitePlane) {
    const float rho = 0.4f;
    TestScene ts;
    addGround(ts.world, 3000.0f, 0.0f, addMaterial(ts.world, vec3(rho)));
    ts.build();
    BakeSettings s = wideSettings();
    const double sinE = 1.0 / std::sqrt(3.0);
    const double h = s.probeHeight, D = s.captureDistance;
    const double up = (1.0 + sinE) / 2.0 + rho * (1.0 - sinE) / 2.0;
    const double down = rho * (1.0 - h * h / (D * D));
    for (uint32_t n : {1u, 3u}) {
        const ProbeFloat p = bakeAt(ts, s, n, vec3(0, 0, float(h)));
        for (int b = 0; b < 3; ++b) EXPECT_NEAR(p.sky.basis[b].x, up, 0.005 * up) << b;
        EXPECT_NEAR(p.sky.basis[3].x, down, 0.01 * down);
    }
    // The reference agrees with the same closed form.
    ReferenceResult ref =
        referenceIrradiance(ts.scene(), s, vec3(0, 0, 1.5f), vec3(0, 0, 1), 1 << 14, 1, 3);
    for (int b = 0; b < 3; ++b)
        EXPECT_NEAR(ref.sky[b].x, up, 4.0 * ref.skyStdError[b].x + 2e-3) << b;
    EXPECT_NEAR(ref.sky[3].x, down, 4.0 * ref.skyStdError[3].x + 2e-3);
}

// A closed box of albedo rho with a small opening in its roof through which the light falls on
// the floor. Each bounce can carry at most rho times the energy of the one before (less what
// leaves through the opening), so the increments shrink at least geometrically and the sum over
// all bounces stays below bounce 1 + (bounce 2) / (1 - rho); with a small opening it comes close.
TEST(Bounces, ClosedBoxWithASmallOpeningStaysBelowTheSeries) {
    const float rho = 0.5f;
    TestScene ts;
    // Double-sided, so that the faces' winding does not matter: every face is seen from inside.
    const uint32_t mat = addMaterial(ts.world, vec3(rho), true);
    // Box [-5, 5]^2 x [0, 4], roof with a 1 x 1 m hole at x in [2, 3], y in [-0.5,
    // 0.5].
    World& w = ts.world;
    const float x0 = -5, x1 = 5, y0 = -5, y1 = 5, z1 = 4;
    addQuad(w, vec3(x0, y0, 0), vec3(x0, y1, 0), vec3(x1, y1, 0), vec3(x1, y0, 0), mat);   // floor
    addQuad(w, vec3(x0, y0, 0), vec3(x1, y0, 0), vec3(x1, y0, z1), vec3(x0, y0, z1), mat); // -y
    addQuad(w, vec3(x1, y1, 0), vec3(x0, y1, 0), vec3(x0, y1, z1), vec3(x1, y1, z1), mat); // +y
    addQuad(w, vec3(x0, y1, 0), vec3(x0, y0, 0), vec3(x0, y0, z1), vec3(x0, y1, z1), mat); // -x
    addQuad(w, vec3(x1, y0, 0), vec3(x1, y1, 0), vec3(x1, y1, z1), vec3(x1, y0, z1), mat); // +x
    // Roof around the hole.
    auto roof = [&](float ax, float ay, float bx, float by) {
        addQuad(w, vec3(ax, ay, z1), vec3(bx, ay, z1), vec3(bx, by, z1), vec3(ax, by, z1), mat);
    };
    roof(x0, y0, 2.0f, y1);
    roof(3.0f, y0, x1, y1);
    roof(2.0f, y0, 3.0f, -0.5f);
    roof(2.0f, 0.5f, 3.0f, y1);
    ts.light = vec3(0, 0, 1);
    ts.build();
    BakeSettings s;
    s.placement = Placement::Grid;
    s.spacing = 2.0f;
    s.sectorProbes = 4;
    s.captureDistance = 32.0f;
    s.shadowTexel = 0.05f;
    s.times = {12.0f};
    double total[17] = {};
    const uint32_t counts[] = {1, 2, 3, 16};
    for (uint32_t n : counts) {
        const ProbeFloat p = bakeAt(ts, s, n, vec3(-1.0f, -1.0f, 1.5f));
        ASSERT_EQ(p.state, ProbeState::Baked);
        for (int b = 0; b < 4; ++b) total[n] += double(p.times[0].basis[b].x);
    }
    ASSERT_GT(total[1], 1e-3);
    const double d2 = total[2] - total[1], d3 = total[3] - total[2];
    EXPECT_GT(d2, 0.0);
    EXPECT_GT(d3, 0.0);
    EXPECT_LT(d3, rho * d2);
    const double bound = total[1] + d2 / (1.0 - rho);
    EXPECT_LT(total[16], bound);
    EXPECT_GT(total[16], 0.8 * bound);
    std::printf("box: bounce sums 1: %.4f, 2: %.4f, 3: %.4f, 16: %.4f, series bound %.4f\n",
                total[1], total[2], total[3], total[16], bound);
}

// BakeRunOptions::keepOneBounce: the one-bounce bake handed back by a 3-bounce run is, byte for
// byte, the bake a separate `bounces = 1` run gives (the same capture, continuation rays and
// shadow-map lattice; surface 1 and the sky's direct and one-surface parts are terms of the
// 3-bounce sums), and asking for it leaves the 3-bounce bake's bytes alone.
TEST(Bounces, OneBounceOfTheSameRunIsTheOneBounceBake) {
    // The two-level courtyard: collided probes replaced by neighbours, and height layers.
    TestScene ts;
    ts.world = scene::loadGltf(meridian::test::testDataDir() / "courtyard" / "courtyard.glb");
    ts.light = glm::normalize(vec3(0.3f, -0.4f, 0.8f));
    ts.build();
    ts.navmesh = std::make_unique<scene::NavMesh>(scene::NavMesh::build(ts.world));
    BakeSettings s;
    s.faceResolution = 8;
    s.layers = 2;
    s.times = {9.0f, 15.0f};
    BakeRunOptions run;
    run.quiet = true;
    run.bounces = 3;
    BakeRunOptions withOne = run;
    withOne.keepOneBounce = true;
    BakeRunOptions single = run;
    single.bounces = 1;
    const BakeResult multi = bakeWorld(ts.scene(), s, run);
    const BakeResult both = bakeWorld(ts.scene(), s, withOne);
    const BakeResult one = bakeWorld(ts.scene(), s, single);
    ASSERT_FALSE(multi.oneBounce.has_value());
    ASSERT_TRUE(both.oneBounce.has_value());
    ASSERT_GT(one.bake.sectors.size(), 0u);
    EXPECT_GT(both.stats.replaced + both.stats.unresolved, 0u) << "no collided probe to copy";
    EXPECT_GT(both.stats.layerProbes, 0u) << "no height-layer probe";
    EXPECT_EQ(both.oneBounce->settings.bounces, 1u);
    EXPECT_TRUE(probes::serializeBake(both.bake) == probes::serializeBake(multi.bake))
        << "keepOneBounce changed the 3-bounce bake";
    EXPECT_TRUE(probes::serializeBake(*both.oneBounce) == probes::serializeBake(one.bake))
        << "the handed-back one-bounce bake is not the one-bounce bake";
    EXPECT_FALSE(probes::serializeBake(*both.oneBounce) == probes::serializeBake(both.bake));
}

} // namespace
} // namespace meridian::bake::test
