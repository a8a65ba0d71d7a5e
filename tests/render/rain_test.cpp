// GPU rain (validation on, zero messages): the shared integrator on the CPU (terminal speed,
// convergence to the wind), then the compute passes on read-back drop buffers: a drop moves as
// the shared header's formula says over k steps; where the rain map covers a region no drop or
// splash ever appears in it; every collided drop becomes exactly 6 splash droplets at its hit
// point, and the GPU's collisions are the ones the CPU finds with the same test on the read-back
// G-buffer; live drops never exceed the capacity; a seed gives bit-identical buffers; only the
// clusters in the frustum are drawn, and both streak paths draw the same rain; drops in a box's
// shadow (the sun's cascaded shadow maps) lose the main light, those in the sun keep the CPU's
// unshadowed radiance, on both paths.
#include "render/rain_pass.h"

#include "core/error.h"
#include "gfx/testing.h"
#include "pass_harness.h"
#include "test_scenes.h"

#include <glm/gtc/type_ptr.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>

using namespace meridian;
using namespace meridian::render;
namespace sh = meridian::shared;

namespace {

class Rain : public gfx::testing::GpuTest {};

constexpr VkExtent2D kExtent{96, 54};

// A camera in the middle of the centre cluster (16 m clusters: the window is [-16, 32)^2),
// looking north and down at a ground plane.
Camera rainCamera() {
    Camera cam;
    cam.position = vec3(8.0f, 8.0f, 3.0f);
    cam.target = vec3(8.0f, 20.0f, 0.0f);
    return cam;
}

RainInputs rainInputs(float intensity, vec3 wind = vec3(0.0f)) {
    RainInputs in;
    in.camera = rainCamera();
    in.aspect = float(kExtent.width) / float(kExtent.height);
    in.intensity = intensity;
    in.wind = wind;
    in.lightDirection = glm::normalize(vec3(0.3f, -0.4f, 0.8f));
    in.lightIrradiance = vec3(1.0f);
    in.sky = {vec3(0.3f), vec3(0.3f), vec3(0.3f), vec3(0.3f), vec3(0.5f), vec3(0.05f)};
    return in;
}

// Small and quick: 10 m of height, a few thousand drops.
RainSettings smallSettings() {
    RainSettings s;
    s.capacity = 9 * 4096;
    s.above = 6.0f;
    s.below = 4.0f;
    s.density = 0.3f;
    return s;
}

World groundWorld() {
    World w;
    w.materials = {test::greyMaterial(0.4f, "ground")};
    w.meshes = {test::planeMesh(200.0f, 0)};
    w.instances = {{0, mat4(1.0f)}};
    return w;
}

// An RGBA32F "position layer" with no geometry anywhere (w = 0): no collisions.
gfx::Image emptyPositions(gfx::Context& ctx) {
    gfx::Image img = gfx::createImage(ctx, {.format = VK_FORMAT_R32G32B32A32_SFLOAT,
                                            .width = kExtent.width,
                                            .height = kExtent.height,
                                            .usage = VK_IMAGE_USAGE_SAMPLED_BIT,
                                            .name = "no positions"});
    std::vector<float> zeros(size_t(kExtent.width) * kExtent.height * 4, 0.0f);
    gfx::uploadImage(ctx, img, zeros.data(), zeros.size() * sizeof(float),
                     VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    return img;
}

void step(gfx::Context& ctx, RainSimulatePass& pass, const RainInputs& in,
          const gfx::Image& positions) {
    gfx::submitOnce(ctx, [&](VkCommandBuffer cmd) { record(cmd, pass, in, positions); });
}

bool sameKey(const sh::RainDrop& a, const sh::RainDrop& b) {
    return a.id == b.id && a.flags == b.flags;
}
bool keyLess(const sh::RainDrop& a, const sh::RainDrop& b) {
    return a.id != b.id ? a.id < b.id : a.flags < b.flags;
}
std::vector<sh::RainDrop> sorted(std::vector<sh::RainDrop> v) {
    std::sort(v.begin(), v.end(), keyLess);
    return v;
}

// A ground plane's G-buffer under the rain camera.
struct GroundRig {
    World world = groundWorld();
    test::GBufferHarness g;
    explicit GroundRig(gfx::Context& ctx) : g(ctx, world) {
        g.prepare(kExtent);
        gfx::submitOnce(ctx, [&](VkCommandBuffer cmd) { g.record(cmd, rainCamera()); });
    }
};

} // namespace

TEST(RainMath, TerminalSpeedAndWind) {
    // 1 mm radius: Gunn & Kinzer measured 6.5 m/s; the sphere drag model gives ~6.6.
    const float m = sh::rainMassOfRadius(1e-3f);
    EXPECT_NEAR(sh::rainRadiusOfMass(m), 1e-3f, 1e-8f);
    const float vt = sh::rainTerminalSpeed(m, 9.81f);
    EXPECT_GT(vt, 6.0f);
    EXPECT_LT(vt, 7.2f);
    // Integrated from rest in a wind, the drop ends up moving with the air and falling at v_t.
    const vec3 wind(3.0f, -1.0f, 0.0f);
    vec3 v(0.0f), p(0.0f);
    for (int i = 0; i < 600; ++i) {
        v = sh::rainStepVelocity(v, m, wind, 9.81f, 1.0f / 60.0f);
        p = sh::rainStepPosition(p, v, 1.0f / 60.0f);
    }
    EXPECT_NEAR(v.x, wind.x, 1e-3f);
    EXPECT_NEAR(v.y, wind.y, 1e-3f);
    EXPECT_NEAR(v.z, -vt, 1e-3f);
    EXPECT_LT(p.z, -50.0f);
    // Spawn randoms: combined entries stay in [0, 1).
    const vec4 r =
        sh::rainCombineRandom(vec4(0.9f, 0.1f, 0.5f, 0.99f), vec4(0.3f, 0.2f, 0.5f, 0.5f));
    for (int k = 0; k < 4; ++k) {
        EXPECT_GE(r[k], 0.0f);
        EXPECT_LT(r[k], 1.0f);
    }
    EXPECT_NEAR(r.x, 0.2f, 1e-6f);
}

TEST(RainMath, SettingsAreValidated) {
    RainSettings s;
    EXPECT_NO_THROW(validate(s));
    s.capacity = 3;
    EXPECT_THROW(validate(s), Error);
    s = {};
    s.randomCount = 1000;
    EXPECT_THROW(validate(s), Error);
    s = {};
    s.timeStep = 0.0f;
    EXPECT_THROW(validate(s), Error);
    EXPECT_THROW(parseRainRenderPath("sprites"), Error);
    EXPECT_EQ(parseRainRenderPath("gs"), RainRenderPath::GeometryShader);
}

TEST_F(Rain, DropsMoveAsTheSharedIntegratorSays) {
    gfx::Context& c = ctx();
    RainSimulatePass pass = createRainSimulatePass(c, smallSettings());
    gfx::Image none = emptyPositions(c);
    const vec3 wind(2.0f, 1.0f, 0.0f);
    step(c, pass, rainInputs(1.0f, wind), none); // fills the window
    const std::vector<sh::RainDrop> start = readRainDrops(c, pass);
    ASSERT_GT(start.size(), 1000u);
    const int k = 12;
    for (int i = 0; i < k; ++i) step(c, pass, rainInputs(0.0f, wind), none); // no new drops
    const std::vector<sh::RainDrop> end = sorted(readRainDrops(c, pass));

    const RainSettings& s = pass.settings;
    const Camera cam = rainCamera();
    const vec2 origin = sh::rainWindowOrigin(cam.position, s.clusterSize);
    const float bottom = cam.position.z - s.below;
    size_t expectedAlive = 0, compared = 0;
    float worst = 0.0f;
    for (const sh::RainDrop& d0 : start) {
        vec3 p = d0.position, v = d0.velocity;
        bool alive = true;
        for (int i = 0; i < k && alive; ++i) {
            v = sh::rainStepVelocity(v, d0.mass, wind, 9.81f, s.timeStep);
            p = sh::rainStepPosition(p, v, s.timeStep);
            alive = sh::rainClusterOf(p, origin, s.clusterSize) >= 0 && p.z >= bottom;
        }
        if (!alive) continue;
        ++expectedAlive;
        auto it = std::lower_bound(end.begin(), end.end(), d0, keyLess);
        if (it == end.end() || !sameKey(*it, d0)) continue; // a borderline exit, counted below
        ++compared;
        worst = std::max(worst, glm::length(it->position - p));
        EXPECT_NEAR(glm::length(it->velocity - v), 0.0f, 1e-3f);
        EXPECT_EQ(it->mass, d0.mass);
    }
    EXPECT_LT(worst, 1e-3f) << "metres between the GPU drop and the CPU formula after " << k
                            << " steps";
    EXPECT_GT(compared, 500u);
    // The GPU kept the same drops (up to float ties exactly on a window boundary).
    EXPECT_LE(std::max(end.size(), compared) - std::min(end.size(), compared), 2u);
    EXPECT_LE(expectedAlive - compared, 2u);
    gfx::destroyImage(c, none);
    destroy(c, pass);
}

TEST_F(Rain, NoDropOrSplashEverAppearsUnderCover) {
    gfx::Context& c = ctx();
    GroundRig rig(c);
    // The rain map: open ground (z = 0) over the window, with a region covered by a roof far above
    // the clusters' top, 8 x 10 m, right in front of the camera.
    HeightField map;
    map.width = 96;
    map.height = 96;
    map.origin = vec2(-16.0f);
    map.texelSize = 0.5f;
    map.heights.assign(size_t(map.width) * map.height, 0.0f);
    const vec2 lo(4.0f, 10.0f), hi(12.0f, 20.0f);
    for (uint32_t y = 0; y < map.height; ++y)
        for (uint32_t x = 0; x < map.width; ++x) {
            const vec2 t = map.texelCenter(int(x), int(y));
            if (t.x > lo.x && t.x < hi.x && t.y > lo.y && t.y < hi.y)
                map.heights[size_t(y) * map.width + x] = 1000.0f;
        }
    RainSimulatePass pass = createRainSimulatePass(c, smallSettings(), &map);
    const RainInputs in = rainInputs(1.0f, vec3(3.0f, 2.0f, 0.0f)); // blown towards the roof
    uint32_t collided = 0, masked = 0, outside = 0, splashes = 0;
    for (int f = 0; f < 30; ++f) {
        step(c, pass, in, rig.g.gbuffer.position);
        const RainStats st = rainStats(pass);
        collided += st.collided;
        masked += st.masked;
        for (const sh::RainDrop& d : readRainDrops(c, pass)) {
            const ivec2 t = sh::rainMapTexel(vec2(d.position), map.origin, map.texelSize);
            const vec2 centre = map.texelCenter(t.x, t.y);
            const bool inside =
                centre.x > lo.x && centre.x < hi.x && centre.y > lo.y && centre.y < hi.y;
            ASSERT_FALSE(inside) << (sh::rainIsSplash(d) ? "splash" : "drop") << " at "
                                 << d.position.x << ", " << d.position.y << ", " << d.position.z
                                 << " in frame " << f;
            ++outside;
            splashes += sh::rainIsSplash(d) ? 1 : 0;
        }
    }
    EXPECT_GT(masked, 100u);   // spawns under the roof were refused
    EXPECT_GT(collided, 10u);  // drops hit the ground around it
    EXPECT_GT(splashes, 60u);  // and splashed
    EXPECT_GT(outside, 1000u); // rain all around
    destroy(c, pass);
}

TEST_F(Rain, EveryCollisionMakesSixSplashesWhereTheCpuFindsIt) {
    gfx::Context& c = ctx();
    GroundRig rig(c);
    RainSimulatePass pass = createRainSimulatePass(c, smallSettings());
    const RainInputs in = rainInputs(1.0f);
    const std::vector<float> pos = gfx::readImageFloat(c, rig.g.gbuffer.position);
    const RainSettings& s = pass.settings;
    const vec3 cam = in.camera.position;
    const vec2 origin = sh::rainWindowOrigin(cam, s.clusterSize);
    const mat4 viewProj = in.camera.projection(in.aspect) * in.camera.view();
    const vec2 size(float(kExtent.width), float(kExtent.height));
    auto surface = [&](ivec2 px) {
        return glm::make_vec4(&pos[(size_t(px.y) * kExtent.width + size_t(px.x)) * 4]);
    };

    step(c, pass, in, rig.g.gbuffer.position);
    uint32_t totalCollisions = 0, cpuMismatches = 0, cpuCollisions = 0;
    for (int f = 0; f < 12; ++f) {
        const std::vector<sh::RainDrop> before = readRainDrops(c, pass);
        step(c, pass, in, rig.g.gbuffer.position);
        const std::vector<sh::RainDrop> after = readRainDrops(c, pass);
        const RainStats st = rainStats(pass);
        EXPECT_EQ(st.overflow, 0u);

        // Newborn droplets: life exactly the splash life, grouped by parent.
        std::map<uint32_t, std::vector<sh::RainDrop>> fans;
        for (const sh::RainDrop& d : after)
            if (sh::rainIsSplash(d) && d.life == s.splashLife) fans[d.id].push_back(d);
        EXPECT_EQ(fans.size(), st.collided);
        EXPECT_EQ(st.splashes, 6u * st.collided);
        std::map<uint32_t, const sh::RainDrop*> parents;
        for (const sh::RainDrop& d : before)
            if (!sh::rainIsSplash(d)) parents[d.id] = &d;
        std::map<uint32_t, bool> stillDrops;
        for (const sh::RainDrop& d : after)
            if (!sh::rainIsSplash(d)) stillDrops[d.id] = true;
        for (const auto& [id, fan] : fans) {
            ASSERT_EQ(fan.size(), 6u) << "splash of drop " << id;
            uint32_t indices = 0;
            for (const sh::RainDrop& d : fan) {
                indices |= 1u << ((d.flags >> 1) & 7u);
                EXPECT_EQ(d.position, fan[0].position);
                EXPECT_NEAR(d.position.z, 0.01f, 1e-3f); // on the ground plane, lifted 1 cm
            }
            EXPECT_EQ(indices, 0x3fu); // droplets 0..5
            ASSERT_TRUE(parents.count(id)) << "a splash without a parent drop";
            EXPECT_FALSE(stillDrops.count(id)) << "a collided drop lived on";
        }

        // The CPU, with the shared functions on the read-back G-buffer, finds the same hits.
        for (const sh::RainDrop& d : before) {
            if (sh::rainIsSplash(d)) continue;
            const vec3 v1 = sh::rainStepVelocity(d.velocity, d.mass, in.wind, 9.81f, s.timeStep);
            const vec3 p1 = sh::rainStepPosition(d.position, v1, s.timeStep);
            if (sh::rainClusterOf(p1, origin, s.clusterSize) < 0 || p1.z < cam.z - s.below)
                continue;
            const ivec2 px1 = sh::rainPixelOfClip(viewProj * vec4(p1, 1.0f), size);
            bool hit = false;
            if (px1.x >= 0) {
                const vec4 s1 = surface(px1);
                const float thick =
                    std::max(s.collisionThickness, 2.0f * glm::length(v1) * s.timeStep);
                if (sh::rainBehind(glm::distance(p1, cam), s1.w, thick)) {
                    const ivec2 px0 = sh::rainPixelOfClip(viewProj * vec4(d.position, 1.0f), size);
                    hit = px0.x < 0 ||
                          sh::rainInFront(glm::distance(d.position, cam), surface(px0).w);
                    hit = hit && sh::rainClusterOf(vec3(s1), origin, s.clusterSize) >= 0;
                }
            }
            cpuCollisions += hit ? 1 : 0;
            if (hit != (fans.count(d.id) > 0)) ++cpuMismatches;
        }
        totalCollisions += st.collided;
    }
    EXPECT_GT(totalCollisions, 20u);
    EXPECT_LE(cpuMismatches, std::max(1u, cpuCollisions / 100)) // float ties on a boundary only
        << cpuCollisions << " CPU collisions";
    destroy(c, pass);
}

TEST_F(Rain, LiveDropsNeverExceedTheCapacity) {
    gfx::Context& c = ctx();
    GroundRig rig(c);
    RainSettings s = smallSettings();
    s.capacity = 9 * 300;
    s.density = 2.0f; // ~5000 drops per cluster wanted, 300 room
    RainSimulatePass pass = createRainSimulatePass(c, s);
    uint32_t overflow = 0;
    for (int f = 0; f < 8; ++f) {
        step(c, pass, rainInputs(1.0f), rig.g.gbuffer.position);
        const std::vector<uint32_t> words = gfx::readBufferAs<uint32_t>(c, pass.counters);
        for (int k = 0; k < 9; ++k)
            EXPECT_LE(words[size_t(sh::kRainLiveBase + int(pass.current) * 16 + k)], 300u);
        const RainStats st = rainStats(pass);
        EXPECT_LE(st.simulated, s.capacity);
        EXPECT_EQ(readRainDrops(c, pass).size(), st.simulated);
        // The indirect draws carry the clamped counts.
        for (int k = 0; k < 9; ++k) {
            EXPECT_EQ(words[size_t(sh::kRainDrawInstBase + 4 * k + 1)], st.perCluster[size_t(k)]);
            EXPECT_EQ(words[size_t(sh::kRainDrawPointBase + 4 * k)], st.perCluster[size_t(k)]);
        }
        overflow += st.overflow;
    }
    EXPECT_GT(overflow, 1000u); // the test did push past the capacity
    destroy(c, pass);
}

TEST_F(Rain, DeterministicForASeed) {
    gfx::Context& c = ctx();
    GroundRig rig(c);
    auto run = [&](uint32_t seed) {
        RainSettings s = smallSettings();
        s.seed = seed;
        RainSimulatePass pass = createRainSimulatePass(c, s);
        for (int f = 0; f < 20; ++f)
            step(c, pass, rainInputs(1.0f, vec3(1.5f, 0.5f, 0.0f)), rig.g.gbuffer.position);
        std::vector<sh::RainDrop> drops = sorted(readRainDrops(c, pass));
        const RainStats st = rainStats(pass);
        destroy(c, pass);
        EXPECT_GT(st.collided + st.splashes, 0u);
        return drops;
    };
    const auto a = run(7), b = run(7), other = run(8);
    ASSERT_EQ(a.size(), b.size());
    ASSERT_GT(a.size(), 1000u);
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(sh::RainDrop)), 0)
        << "read-back buffers differ between two runs of the same seed";
    const bool differs = a.size() != other.size() ||
                         std::memcmp(a.data(), other.data(), a.size() * sizeof(sh::RainDrop)) != 0;
    EXPECT_TRUE(differs) << "another seed gave the same rain";
}

TEST_F(Rain, OnlyClustersInTheFrustumAreDrawnAndBothPathsAgree) {
    gfx::Context& c = ctx();
    GroundRig rig(c);
    std::vector<ImageF> images;
    for (RainRenderPath path : {RainRenderPath::GeometryShader, RainRenderPath::Instanced}) {
        RainSettings s = smallSettings();
        s.path = path;
        s.density = 1.0f;
        RainSimulatePass pass = createRainSimulatePass(c, s);
        RainDrawPass draw = createRainDrawPass(c, s);
        EXPECT_EQ(draw.path, path == RainRenderPath::GeometryShader && !c.features.geometryShader
                                 ? RainRenderPath::Instanced
                                 : path);
        resize(c, pass, kExtent);
        resize(c, draw, kExtent);
        const RainInputs in = rainInputs(1.0f);
        gfx::submitOnce(c, [&](VkCommandBuffer cmd) {
            record(cmd, pass, in, rig.g.gbuffer.position);
            record(cmd, draw, pass, rig.g.gbuffer.depth);
        });
        // Looking north from the middle of the centre cluster: the south row is behind.
        EXPECT_FALSE(pass.visible[0] || pass.visible[1] || pass.visible[2]);
        EXPECT_TRUE(pass.visible[4] && pass.visible[7]);
        const RainStats st = rainStats(pass);
        EXPECT_GT(st.simulated, 0u);
        EXPECT_LT(st.drawn, st.simulated);
        EXPECT_GT(st.drawn, 0u);
        EXPECT_LE(st.clustersDrawn, 6u);
        images.push_back(rig.g.read(draw.target));
        destroy(c, draw);
        destroy(c, pass);
    }
    // The same drops (same seed) drawn both ways: the same coverage, up to the GS's culling of
    // quads that are off screen anyway.
    double covA = 0.0, covB = 0.0, diff = 0.0;
    for (size_t i = 3; i < images[0].rgba.size(); i += 4) {
        covA += images[0].rgba[i];
        covB += images[1].rgba[i];
        diff += std::abs(images[0].rgba[i] - images[1].rgba[i]);
    }
    EXPECT_GT(covA, 1.0);
    EXPECT_NEAR(covA, covB, 1e-3 * covB + 1e-3);
    EXPECT_LT(diff, 1e-3 * covB + 1e-3);
}

TEST_F(Rain, DropsInABoxsShadowLoseTheMainLight) {
    // A slab above the rain window over everything east of x = 8 (the camera's plane: the right
    // half of the screen), lit from the south and above: the light's ray from any drop keeps its
    // x, so the drops right of the screen's centre are in the slab's shadow and those left of it
    // in the sun, whatever their depth. The G-buffer is the ground's alone (the slab casts
    // shadows, it is not in view). Sky off: the drops show the main light only, so a pixel's
    // rgb / a (premultiplied, no fog) is the drops' rainRadiance, which the CPU evaluates along
    // the pixel's ray.
    gfx::Context& c = ctx();
    GroundRig rig(c);
    World slab;
    slab.materials = {test::greyMaterial(0.5f, "slab")};
    slab.meshes = {test::boxMesh(vec3(8.0f, -60.0f, 10.0f), vec3(80.0f, 80.0f, 11.0f), 0)};
    slab.instances = {{0, mat4(1.0f)}};
    const FlatScene flat = flatten(slab);
    SceneGpu scene = createSceneGpu(c, slab, flat);
    ShadowPass shadows = createShadowPass(c, 1024);

    RainInputs in = rainInputs(1.0f);
    in.sky = {};
    in.lightDirection = glm::normalize(vec3(0.0f, -0.3f, 1.0f));
    in.lightIrradiance = vec3(10.0f);
    const Cascades cascades =
        fitCascades(in.camera, in.aspect, in.lightDirection, scene.bounds, CascadeSettings{});
    const mat4 invViewProj = glm::inverse(in.camera.projection(in.aspect) * in.camera.view());
    // The main-light radiance of a drop seen through pixel (x, y) in full sun.
    auto sunlit = [&](int x, int y) {
        const vec2 ndc((float(x) + 0.5f) / float(kExtent.width) * 2.0f - 1.0f,
                       (float(y) + 0.5f) / float(kExtent.height) * 2.0f - 1.0f);
        const vec4 p = invViewProj * vec4(ndc, 0.5f, 1.0f);
        const vec3 v = glm::normalize(vec3(p) / p.w - in.camera.position);
        return sh::rainRadiance(v, in.lightDirection, in.lightIrradiance, vec3(0.0f), 1.0f, 1.0f).y;
    };

    for (RainRenderPath path : {RainRenderPath::GeometryShader, RainRenderPath::Instanced}) {
        for (bool withShadows : {true, false}) {
            SCOPED_TRACE(std::string(rainRenderPathName(path)) +
                         (withShadows ? ", shadows" : ", no shadows"));
            RainSettings s = smallSettings();
            s.capacity = 9 * 16384;
            s.density = 3.0f;
            s.dropWidth = 0.03f; // more covered pixels
            s.skyWeight = 0.0f;
            s.path = path;
            RainSimulatePass pass = createRainSimulatePass(c, s);
            RainDrawPass draw = createRainDrawPass(c, s);
            resize(c, pass, kExtent);
            resize(c, draw, kExtent);
            RainInputs frame = in;
            frame.shadows = withShadows ? &shadows : nullptr;
            frame.cascades = withShadows ? &cascades : nullptr;
            gfx::submitOnce(c, [&](VkCommandBuffer cmd) {
                record(cmd, shadows, scene, cascades);
                record(cmd, pass, frame, rig.g.gbuffer.position);
                record(cmd, draw, pass, rig.g.gbuffer.depth);
            });
            EXPECT_EQ(rainStats(pass).overflow, 0u);
            const ImageF img = rig.g.read(draw.target);
            // Left (sun) and right (shadow) of the centre column, 8 pixels clear of it (the
            // shadow map's texels and the streaks' one-pixel widening blur the edge).
            int litN = 0, shadeN = 0;
            double litSum = 0.0, shadeSum = 0.0, litWorst = 0.0, shadeMost = 0.0;
            const int mid = int(kExtent.width) / 2;
            for (int y = 0; y < int(kExtent.height); ++y)
                for (int x = 0; x < int(kExtent.width); ++x) {
                    if (std::abs(x + 0.5f - float(mid)) < 8.0f) continue;
                    const float* px = &img.rgba[(size_t(y) * kExtent.width + size_t(x)) * 4];
                    if (px[3] < 0.02f) continue;
                    const double ratio = double(px[1] / px[3]) / double(sunlit(x, y));
                    if (x < mid) {
                        ++litN;
                        litSum += ratio;
                        litWorst = std::max(litWorst, std::abs(ratio - 1.0));
                    } else {
                        ++shadeN;
                        shadeSum += ratio;
                        shadeMost = std::max(shadeMost, ratio);
                    }
                }
            ASSERT_GT(litN, 100);
            ASSERT_GT(shadeN, 100);
            const double lit = litSum / litN, shade = shadeSum / shadeN;
            std::printf("[%s%s] sun side: %d px, mean %.4f of the CPU radiance, worst %.4f off; "
                        "shadow side: %d px, mean %.4f, most %.4f\n",
                        rainRenderPathName(path), withShadows ? "" : ", no shadows", litN, lit,
                        litWorst, shadeN, shade, shadeMost);
            // Drops in the sun: the unshadowed CPU radiance (up to the streak's length: a drop's
            // own direction differs from its pixels' by a few degrees near the camera).
            EXPECT_NEAR(lit, 1.0, 0.03);
            EXPECT_LT(litWorst, 0.15);
            if (withShadows) {
                EXPECT_LT(shade, 0.02) << "main light on drops in the slab's shadow";
                EXPECT_LT(shadeMost, 0.1);
            } else {
                EXPECT_NEAR(shade, 1.0, 0.03) << "without shadow maps every drop is in the sun";
            }
            destroy(c, draw);
            destroy(c, pass);
        }
    }
    destroy(c, shadows);
    destroy(c, scene);
}
