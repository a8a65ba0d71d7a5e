// Rain wetness in the G-buffer (docs/ssr.md "Wetness"), on the GPU with validation on: under the
// rain weather, a street out in the open is wet (albedo darkened, roughness lowered) while the
// floor under an arcade roof stays dry. The G-buffer's wetness (albedo alpha) and roughness
// (normal alpha) are read back and compared pixel by pixel with the CPU evaluation of the same
// shared formula (shaders/shared/worldao.h) on the world-AO texture's topmost heights.
#include "core/weather.h"
#include "render/world_ao.h"
#include "shaders/shared/worldao.h"

#include "gfx/testing.h"
#include "pass_harness.h"
#include "test_scenes.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace meridian;
using namespace meridian::render;

namespace {

class Wetness : public gfx::testing::GpuTest {};

constexpr float kStreetRoughness = 0.8f;
// The arcade: a roof slab 3 m up over x in [-3, 3], y in [0, 5] (no pillars: the test looks at
// the floor under it, which the slab alone shelters).
const vec3 kRoofLo(-3.0f, 0.0f, 3.0f), kRoofHi(3.0f, 5.0f, 3.3f);

World streetAndArcade() {
    World w;
    Material street = test::greyMaterial(0.5f, "street");
    street.roughness = kStreetRoughness;
    Material roof = test::greyMaterial(0.6f, "roof");
    roof.roughness = 0.9f;
    w.materials = {street, roof};
    w.meshes = {test::planeMesh(60.0f, 0), test::boxMesh(kRoofLo, kRoofHi, 1)};
    w.instances = {{0, mat4(1.0f)}, {1, mat4(1.0f)}};
    return w;
}

} // namespace

TEST_F(Wetness, ExposedStreetIsWetAndTheFloorUnderAnArcadeIsDry) {
    const WeatherState rain = evaluate(loadWeather("rain"), 12.0);
    ASSERT_GT(rain.wetness, 0.5f) << "the rain preset must wet the streets";

    test::GBufferHarness g(ctx(), streetAndArcade());
    g.useWorldAo();
    const VkExtent2D e{192, 144};
    g.prepare(e);
    // Standing in the street south of the arcade at eye height, looking in under its roof.
    Camera cam;
    cam.position = vec3(0.5f, -7.0f, 1.6f);
    cam.target = vec3(0.0f, 3.0f, 0.3f);
    gfx::submitOnce(ctx(), [&](VkCommandBuffer cmd) { g.record(cmd, cam, rain.wetness); });
    const ImageF albedo = g.read(g.gbuffer.albedo); // alpha: wetness (8-bit UNORM)
    const ImageF normal = g.read(g.gbuffer.normal); // alpha: roughness (half float)
    const ImageF position = g.read(g.gbuffer.position);

    int open = 0, sheltered = 0, compared = 0, mismatched = 0;
    for (uint32_t y = 0; y < e.height; ++y)
        for (uint32_t x = 0; x < e.width; ++x) {
            const float* pos = position.pixel(x, y);
            if (pos[3] <= 0.0f) continue;
            const vec3 p(pos[0], pos[1], pos[2]);
            const vec3 n(normal.pixel(x, y)[0], normal.pixel(x, y)[1], normal.pixel(x, y)[2]);
            const float wet = albedo.pixel(x, y)[3];
            const float rough = normal.pixel(x, y)[3];
            // The CPU evaluation of the same formula: every pixel of the frame.
            const float exposure = evaluateRainExposure(g.worldAo, g.worldAoSettings, p);
            const float expected = shared::surfaceWetness(rain.wetness, n.z, exposure);
            ++compared;
            if (std::abs(wet - expected) > 1.5f / 255.0f) ++mismatched;
            if (std::abs(p.z) > 0.01f) continue; // the street only from here on
            // Out in the open, two texels (2 m) clear of the roof's edge: wet.
            if (p.y < kRoofLo.y - 2.0f) {
                ++open;
                EXPECT_NEAR(wet, rain.wetness, 1.5f / 255.0f) << "open street at " << x << "," << y;
                EXPECT_NEAR(rough, shared::wetRoughness(kStreetRoughness, rain.wetness), 2e-3f);
            }
            // Under the roof, two texels inside its edges: dry, with the material's roughness.
            if (p.x > kRoofLo.x + 2.0f && p.x < kRoofHi.x - 2.0f && p.y > kRoofLo.y + 2.0f &&
                p.y < kRoofHi.y - 2.0f) {
                ++sheltered;
                EXPECT_LT(wet, 1.5f / 255.0f) << "floor under the arcade at " << x << "," << y;
                EXPECT_NEAR(rough, kStreetRoughness, 2e-3f);
            }
        }
    EXPECT_GT(open, 200);
    EXPECT_GT(sheltered, 20);
    // Pixels whose position lies on a texel boundary may pick the neighbouring footprint.
    EXPECT_LE(mismatched, compared / 100) << mismatched << " of " << compared;
}

TEST_F(Wetness, WithoutExposureMaskingTheArcadeFloorIsWet) {
    // The masking is what keeps the floor dry: switched off, the same pixels take the rain.
    test::GBufferHarness g(ctx(), streetAndArcade());
    WorldAoSettings settings;
    settings.rainExposure = false;
    g.useWorldAo(settings);
    const VkExtent2D e{192, 144};
    g.prepare(e);
    Camera cam;
    cam.position = vec3(0.5f, -7.0f, 1.6f);
    cam.target = vec3(0.0f, 3.0f, 0.3f);
    gfx::submitOnce(ctx(), [&](VkCommandBuffer cmd) { g.record(cmd, cam, 1.0f); });
    const ImageF albedo = g.read(g.gbuffer.albedo);
    const ImageF position = g.read(g.gbuffer.position);
    int sheltered = 0;
    for (uint32_t y = 0; y < e.height; ++y)
        for (uint32_t x = 0; x < e.width; ++x) {
            const float* pos = position.pixel(x, y);
            if (pos[3] <= 0.0f || std::abs(pos[2]) > 0.01f) continue;
            if (pos[0] > kRoofLo.x + 2.0f && pos[0] < kRoofHi.x - 2.0f &&
                pos[1] > kRoofLo.y + 2.0f && pos[1] < kRoofHi.y - 2.0f) {
                ++sheltered;
                EXPECT_GT(albedo.pixel(x, y)[3], 0.99f);
            }
        }
    EXPECT_GT(sheltered, 20);
}
