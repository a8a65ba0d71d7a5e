// Height layers on the GPU (docs/renderer.md, "Height layers"): a gallery slab over an arcade
// floor, a bake whose columns under the slab hold two probes (the gallery's, layer 0, and the
// arcade's, layer 1). The indirect layer read back at every pixel equals the CPU evaluation of the
// same shared kernel, and, against the values the probes were given (not the kernel): a pixel on
// the gallery takes the gallery's probe, a pixel on the floor under it the arcade's. The sky layer
// equals the CPU's too: layer 0 carries sky sets (SKYS), the layer-1 probes none (their sky scale
// is -1, docs/bake-format.md "LAYR"), so the probe sky picks the same layer as the GI and falls
// back to the world AO on the arcade floor.
#include "render/frame.h"
#include "render/probe_gi.h"
#include "render/probe_gi_reference.h"

#include "gfx/testing.h"
#include "test_scenes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

using namespace meridian;
using namespace meridian::render;

namespace {

class ProbeLayers : public gfx::testing::GpuTest {};

constexpr float kSlabHalf = 8.0f, kSlabBottom = 3.7f, kSlabTop = 4.0f;
const vec3 kGallery(0.8f, 0.25f, 0.1f); // layer 0 under the slab: on the gallery
const vec3 kArcade(0.15f, 0.7f, 0.2f);  // layer 1 under the slab: the arcade floor
const vec3 kCourt(0.1f, 0.2f, 0.9f);    // layer 0 elsewhere: the open ground
const vec3 kSkySet(0.55f, 0.6f, 0.65f); // every layer-0 probe's sky set

bool underSlab(vec2 c) {
    return std::abs(c.x) < kSlabHalf && std::abs(c.y) < kSlabHalf;
}

probes::ProbeIrradiance uniform(vec3 e) {
    probes::ProbeIrradiance p;
    for (vec3& b : p.basis) b = e;
    return p;
}

// 2 x 2 sectors of 8 x 8 columns of 2 m from (-16, -16); layer 1 under the slab.
probes::Bake galleryBake() {
    const vec2 origin(-16.0f);
    auto centre = [&](ivec2 col) { return origin + (vec2(col) + 0.5f) * 2.0f; };
    probes::Bake b = test::syntheticBake(
        origin, ivec2(2, 2), 8, 2.0f,
        [&](ivec2 col, uint32_t) { return uniform(underSlab(centre(col)) ? kGallery : kCourt); },
        [&](ivec2 col) {
            probes::ProbeInfo info;
            info.state = probes::ProbeState::Baked;
            info.z = underSlab(centre(col)) ? kSlabTop + 1.5f : 1.5f;
            return info;
        });
    b.settings.layers = 2;
    test::addSkySets(b, [](ivec2) { return uniform(kSkySet); });
    const uint32_t n = 8, times = b.timeCount();
    const std::vector<probes::ProbeIrradiance> arcade(times, uniform(kArcade));
    for (probes::Sector& s : b.sectors) {
        probes::Sector layer;
        layer.index = s.index;
        layer.texture.assign(s.texture.size(), 0);
        layer.probes.assign(s.probes.size(), probes::ProbeInfo{});
        layer.scales.assign(s.scales.size(), 0.0f);
        bool any = false;
        for (uint32_t v = 0; v < n; ++v)
            for (uint32_t u = 0; u < n; ++u) {
                const ivec2 col = s.index * int(n) + ivec2(int(u), int(v));
                if (!underSlab(centre(col))) continue;
                layer.probes[v * n + u] = probes::ProbeInfo{1.5f, probes::ProbeState::Baked, 0, 0};
                probes::encodeProbe(layer, n, u, v, arcade.data(), times);
                any = true;
            }
        if (any) s.layers.push_back(std::move(layer));
    }
    return b;
}

} // namespace

TEST_F(ProbeLayers, GalleryAndArcadeMatchTheCpuAndTheirOwnProbes) {
    World world;
    world.materials = {test::greyMaterial(0.6f, "ground"), test::greyMaterial(0.8f, "slab")};
    world.meshes = {test::planeMesh(120.0f, 0),
                    test::boxMesh(vec3(-kSlabHalf, -kSlabHalf, kSlabBottom),
                                  vec3(kSlabHalf, kSlabHalf, kSlabTop), 1)};
    world.instances = {{0, mat4(1.0f)}, {1, mat4(1.0f)}};
    const FlatScene flat = flatten(world);
    const probes::Bake b = galleryBake();
    ASSERT_EQ(b.sectors.size(), 4u);
    for (const probes::Sector& s : b.sectors) ASSERT_EQ(s.layers.size(), 1u);

    FrameSettings settings;
    settings.cascades.mapSize = 256;
    FrameRenderer renderer = test::frameRenderer(ctx(), world, flat, 8, b.timeCount(), settings, 2);
    // From the south, a little above the gallery: its top and the floor under it are both seen.
    Camera cam;
    cam.position = vec3(0.0f, -22.0f, 5.5f);
    cam.target = vec3(0.0f, 0.0f, 2.0f);
    const SlotTags tags = test::residentWindow(renderer.atlas(), b, cam.position);
    ProbeGiSettings gi;
    gi.distanceFadeStart = 60.0f; // no camera fade: the values are the probes' own
    gi.distanceFadeEnd = 80.0f;
    const shared::TimeBlend blend = probes::blendTimes(b.settings.times, 12.0);
    const vec3 light(1.5f, 1.4f, 1.3f);
    const shared::ProbeGiConstants constants =
        makeProbeGiConstants(gi, b.settings, b.grid, tags, blend, cam.position, light);
    EXPECT_EQ(constants.light.w, 2.0f); // K (camera.w is the basis)
    FrameLighting lighting;
    lighting.lightDirection = glm::normalize(vec3(0.3f, -0.4f, 0.8f));
    lighting.lightIrradiance = light;
    lighting.sky = {vec3(0.5f, 0.6f, 0.7f),  vec3(0.4f, 0.5f, 0.6f), vec3(0.45f, 0.5f, 0.65f),
                    vec3(0.35f, 0.4f, 0.5f), vec3(0.9f, 1.0f, 1.2f), vec3(0.05f)};
    test::renderFrames(renderer, cam, {96, 64}, lighting, constants);

    const ImageF indirect = renderer.readLayer(Layer::Indirect);
    const ImageF sky = renderer.readLayer(Layer::Sky);
    const ImageF position = renderer.readLayer(Layer::Position);
    const ImageF normal = renderer.readLayer(Layer::Normal);
    const ImageF albedo = renderer.readLayer(Layer::Albedo);
    int compared = 0, onGallery = 0, underGallery = 0;
    for (uint32_t y = 0; y < indirect.height; ++y)
        for (uint32_t x = 0; x < indirect.width; ++x) {
            const float* pos = position.pixel(x, y);
            if (pos[3] <= 0.0f) continue;
            const vec3 p(pos[0], pos[1], pos[2]);
            const vec3 n = glm::normalize(
                vec3(normal.pixel(x, y)[0], normal.pixel(x, y)[1], normal.pixel(x, y)[2]));
            const vec3 a(albedo.pixel(x, y)[0], albedo.pixel(x, y)[1], albedo.pixel(x, y)[2]);
            const float* got = indirect.pixel(x, y);
            const vec3 cpu = evaluateProbeGi(renderer.atlas().cpu, constants, p, n, a);
            for (int c = 0; c < 3; ++c)
                EXPECT_LE(std::abs(got[c] - cpu[c]), 1.0f / 255.0f) << x << "," << y << " " << c;
            const vec3 cpuSky =
                a / kPi *
                evaluateSkyLight(renderer.atlas().cpu, constants, renderer.worldAo(),
                                 settings.worldAo, lighting.sky, p, n);
            for (int c = 0; c < 3; ++c)
                EXPECT_LE(std::abs(sky.pixel(x, y)[c] - cpuSky[c]), 1.0f / 255.0f)
                    << "sky at " << x << "," << y << " " << c;
            ++compared;
            // Well inside the slab's footprint all 4 columns hold both layers.
            if (!(std::abs(p.x) < kSlabHalf - 2.0f && std::abs(p.y) < kSlabHalf - 2.0f)) continue;
            const bool top = std::abs(p.z - kSlabTop) < 0.05f && n.z > 0.9f;
            const bool floor = std::abs(p.z) < 0.05f && n.z > 0.9f;
            if (!top && !floor) continue;
            // Uniform basis values reconstruct to themselves; 8-bit encoding: 0.6 % of the top.
            const vec3 want = a / kPi * (top ? kGallery : kArcade) * light;
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(got[c], want[c], 0.01f * std::max(want.x, std::max(want.y, want.z)))
                    << (top ? "gallery" : "arcade floor") << " pixel " << x << "," << y;
            EXPECT_GT(got[3], 0.99f);
            // The probe sky of the same layer: the gallery's sky sets, none on the arcade floor.
            const shared::ProbeSkySample ps = evaluateProbeSky(
                renderer.atlas().cpu, constants, renderer.worldAo(), settings.worldAo, p, n);
            if (top) {
                EXPECT_GT(ps.confidence, 0.99f) << "gallery pixel " << x << "," << y;
                for (int c = 0; c < 3; ++c) EXPECT_NEAR(ps.sky[c], kSkySet[c], 0.01f);
            } else {
                EXPECT_EQ(ps.confidence, 0.0f) << "arcade-floor pixel " << x << "," << y;
            }
            (top ? onGallery : underGallery) += 1;
        }
    EXPECT_GT(compared, 96 * 64 / 2);
    EXPECT_GT(onGallery, 20) << "too few gallery pixels to test";
    EXPECT_GT(underGallery, 20) << "too few arcade-floor pixels to test";
    RecordProperty("gallery_pixels", std::to_string(onGallery));
    RecordProperty("arcade_pixels", std::to_string(underGallery));
}
