// The baker against the brute-force Monte Carlo reference (src/bake/reference.cpp): the same
// single bounce, path traced with exact shadow rays and no cube. The tolerance, per basis
// direction and colour channel, is argued in docs/baker.md ("Checking the numbers"): the capture
// resolution and the shadow map, not noise.
#include "bake/reference.h"
#include "core/sun.h"
#include "scene/town.h"
#include "worlds.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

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

// Probes of a generated town by kind (docs/town.md, scene/town.h TownInfo), found with rays so
// that they hold for the town's layout: each is 1.5 m over open ground (an arcade's: half way
// up under its roof), with the first surface straight down at the height TownInfo says.
struct TownProbe {
    const char* kind;
    vec3 position;
};

// Free distance from p along d (up to `far`).
float freeDistance(const scene::RayScene& rays, vec3 p, vec3 d, float far = 40.0f) {
    const scene::RayHit h = rays.intersect(p, d, 0.0f, far);
    return h.hit() ? h.t : far;
}

// The ground height straight under (x, y), or NaN when the first surface there is not ground
// facing up.
float groundUnder(const scene::RayScene& rays, float x, float y, float from) {
    const scene::RayHit h = rays.intersect(vec3(x, y, from), vec3(0, 0, -1));
    if (!h.hit() || h.geometricNormal.z < 0.9f) return NAN;
    return from - h.t;
}

std::vector<TownProbe> townProbes(const scene::Town& town, const scene::RayScene& rays) {
    const scene::TownInfo& info = town.info;
    std::vector<TownProbe> out;
    // The largest plaza's middle, and the largest arcade or balcony with 2.5 m of headroom.
    const Aabb* plaza = nullptr;
    for (const Aabb& a : info.plazas)
        if (!plaza || (a.max.x - a.min.x) * (a.max.y - a.min.y) >
                          (plaza->max.x - plaza->min.x) * (plaza->max.y - plaza->min.y))
            plaza = &a;
    // On the plaza: the point nearest its middle (rings of 1 m) with the platform's top straight
    // down and the sky straight up (the middle may hold a fountain or a tree).
    bool onPlaza = false;
    for (float r = 0.0f; plaza && r < 12.0f && !onPlaza; r += 1.0f)
        for (float a = 0.0f; a < 6.28f && !onPlaza; a += 0.5f) {
            const vec2 xy =
                vec2(plaza->min + plaza->max) * 0.5f + r * vec2(std::cos(a), std::sin(a));
            const float g = groundUnder(rays, xy.x, xy.y, 200.0f);
            if (!(std::abs(g - plaza->max.z) < 0.3f)) continue;
            const vec3 p(xy, g + 1.5f);
            if (freeDistance(rays, p, vec3(0, 0, 1), 100.0f) < 100.0f) continue;
            out.push_back({"plaza", p});
            onPlaza = true;
        }
    const Aabb* arcade = nullptr;
    for (const Aabb& a : info.overhangs)
        if (a.max.z - a.min.z >= 2.5f &&
            (!arcade || (a.max.x - a.min.x) * (a.max.y - a.min.y) >
                            (arcade->max.x - arcade->min.x) * (arcade->max.y - arcade->min.y)))
            arcade = &a;
    if (arcade)
        out.push_back({"arcade", vec3(vec2(arcade->min + arcade->max) * 0.5f,
                                      arcade->min.z +
                                          std::min(1.5f, 0.5f * (arcade->max.z - arcade->min.z)))});
    // Street level on a 1 m lattice: a street (walls 2..7 m away on both sides of one axis, free
    // 10 m both ways along the other) and a spot 0.7..1.2 m from a wall; both open to the sky.
    const float top = 200.0f, half = info.halfSize - 4.0f;
    bool street = false, wall = false;
    for (float y = info.quayNorthY + 4.0f; y < half && !(street && wall); y += 1.0f)
        for (float x = -half; x < half && !(street && wall); x += 1.0f) {
            const float g = groundUnder(rays, x, y, top);
            if (!(std::abs(g - info.groundHeight(y)) < 0.3f)) continue;
            const vec3 p(x, y, g + 1.5f);
            if (freeDistance(rays, p, vec3(0, 0, 1), 100.0f) < 100.0f) continue; // covered
            const float ex = freeDistance(rays, p, vec3(1, 0, 0)),
                        wx = freeDistance(rays, p, vec3(-1, 0, 0)),
                        ny = freeDistance(rays, p, vec3(0, 1, 0)),
                        sy = freeDistance(rays, p, vec3(0, -1, 0));
            auto walled = [](float a, float b) {
                return a >= 2.0f && a <= 7.0f && b >= 2.0f && b <= 7.0f;
            };
            if (!street && ((walled(ex, wx) && ny >= 10.0f && sy >= 10.0f) ||
                            (walled(ny, sy) && ex >= 10.0f && wx >= 10.0f))) {
                out.push_back({"street", p});
                street = true;
            } else if (!wall && std::min({ex, wx, ny, sy}) >= 0.7f &&
                       std::min({ex, wx, ny, sy}) <= 1.2f && std::max({ex, wx, ny, sy}) >= 10.0f) {
                out.push_back({"wall", p});
                wall = true;
            }
        }
    // The quay promenade, half way between the shore and its northern edge, where its ground is
    // open (no building or awning on it).
    const float qy = 0.5f * (info.shoreY + info.quayNorthY);
    for (float x = 0.0f; x < half; x += 1.0f) {
        const float qg = groundUnder(rays, x, qy, top);
        if (!(std::abs(qg - info.quayHeight) < 0.3f)) continue;
        const vec3 p(x, qy, qg + 1.5f);
        if (freeDistance(rays, p, vec3(0, 0, 1), 100.0f) < 100.0f) continue;
        out.push_back({"quay", p});
        break;
    }
    return out;
}

// The full ambient a weather gives, E = E_sun * (sun-bounce value) + E_sky * (sky-set value), at
// probes of a small generated town (street, plaza, under an arcade, near a wall, the quay), with
// 3 bounces and the sky, against the extended Monte Carlo reference's irradiance and sky with the
// same weights (the check: <= 3 % RMS per basis direction of the probe's scale). E_sun is
// the sun's irradiance on a surface facing it (1: the bake's normalized light), E_sky the
// irradiance a uniform sky gives an open surface facing up (the sky set is that irradiance's
// fraction): 0.1 (a clear day's sky beside the sun) and 0.3 (a hazier one).
TEST(Reference, FullAmbientMatchesMonteCarloInTheTown) {
    TestScene ts;
    scene::Town town = scene::generateTownWithInfo(scene::TownParams{1, 120.0f});
    ts.world = std::move(town.world);
    ts.light = mainLight(ts.world.location, 9.0).direction;
    ts.build();
    const std::vector<TownProbe> chosen = townProbes(town, *ts.rays);
    for (const char* kind : {"street", "plaza", "arcade", "wall", "quay"})
        EXPECT_TRUE(std::any_of(chosen.begin(), chosen.end(),
                                [&](const TownProbe& p) { return std::string(p.kind) == kind; }))
            << "no " << kind << " probe in the town";
    BakeSettings s;
    s.times = {9.0f};
    BakeRunOptions run;
    run.quiet = true;
    run.bounces = 3;
    const float skyWeights[] = {0.1f, 0.3f};
    double sse[2] = {}, worst[2] = {};
    int count = 0;
    for (const TownProbe& tp : chosen) {
        const ProbeFloat p = bakeProbeAt(ts.scene(), s, tp.position, run);
        ASSERT_EQ(p.state, ProbeState::Baked) << tp.kind;
        const ReferenceResult ref =
            referenceIrradiance(ts.scene(), s, p.position, ts.light, 1 << 16, 1, run.bounces);
        for (int m = 0; m < 2; ++m) {
            const double w = skyWeights[m];
            double scale = 0.0, probeSse = 0.0;
            for (int b = 0; b < 4; ++b)
                for (int c = 0; c < 3; ++c)
                    scale = std::max(scale, ref.irradiance[b][c] + w * ref.sky[b][c]);
            ASSERT_GT(scale, 0.0) << tp.kind;
            for (int b = 0; b < 4; ++b)
                for (int c = 0; c < 3; ++c) {
                    const double e = p.times[0].basis[b][c] + w * p.sky.basis[b][c];
                    const double r = ref.irradiance[b][c] + w * ref.sky[b][c];
                    const double d = (e - r) / scale;
                    probeSse += d * d;
                    worst[m] = std::max(worst[m], std::abs(d));
                }
            sse[m] += probeSse;
            std::printf("%-6s (%6.1f, %6.1f, %5.1f) sky %.1f: RMS %.2f %% of its scale %.4f\n",
                        tp.kind, tp.position.x, tp.position.y, tp.position.z, w,
                        100.0 * std::sqrt(probeSse / 12.0), scale);
        }
        count += 12;
    }
    for (int m = 0; m < 2; ++m) {
        const double rms = std::sqrt(sse[m] / std::max(count, 1));
        std::printf("town, 3 bounces, sun 1 + sky %.1f: RMS %.2f %%, worst %.2f %% of the probe's "
                    "scale (%d values)\n",
                    skyWeights[m], 100.0 * rms, 100.0 * worst[m], count);
        EXPECT_LT(rms, 0.03) << "sky weight " << skyWeights[m];
    }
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
