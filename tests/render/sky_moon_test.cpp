// The moon's disc in the visible sky (docs/sky.md "The moon"): the shared lit-face test against
// the closed-form lit fraction of a sphere's disc (Meeus, "Astronomical Algorithms", chapter 48),
// and the frame's sky on the GPU looking at the moon by night: the lit pixels are the ones the
// CPU evaluation of the same function predicts, and the disc's integrated radiance is the moon's
// irradiance at its phase through the transmittance of the CPU integral (not the LUT).
#include "core/sun.h"
#include "core/weather.h"
#include "render/atmosphere.h"
#include "render/frame.h"
#include "render/frame_lighting.h"
#include "render/probe_gi.h"
#include "shaders/shared/atmosphere.h"

#include "gfx/testing.h"
#include "test_scenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace meridian;
using namespace meridian::render;
namespace sh = meridian::shared;

namespace {

class SkyMoon : public gfx::testing::GpuTest {};

constexpr double kD2r = 3.14159265358979323846 / 180.0;

CelestialPosition body(double elevationDeg, double azimuthDeg) {
    CelestialPosition p;
    p.elevationDeg = elevationDeg;
    p.zenithDeg = 90.0 - elevationDeg;
    p.azimuthDeg = azimuthDeg;
    const double e = elevationDeg * kD2r, az = azimuthDeg * kD2r;
    p.direction = vec3(float(std::cos(e) * std::sin(az)), float(std::cos(e) * std::cos(az)),
                       float(std::sin(e)));
    return p;
}

// Orthonormal axes across the sky at direction m.
void axesAcross(vec3 m, vec3& u, vec3& v) {
    u = glm::normalize(glm::cross(m, std::abs(m.z) < 0.9f ? vec3(0, 0, 1) : vec3(1, 0, 0)));
    v = glm::cross(m, u);
}

} // namespace

// Over a fine grid of directions across the disc, the lit area over the disc's is
// (1 - m.s) / 2 for elongations from a thin crescent to the full moon.
TEST(SkyMoonMath, LitFractionOfTheDiscIsTheClosedForm) {
    const vec3 m = body(35.0, 120.0).direction;
    vec3 u, v;
    axesAcross(m, u, v);
    const float rho = sh::kMoonAngularRadius;
    for (double psiDeg : {20.0, 60.0, 90.0, 135.0, 179.0}) {
        // The sun at elongation psi from the moon, in some direction across the sky.
        const float psi = float(psiDeg * kD2r);
        const vec3 s =
            glm::normalize(std::cos(psi) * m + std::sin(psi) * glm::normalize(0.6f * u + 0.8f * v));
        const int n = 600;
        int inside = 0, lit = 0;
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const float x = (float(i) + 0.5f) / float(n) * 2.0f - 1.0f;
                const float y = (float(j) + 0.5f) / float(n) * 2.0f - 1.0f;
                if (x * x + y * y >= 0.999f) continue;
                const vec3 d = glm::normalize(m + rho * (x * u + y * v));
                ++inside;
                lit += sh::atmosphereMoonLit(d, m, s, rho) > 0.0f ? 1 : 0;
            }
        const float k = 0.5f * (1.0f - glm::dot(m, s));
        EXPECT_NEAR(float(lit) / float(inside), k, 0.01f) << "elongation " << psiDeg;
    }
    // Directions off the disc, and the far side, are never lit.
    const vec3 s = -m;
    EXPECT_EQ(sh::atmosphereMoonLit(glm::normalize(m + 1.01f * rho * u), m, s, rho), 0.0f);
    EXPECT_EQ(sh::atmosphereMoonLit(-m, m, s, rho), 0.0f);
    EXPECT_EQ(sh::atmosphereMoonLit(m, m, s, rho), 1.0f);
}

// By night the disc is drawn at the project's moon (the light the night is lit by), by day at
// the true ratio to the sun (docs/sky.md "The moon").
TEST(SkyMoonMath, DiscRadianceIsTheNightsMoonByNightAndTheTrueMoonByDay) {
    MainLight ml;
    ml.sun = body(-30.0, 0.0);
    ml.moon = body(35.0, 180.0);
    ml.sunWeight = 0.0f;
    ml.isSun = false;
    const float omega = float(3.14159265358979323846) * sh::kMoonAngularRadius *
                        sh::kMoonAngularRadius; // the disc's solid angle
    const PhysicalLight night = physicalMainLight(ml, AtmosphereParams{});
    EXPECT_NEAR(night.moonDisc.x * omega, kMoonIrradianceTop.x, 1e-4f * kMoonIrradianceTop.x);
    ml.sunWeight = 1.0f;
    ml.isSun = true;
    const PhysicalLight day = physicalMainLight(ml, AtmosphereParams{});
    EXPECT_NEAR(day.moonDisc.y * omega, kSunIrradianceTop * 2.51e-6f, 1e-8f);
}

// The frame looking at a gibbous moon by night, 1.2 degrees of sky over 64 x 64 pixels (the
// disc's radius about 14 pixels).
TEST_F(SkyMoon, FrameDrawsTheMoonsLitFaceAtItsIrradiance) {
    const World world = test::planeAndWall(0.5f, 0.5f);
    const FlatScene flat = flatten(world);
    const probes::Bake b = test::syntheticBake(
        vec2(-64.0f, -64.0f), ivec2(2, 2), 16, 4.0f,
        [&](ivec2, uint32_t) { return probes::ProbeIrradiance{}; },
        [](ivec2) {
            probes::ProbeInfo info;
            info.state = probes::ProbeState::Baked;
            info.z = 1.5f;
            return info;
        });
    FrameSettings settings;
    settings.cascades.mapSize = 256;
    FrameRenderer renderer = test::frameRenderer(ctx(), world, flat, 16, b.timeCount(), settings);

    // The sun 30 degrees below the eastern horizon, the moon 40 degrees up in the south: an
    // elongation of 109 degrees, a gibbous moon (lit fraction 0.66) lit from the east.
    MainLight ml;
    ml.sun = body(-30.0, 90.0);
    ml.moon = body(40.0, 180.0);
    ml.sunWeight = 0.0f;
    ml.isSun = false;
    ml.direction = ml.moon.direction;
    const WeatherState weather = evaluate(loadWeather("clear"), 0.0, ml.sun.elevationDeg);
    ASSERT_TRUE(weather.physicalSky);
    FrameLighting lighting = frameLighting(ml, 0.0, weather);
    lighting.clouds = CloudState{}; // the clear sky (the test is about the disc)
    ASSERT_TRUE(lighting.atmosphere);

    Camera cam;
    cam.position = vec3(0.0f, 0.0f, 20.0f);
    cam.target = cam.position + 100.0f * ml.moon.direction;
    cam.fovYDegrees = 1.2f;
    cam.nearZ = 1.0f;
    const SlotTags tags = test::residentWindow(renderer.atlas(), b, cam.position);
    const shared::ProbeGiConstants constants =
        makeProbeGiConstants(ProbeGiSettings{}, b.settings, b.grid, tags,
                             shared::TimeBlend{0, 0, 0.0f}, cam.position, lighting.lightIrradiance);
    const uint32_t w = 64, h = 64;
    test::renderFrames(renderer, cam, {w, h}, lighting, constants, 1);
    const ImageF sky = renderer.readLayer(Layer::CombinedSsao);

    // The CPU's mask from the same function at each pixel's centre direction (compose's ray).
    const mat4 inv = glm::inverse(cam.projection(1.0f) * cam.view());
    const vec3 m = glm::normalize(ml.moon.direction), s = glm::normalize(ml.sun.direction);
    const float rho = sh::kMoonAngularRadius;
    const float pixel = 2.0f * std::tan(0.5f * float(1.2 * kD2r)) / float(h);
    double excess = 0.0, background = 0.0;
    int predicted = 0, agree = 0, outside = 0, drawn = 0;
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            const vec2 ndc((float(x) + 0.5f) / float(w) * 2.0f - 1.0f,
                           (float(y) + 0.5f) / float(h) * 2.0f - 1.0f);
            const vec4 far = inv * vec4(ndc, 1.0f, 1.0f);
            const vec3 d = glm::normalize(vec3(far) / far.w - cam.position);
            const bool cpu = sh::atmosphereMoonLit(d, m, s, rho) > 0.0f;
            const float g = sky.pixel(x, y)[1];
            const bool gpu = g > 1.0f; // the disc is ~10^4 brighter than the night sky
            predicted += cpu;
            agree += cpu && gpu;
            if (!gpu && !cpu) {
                background += g;
                ++outside;
            }
            if (gpu) {
                excess += g;
                ++drawn;
            }
        }
    background /= std::max(outside, 1);
    std::printf("moon: %d lit pixels predicted, %d drawn, %d agree; background %.3g\n", predicted,
                drawn, agree, background);
    ASSERT_GT(predicted, 200);
    EXPECT_GE(agree, predicted - predicted / 50) << "lit pixels the CPU predicts, GPU missed";
    EXPECT_LE(drawn, predicted + predicted / 50) << "lit pixels the CPU does not predict";
    // The disc's irradiance: its lit fraction of the night's moon through the air towards
    // it (the CPU integral), in green.
    const sh::AtmosphereConstants a = makeAtmosphereConstants(AtmosphereParams{}, m, cam.position);
    const vec3 T = atmosphereTransmittanceTowards(a, cam.position.z * 0.001f, m);
    const double k = 0.5 * (1.0 - double(glm::dot(m, s)));
    const double want = double(kMoonIrradianceTop.y) * k * double(T.y);
    const double got = (excess - background * double(drawn)) * double(pixel) * double(pixel);
    std::printf("moon: disc irradiance %.5f, want %.5f (k %.3f, T %.3f)\n", got, want, k, T.y);
    EXPECT_NEAR(got, want, 0.04 * want);
}
