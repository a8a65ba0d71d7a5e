// The baker against answers known in closed form (docs/baker.md, "Checking the numbers"):
// a probe over a large lit plane, a probe in a street whose walls shadow it, and normalization.
#include "bake/baker.h"
#include "bake/cube.h"
#include "shaders/shared/basis.h"
#include "worlds.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using glm::dvec3;

namespace meridian::bake::test {
namespace {

// The baked (float) probe nearest to xy.
const ProbeFloat& probeNear(const BakeResult& r, vec2 xy) {
    const ProbeFloat* best = nullptr;
    float bestD = INFINITY;
    for (const ProbeFloat& p : r.irradiance) {
        float d = glm::length(vec2(p.position) - xy);
        if (d < bestD) bestD = d, best = &p;
    }
    EXPECT_NE(best, nullptr);
    return *best;
}

// Irradiance on a surface with normal b (elevation e above the horizon, e > 0) from a uniform
// radiance L over the ground directions whose depression angle psi lies in [delta, pi/2]:
//   E = L * int_delta^{pi/2} cos(psi) dpsi int_phi max(0, cos e cos psi cos phi - sin e sin psi)
//   dphi
// and the inner integral is 2 (A sin phi0 - B phi0) with A = cos e cos psi, B = sin e sin psi,
// phi0 = acos(B / A) when B < A (else 0). The outer integral is done by the midpoint rule with
// 200000 steps (its integrand is smooth; error far below 1e-6).
double upIrradiance(double L, double elevation, double delta) {
    const int steps = 200000;
    const double h = (M_PI / 2 - delta) / steps;
    double sum = 0.0;
    for (int i = 0; i < steps; ++i) {
        const double psi = delta + (i + 0.5) * h;
        const double A = std::cos(elevation) * std::cos(psi),
                     B = std::sin(elevation) * std::sin(psi);
        if (B >= A) continue;
        const double phi0 = std::acos(B / A);
        sum += std::cos(psi) * 2.0 * (A * std::sin(phi0) - B * phi0);
    }
    return L * sum * h;
}

BakeSettings planeSettings() {
    BakeSettings s;
    s.placement = Placement::Grid;
    s.spacing = 50.0f;
    s.sectorProbes = 2;
    s.captureDistance = 1000.0f;
    s.shadowTexel = 4.0f;
    s.times = {12.0f};
    return s;
}

TEST(ClosedForm, ProbeOverLargeLitPlane) {
    // A 4 km plane of albedo 0.5 under the zenith light; capture distance 1000 m, so the probe
    // sees the ground out to depression angle delta = asin(h / D).
    const float rho = 0.5f;
    TestScene ts;
    addGround(ts.world, 2000.0f, 0.0f, addMaterial(ts.world, vec3(rho)));
    ts.build();
    BakeSettings s = planeSettings();
    BakeRunOptions run;
    run.quiet = true;
    run.keepFloat = true;
    run.onlyRegion = Region{vec2(-60.0f), vec2(60.0f)};
    BakeResult r = bakeWorld(ts.scene(), s, run);
    const ProbeFloat& p = probeNear(r, vec2(0.0f));
    ASSERT_EQ(p.state, ProbeState::Baked);
    EXPECT_NEAR(p.position.z, s.probeHeight, 1e-4);

    const double delta = std::asin(double(s.probeHeight) / s.captureDistance);
    // Down: a uniform disk of radiance rho/pi seen under half-angle (pi/2 - delta):
    // E = pi L sin^2(pi/2 - delta) = rho (1 - (h/D)^2).
    const double eDown = rho * (1.0 - std::pow(double(s.probeHeight) / s.captureDistance, 2));
    const double eUp = upIrradiance(rho / M_PI, std::asin(1.0 / std::sqrt(3.0)), delta);
    // The whole lower half-space would give rho (1 - sin e) / 2 = 0.2113 rho.
    EXPECT_NEAR(eUp, rho * (1.0 - 1.0 / std::sqrt(3.0)) / 2.0, 0.002 * rho);
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(p.times[0].basis[3][c], eDown, 0.02 * eDown);
        for (int b = 0; b < 3; ++b) EXPECT_NEAR(p.times[0].basis[b][c], eUp, 0.02 * eUp) << b;
    }
}

TEST(ClosedForm, DoublingAlbedoDoublesIrradiance) {
    BakeResult results[2];
    for (int i = 0; i < 2; ++i) {
        TestScene ts;
        const float rho = i == 0 ? 0.3f : 0.6f;
        addGround(ts.world, 2000.0f, 0.0f,
                  addMaterial(ts.world, vec3(rho, 0.5f * rho, 0.25f * rho)));
        addBox(ts.world, vec3(10, -5, 0), vec3(14, 5, 6), addMaterial(ts.world, vec3(rho)));
        ts.light = glm::normalize(vec3(0.5f, 0.2f, 0.8f));
        ts.build();
        BakeRunOptions run;
        run.quiet = true;
        run.keepFloat = true;
        run.bounces = 1; // linear in the albedo only for a single bounce
        BakeSettings s = planeSettings();
        s.spacing = 4.0f;
        s.sectorProbes = 4;
        s.captureDistance = 40.0f;
        s.shadowTexel = 0.25f;
        run.onlyRegion = Region{vec2(-20.0f), vec2(20.0f)};
        results[i] = bakeWorld(ts.scene(), s, run);
    }
    ASSERT_EQ(results[0].irradiance.size(), results[1].irradiance.size());
    ASSERT_GT(results[0].irradiance.size(), 10u);
    double largest = 0.0;
    for (size_t i = 0; i < results[0].irradiance.size(); ++i)
        for (int b = 0; b < 4; ++b)
            for (int c = 0; c < 3; ++c) {
                const float a = results[0].irradiance[i].times[0].basis[b][c];
                const float d = results[1].irradiance[i].times[0].basis[b][c];
                EXPECT_NEAR(d, 2.0f * a, 1e-5f * std::max(1.0f, d));
                largest = std::max(largest, double(d));
            }
    EXPECT_GT(largest, 0.1);
}

// A street along y between two walls (x = -w/2 and x = +w/2, height H), floor of albedo rho; the
// light comes from the east at elevation alpha, so the east wall casts the whole floor into
// shadow and lights only the top band z > H - w tan(alpha) of the west wall's inner face.
TEST(ClosedForm, ProbeInShadowedStreet) {
    const double w = 6.0, H = 10.0, Lw = 200.0, rho = 0.6, alpha = 30.0 * M_PI / 180.0, D = 60.0;
    TestScene ts;
    const uint32_t mat = addMaterial(ts.world, vec3(float(rho)));
    const float hw = float(w / 2), fh = float(H), fl = float(Lw);
    addQuad(ts.world, vec3(-hw, -fl, 0), vec3(hw, -fl, 0), vec3(hw, fl, 0), vec3(-hw, fl, 0), mat);
    // West wall, inner face towards +x; east wall, inner face towards -x.
    addQuad(ts.world, vec3(-hw, -fl, 0), vec3(-hw, fl, 0), vec3(-hw, fl, fh), vec3(-hw, -fl, fh),
            mat);
    addQuad(ts.world, vec3(hw, fl, 0), vec3(hw, -fl, 0), vec3(hw, -fl, fh), vec3(hw, fl, fh), mat);
    ts.light = vec3(float(std::cos(alpha)), 0.0f, float(std::sin(alpha)));
    ts.build();
    BakeSettings s;
    s.placement = Placement::Grid;
    s.spacing = 2.0f; // columns at odd x: the one at x = 1 lies in the street, 1 m east of centre
    s.sectorProbes = 4;
    s.captureDistance = float(D);
    s.faceResolution = 128;
    s.shadowTexel = 0.02f;
    s.times = {9.0f};
    BakeRunOptions run;
    run.quiet = true;
    run.keepFloat = true;
    run.bounces = 1; // the quadrature below is the single bounce
    run.onlyRegion = Region{vec2(0.0f, 0.0f), vec2(2.0f, 2.0f)};
    BakeResult r = bakeWorld(ts.scene(), s, run);
    const ProbeFloat& p = probeNear(r, vec2(1.0f, 1.0f));
    ASSERT_EQ(p.state, ProbeState::Baked);
    const dvec3 o(p.position.x, p.position.y, p.position.z);
    ASSERT_NEAR(o.x, 1.0, 1e-6);
    ASSERT_NEAR(o.z, 1.5, 1e-4);

    // Reference: a midpoint quadrature over the sphere (1500 x 3000 cells) with the exact ray
    // intersections of the three quads and the exact shadow of the east wall's top edge.
    const double ta = std::tan(alpha);
    double ref[4] = {0, 0, 0, 0};
    const int nt = 1500, np = 3000;
    for (int i = 0; i < nt; ++i) {
        const double th = (i + 0.5) * M_PI / nt;
        const double dOmega = std::sin(th) * (M_PI / nt) * (2 * M_PI / np);
        for (int j = 0; j < np; ++j) {
            const double ph = (j + 0.5) * 2 * M_PI / np;
            const dvec3 d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
            double best = D, radiance = 0.0;
            bool hit = false;
            // Floor: in shadow everywhere (checked below), so its radiance is 0, but it occludes.
            if (d.z < 0) {
                const double t = -o.z / d.z;
                const dvec3 q = o + t * d;
                if (t < best && std::abs(q.x) <= w / 2 && std::abs(q.y) <= Lw) {
                    best = t, hit = true;
                    const bool lit = (w / 2 - q.x) * ta >= H;
                    radiance = lit ? rho / M_PI * std::sin(alpha) : 0.0;
                }
            }
            for (int side = -1; side <= 1; side += 2) {
                if (d.x * side <= 0) continue;
                const double t = (side * w / 2 - o.x) / d.x;
                const dvec3 q = o + t * d;
                if (t < best && q.z >= 0 && q.z <= H && std::abs(q.y) <= Lw) {
                    best = t, hit = true;
                    // West wall (side -1) faces the light (n.l = cos alpha) and is lit above
                    // the shadow line of the east wall's top; the east wall faces away.
                    radiance = side < 0 && q.z + w * ta >= H ? rho / M_PI * std::cos(alpha) : 0.0;
                }
            }
            if (!hit) continue;
            for (int b = 0; b < 4; ++b) {
                const vec3 bd = shared::basisDirection(b);
                const double c = std::max(0.0, bd.x * d.x + bd.y * d.y + bd.z * d.z);
                ref[b] += radiance * c * dOmega;
            }
        }
    }
    EXPECT_DOUBLE_EQ(ref[3], 0.0); // nothing lit below the horizon
    EXPECT_GT(ref[1], 0.02);       // b1 and b2 lean west, towards the lit band
    // The normalization holds within 2 % of the street's irradiance scale (the largest basis
    // value) in every direction, and within 2 % of its own value in the two directions that face
    // the lit band. The rest is the shadow map's contact leak (a floor strip ~2 cm wide along the
    // east wall's foot, inside the depth bias) and the band's grazing edge seen by b0.
    const double scale = std::max({ref[0], ref[1], ref[2], ref[3]});
    for (int b = 0; b < 4; ++b)
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(p.times[0].basis[b][c], ref[b], 0.02 * scale) << "basis " << b;
            if (b == 1 || b == 2) {
                EXPECT_NEAR(p.times[0].basis[b][c], ref[b], 0.02 * ref[b]) << "basis " << b;
            }
        }
}

TEST(Cube, SolidAnglesSumToTheSphere) {
    for (uint32_t r : {1u, 2u, 7u, 16u}) {
        CubeLayout cube = makeCubeLayout(r);
        double sum = 0.0;
        for (float w : cube.solidAngle) sum += w;
        EXPECT_NEAR(sum, 4.0 * M_PI, 1e-4) << r;
        // Each basis weight sums to the projected hemisphere, pi (texel-centre cosine).
        for (int b = 0; b < 4 && r >= 16; ++b) {
            double wsum = 0.0;
            for (const vec4& w : cube.basisWeight) wsum += w[b];
            EXPECT_NEAR(wsum, M_PI, 0.01) << r;
        }
    }
    EXPECT_NEAR(cubeFaceSolidAngle(-1, -1, 1, 1), 4.0 * M_PI / 6.0, 1e-12);
}

} // namespace
} // namespace meridian::bake::test
