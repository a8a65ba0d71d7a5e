// The baker against the brute-force Monte Carlo reference (src/bake/reference.cpp): the same
// single bounce, path traced with exact shadow rays and no cube. The tolerance, per basis
// direction and colour channel, is argued in docs/baker.md ("Checking the numbers"): the capture
// resolution and the shadow map, not noise.
#include "bake/reference.h"
#include "worlds.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace meridian::bake::test {
namespace {

// A yard: ground, a red and a blue building, a white wall with a gap, an overhang on posts.
void buildYard(TestScene& ts) {
    World& w = ts.world;
    addGround(w, 60.0f, 0.0f, addMaterial(w, vec3(0.45f, 0.4f, 0.35f)));
    addBox(w, vec3(-12, -10, 0), vec3(-4, -2, 9), addMaterial(w, vec3(0.7f, 0.15f, 0.1f)));
    addBox(w, vec3(5, -8, 0), vec3(11, 6, 6), addMaterial(w, vec3(0.1f, 0.25f, 0.7f)));
    const uint32_t white = addMaterial(w, vec3(0.85f));
    addBox(w, vec3(-10, 6, 0), vec3(-1, 7, 4), white);
    addBox(w, vec3(1, 6, 0), vec3(8, 7, 4), white);
    addBox(w, vec3(-3, -1, 3), vec3(3, 3, 3.3f), addMaterial(w, vec3(0.6f, 0.6f, 0.2f)));
    ts.light = glm::normalize(vec3(-0.45f, -0.3f, 0.75f));
    ts.build();
}

TEST(Reference, BakerMatchesMonteCarloAtChosenProbes) {
    TestScene ts;
    buildYard(ts);
    BakeSettings s; // the defaults: 32 x 32 faces, 56 m capture distance, 0.25 m shadow texels
    s.placement = Placement::Grid;
    s.times = {12.0f};
    BakeRunOptions run;
    run.quiet = true;
    run.keepFloat = true;
    run.bounces = 1; // the single bounce the reference traces by default
    run.onlyRegion = Region{vec2(-16.0f), vec2(16.0f)};
    BakeResult r = bakeWorld(ts.scene(), s, run);
    // Probes in the open, between the buildings, under the overhang's edge, near the wall.
    const vec2 chosen[] = {vec2(-1, -5), vec2(1, 1), vec2(3, 9), vec2(13, -1), vec2(-15, 3)};
    // Per-value tolerance (see the loop); kFloor is in normalized irradiance (per unit
    // irradiance of the main light).
    const double kRelative = 0.05, kFloor = 0.002;
    double worst = 0.0, worstRelative = 0.0;
    for (vec2 xy : chosen) {
        const ProbeFloat* p = nullptr;
        for (const ProbeFloat& f : r.irradiance)
            if (glm::length(vec2(f.position) - xy) < 0.01f) p = &f;
        ASSERT_NE(p, nullptr) << xy.x << ", " << xy.y;
        ASSERT_EQ(p->state, ProbeState::Baked);
        ReferenceResult ref = referenceIrradiance(ts.scene(), s, p->position, ts.light, 1 << 18);
        for (int b = 0; b < 4; ++b)
            for (int c = 0; c < 3; ++c) {
                const double e = p->times[0].basis[b][c], m = ref.irradiance[b][c];
                // Each basis direction and colour channel on its own (docs/baker.md, "Checking
                // the numbers"): kRelative of that value (the method's error: capture texels
                // and shadow-map edges scale with the light they misplace), plus kFloor for
                // values near zero, plus 4 standard errors of that value's estimate.
                const double tol = kRelative * std::abs(m) + kFloor + 4.0 * ref.stdError[b][c];
                EXPECT_NEAR(e, m, tol) << "probe (" << xy.x << ", " << xy.y << ") basis " << b
                                       << " channel " << c << ": tolerance " << tol;
                worst = std::max(worst, std::abs(e - m) / tol);
                if (std::abs(m) > 10.0 * kFloor)
                    worstRelative = std::max(worstRelative, std::abs(e - m) / std::abs(m));
            }
    }
    std::printf("largest baker - reference difference: %.2f of its tolerance; largest relative "
                "difference of a value above %.3f: %.2f %%\n",
                worst, 10.0 * kFloor, 100.0 * worstRelative);
}

// Three bounces and the sky: the baker's SH transfer through the probe's own capture against the
// path-traced paths with the same number of surfaces (docs/baker.md, "Bounces").
TEST(Reference, ThreeBouncesAndSkyMatchMonteCarloAtChosenProbes) {
    TestScene ts;
    buildYard(ts);
    BakeSettings s;
    s.times = {12.0f};
    BakeRunOptions run;
    run.quiet = true;
    run.bounces = 3;
    const vec2 chosen[] = {vec2(-1, -5), vec2(1, 1), vec2(3, 9), vec2(13, -1), vec2(-15, 3)};
    double worstSun = 0.0, worstSky = 0.0, sse = 0.0, sseSky = 0.0;
    int count = 0;
    for (vec2 xy : chosen) {
        const ProbeFloat p = bakeProbeAt(ts.scene(), s, vec3(xy, 1.5f), run);
        ASSERT_EQ(p.state, ProbeState::Baked);
        ReferenceResult ref =
            referenceIrradiance(ts.scene(), s, p.position, ts.light, 1 << 16, 1, 3);
        double scale = 0.0, skyScale = 0.0;
        for (int b = 0; b < 4; ++b)
            for (int c = 0; c < 3; ++c) {
                scale = std::max(scale, double(ref.irradiance[b][c]));
                skyScale = std::max(skyScale, double(ref.sky[b][c]));
            }
        for (int b = 0; b < 4; ++b)
            for (int c = 0; c < 3; ++c) {
                const double e = p.times[0].basis[b][c], m = ref.irradiance[b][c];
                const double k = p.sky.basis[b][c], mk = ref.sky[b][c];
                // One bounce's 4 % (docs/baker.md) plus 1 % for the surfaces beyond the second,
                // which see the probe's own field instead of their own surroundings.
                EXPECT_NEAR(e, m, 0.05 * scale + 4.0 * ref.stdError[b][c])
                    << "sun: probe (" << xy.x << ", " << xy.y << ") basis " << b << " channel "
                    << c;
                EXPECT_NEAR(k, mk, 0.05 * skyScale + 4.0 * ref.skyStdError[b][c])
                    << "sky: probe (" << xy.x << ", " << xy.y << ") basis " << b << " channel "
                    << c;
                worstSun = std::max(worstSun, std::abs(e - m) / scale);
                worstSky = std::max(worstSky, std::abs(k - mk) / skyScale);
                sse += (e - m) * (e - m) / (scale * scale);
                sseSky += (k - mk) * (k - mk) / (skyScale * skyScale);
                ++count;
            }
    }
    const double rmsSun = std::sqrt(sse / count), rmsSky = std::sqrt(sseSky / count);
    std::printf("3 bounces: sun worst %.2f %%, RMS %.2f %%; sky worst %.2f %%, RMS %.2f %% of the "
                "probe's scale\n",
                100 * worstSun, 100 * rmsSun, 100 * worstSky, 100 * rmsSky);
    EXPECT_LT(rmsSun, 0.03);
    EXPECT_LT(rmsSky, 0.03);
}

TEST(Reference, ReferenceOnThePlaneIsTheClosedForm) {
    // The reference itself on the infinite-plane case (E_down = rho (1 - h^2/D^2)).
    TestScene ts;
    const float rho = 0.5f;
    addGround(ts.world, 4000.0f, 0.0f, addMaterial(ts.world, vec3(rho)));
    ts.build();
    BakeSettings s;
    s.captureDistance = 1000.0f;
    ReferenceResult ref =
        referenceIrradiance(ts.scene(), s, vec3(0, 0, 1.5f), vec3(0, 0, 1), 1 << 16);
    EXPECT_NEAR(ref.irradiance[3].x, rho * (1.0 - 1.5 * 1.5 / 1e6), 1e-3);
    EXPECT_NEAR(ref.irradiance[0].x, 0.2113 * rho, 4.0 * ref.stdError[0].x + 2e-3);
}

} // namespace
} // namespace meridian::bake::test
