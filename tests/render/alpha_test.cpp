// Alpha-masked materials on the GPU (validation on, zero messages): the G-buffer pass discards the
// fragments of a plane whose texture has holes exactly where the CPU's alphaCovers (the same
// shared/alpha.h test the baker's rays use) says the surface is absent, so the ground shows
// through the holes only; the shadow pass lets the sun through the same holes.
#include "render/frame.h"
#include "render/probe_gi.h"

#include "gfx/testing.h"
#include "pass_harness.h"
#include "test_scenes.h"

#include <gtest/gtest.h>

using namespace meridian;
using namespace meridian::render;

namespace {

class Alpha : public gfx::testing::GpuTest {};

// Ground at z = 0 and, at z = 3 over [-5, 5]^2, a plane with an 8 x 8 texture that is transparent
// in a checkerboard of 2 x 2-texel cells (so holes in both halves, both directions).
World planeWithHoles() {
    World w;
    w.materials = {test::greyMaterial(0.5f, "ground"), test::greyMaterial(0.7f, "leaves")};
    w.materials[1].baseColorTexture = 0;
    w.materials[1].alphaCutoff = 0.5f;
    w.materials[1].doubleSided = true;
    Texture t;
    t.width = t.height = 8;
    t.rgba.resize(8 * 8 * 4, 255);
    for (uint32_t y = 0; y < 8; ++y)
        for (uint32_t x = 0; x < 8; ++x)
            if (((x / 2) + (y / 2)) % 2 == 0) t.rgba[(y * 8 + x) * 4 + 3] = 0;
    w.textures.push_back(t);
    Mesh ground = test::planeMesh(20.0f, 0);
    Mesh leaves;
    leaves.positions = {vec3(-5, -5, 3), vec3(5, -5, 3), vec3(5, 5, 3), vec3(-5, 5, 3)};
    leaves.normals.assign(4, vec3(0, 0, 1));
    leaves.tangents.assign(4, vec4(1, 0, 0, 1));
    leaves.uvs = {vec2(0, 0), vec2(1, 0), vec2(1, 1), vec2(0, 1)};
    leaves.indices = {0, 1, 2, 0, 2, 3};
    leaves.material = 1;
    w.meshes = {ground, leaves};
    w.instances = {{0, mat4(1.0f)}, {1, mat4(1.0f)}};
    return w;
}

} // namespace

TEST_F(Alpha, GBufferDiscardsExactlyWhereTheCpuSaysTheSurfaceIsAbsent) {
    const World w = planeWithHoles();
    test::GBufferHarness g(ctx(), w);
    ASSERT_TRUE(g.scene.alphaMasked);
    Camera cam;
    cam.position = vec3(0.0f, -4.0f, 16.0f);
    cam.target = vec3(0.0f, 0.0f, 0.0f);
    const VkExtent2D extent{96, 80};
    g.prepare(extent);
    gfx::submitOnce(ctx(), [&](VkCommandBuffer cmd) { g.record(cmd, cam); });
    const ImageF pos = g.read(g.gbuffer.position);
    int onPlane = 0, throughHoles = 0, checked = 0;
    for (uint32_t y = 0; y < pos.height; ++y)
        for (uint32_t x = 0; x < pos.width; ++x) {
            const float* p = pos.pixel(x, y);
            if (p[3] <= 0.0f) continue;
            const vec3 hit(p[0], p[1], p[2]);
            // Where the camera ray crosses the plane's height.
            const vec3 d = glm::normalize(hit - cam.position);
            const vec3 q = cam.position + d * ((3.0f - cam.position.z) / d.z);
            if (std::abs(q.x) > 4.8f || std::abs(q.y) > 4.8f) continue;
            const vec2 uv = (vec2(q) + 5.0f) / 10.0f;
            // Skip pixels within a quarter texel of a cell edge (bilinear blend of 0 and 1).
            const vec2 f = uv * 4.0f; // cells of 2 texels: 4 per side
            const vec2 e = glm::abs(f - glm::round(f));
            if (e.x < 0.125f || e.y < 0.125f) continue;
            ++checked;
            const bool covered = alphaCovers(w, 1, uv);
            if (covered) {
                EXPECT_NEAR(hit.z, 3.0f, 0.02f) << "pixel " << x << ", " << y;
                ++onPlane;
            } else {
                EXPECT_NEAR(hit.z, 0.0f, 0.02f) << "pixel " << x << ", " << y;
                ++throughHoles;
            }
        }
    EXPECT_GT(onPlane, 200);
    EXPECT_GT(throughHoles, 200);
    EXPECT_GT(checked, 600);
}

// The shadow pass cuts out the same holes: with the sun at 45 degrees from the east the plane's
// shadow falls on the open ground west of it, lit where the light's path crosses a hole and
// shadowed where it crosses the plane (the direct layer against the closed form rho/pi E l.z).
TEST_F(Alpha, ShadowMapsLetTheSunThroughTheHolesOnly) {
    const World w = planeWithHoles();
    const FlatScene flat = flatten(w);
    const vec3 l = glm::normalize(vec3(1.0f, 0.0f, 1.0f)); // towards the sun
    probes::ProbeIrradiance none;
    const probes::Bake b = test::syntheticBake(
        vec2(-32.0f, -32.0f), ivec2(2, 2), 16, 2.0f, [&](ivec2, uint32_t) { return none; },
        [](ivec2) {
            probes::ProbeInfo info;
            info.state = probes::ProbeState::Baked;
            info.z = 1.5f;
            return info;
        });
    FrameSettings settings;
    settings.cascades.mapSize = 512;
    // The maps as the baker makes them (its rays cut alpha-masked surfaces out).
    FrameRenderer renderer = test::frameRenderer(ctx(), w, flat, 16, b.timeCount(), settings);
    Camera cam;
    cam.position = vec3(-16.0f, -9.0f, 9.0f);
    cam.target = vec3(-6.5f, 0.0f, 0.0f);
    const SlotTags tags = test::residentWindow(renderer.atlas(), b, cam.position);
    const vec3 light(2.0f);
    const shared::ProbeGiConstants constants =
        makeProbeGiConstants(ProbeGiSettings{}, b.settings, b.grid, tags,
                             shared::TimeBlend{1, 1, 0.0f}, cam.position, light);
    FrameLighting lighting;
    lighting.lightDirection = l;
    lighting.lightIrradiance = light;
    lighting.sky = {vec3(0.0f), vec3(0.0f), vec3(0.0f), vec3(0.0f), vec3(0.0f), vec3(0.0f)};
    test::renderFrames(renderer, cam, {128, 96}, lighting, constants);
    const ImageF direct = renderer.readLayer(Layer::Direct);
    const ImageF position = renderer.readLayer(Layer::Position);
    const float lit = 0.5f / kPi * light.x * l.z; // the ground's albedo is 0.5
    int litPixels = 0, shadowPixels = 0;
    for (uint32_t y = 0; y < direct.height; ++y)
        for (uint32_t x = 0; x < direct.width; ++x) {
            const float* p = position.pixel(x, y);
            if (p[3] <= 0.0f || p[2] > 0.01f) continue;
            // Where the path to the sun crosses the plane at z = 3.
            const vec3 q = vec3(p[0], p[1], p[2]) + l * (3.0f / l.z);
            if (std::abs(q.x) > 4.6f || std::abs(q.y) > 4.6f || p[0] > -5.2f) continue;
            const vec2 uv = (vec2(q) + 5.0f) / 10.0f;
            const vec2 f = uv * 4.0f;
            const vec2 e = glm::abs(f - glm::round(f));
            if (e.x < 0.15f || e.y < 0.15f) continue; // near a cell edge (texture and PCF blur)
            const bool open = !alphaCovers(w, 1, uv);
            const float got = direct.pixel(x, y)[0];
            if (open) {
                EXPECT_NEAR(got, lit, 0.03f * lit) << "lit ground at " << p[0] << ", " << p[1];
                ++litPixels;
            } else {
                EXPECT_LT(got, 0.02f * lit) << "shadowed ground at " << p[0] << ", " << p[1];
                ++shadowPixels;
            }
        }
    EXPECT_GT(litPixels, 40);
    EXPECT_GT(shadowPixels, 40);
}
