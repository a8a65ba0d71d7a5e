// The frame on the GPU against the formulas: the indirect layer read back at every pixel equals
// the CPU evaluation of the same shared header with the same probe data and blending (within
// 1/255), so does the sky layer (the probes' sky sets de-normalized by the ambient cube, world AO
// beyond them: shaders/shared/probe_sky.h), and a closed-form scene (a lit plane and a wall)
// renders its direct, sky and indirect layers within 2% of the analytic values.
#include "render/frame.h"
#include "render/probe_gi.h"
#include "render/probe_gi_reference.h"
#include "shaders/shared/basis.h"
#include "shaders/shared/sky.h"

#include "gfx/testing.h"
#include "test_scenes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

using namespace meridian;
using namespace meridian::render;

namespace {

class Frame : public gfx::testing::GpuTest {};

// A deterministic pseudo-random value in [0, 1) per integer triple.
float hash01(int a, int b, int c) {
    uint32_t h = uint32_t(a) * 73856093u ^ uint32_t(b) * 19349663u ^ uint32_t(c) * 83492791u;
    h ^= h >> 13;
    h *= 0x5bd1e995u;
    h ^= h >> 15;
    return float(h & 0xffffff) / float(0x1000000);
}

// Boxes of several heights on a plane: many normals, heights and occluders.
World blocks() {
    World w;
    w.materials = {test::greyMaterial(0.6f, "ground"), test::greyMaterial(0.8f, "block")};
    w.meshes.push_back(test::planeMesh(120.0f, 0));
    w.instances.push_back({0, mat4(1.0f)});
    for (int i = 0; i < 6; ++i) {
        const float x = -18.0f + 7.0f * float(i);
        const float h = 2.0f + 1.7f * float(i);
        w.meshes.push_back(test::boxMesh(vec3(x, 4.0f + float(i % 3), 0.0f),
                                         vec3(x + 4.0f, 9.0f + float(i % 3), h), 1));
        w.instances.push_back({uint32_t(w.meshes.size() - 1), mat4(1.0f)});
    }
    return w;
}

} // namespace

TEST_F(Frame, IndirectAndSkyLayersMatchTheCpuEvaluation) {
    const World world = blocks();
    const FlatScene flat = flatten(world);
    // 4 x 4 probes of 2 m per sector (8 m sectors), so that the 5 x 5 window's edge and several
    // sectors are in view; a few probes are empty and heights vary.
    probes::Bake b = test::syntheticBake(
        vec2(-48.0f, -48.0f), ivec2(12, 12), 4, 2.0f,
        [](ivec2 col, uint32_t t) {
            probes::ProbeIrradiance p;
            for (int k = 0; k < 4; ++k)
                p.basis[size_t(k)] = vec3(0.9f * hash01(col.x, col.y, int(t) * 8 + k),
                                          0.7f * hash01(col.y, int(t) * 8 + k, col.x),
                                          0.5f * hash01(int(t) * 8 + k, col.x, col.y));
            return p;
        },
        [](ivec2 col) {
            probes::ProbeInfo info;
            info.state = hash01(col.x, col.y, 99) < 0.1f ? probes::ProbeState::Empty
                                                         : probes::ProbeState::Baked;
            info.z = info.state == probes::ProbeState::Empty
                         ? 0.0f
                         : 1.5f + 4.0f * hash01(col.y, col.x, 7);
            return info;
        });

    // Sky sets in [0, 1.2]: every probe sees a different sky.
    test::addSkySets(b, [](ivec2 col) {
        probes::ProbeIrradiance p;
        for (int k = 0; k < 4; ++k)
            p.basis[size_t(k)] =
                vec3(1.2f * hash01(col.x, col.y, 40 + k), 1.1f * hash01(col.y, 40 + k, col.x),
                     1.0f * hash01(40 + k, col.x, col.y));
        return p;
    });
    FrameSettings settings;
    settings.cascades.mapSize = 256;
    FrameRenderer renderer =
        test::frameRenderer(ctx(), world, flat, b.settings.sectorProbes, b.timeCount(), settings);
    Camera cam;
    cam.position = vec3(-4.0f, -5.0f, 11.0f);
    cam.target = vec3(0.0f, 6.0f, 0.0f);
    const SlotTags tags = test::residentWindow(renderer.atlas(), b, cam.position);
    // With 8 m sectors the default fade (10..16 m) would leave little in full weight.
    ProbeGiSettings gi;
    gi.distanceFadeStart = 12.0f;
    gi.distanceFadeEnd = 17.0f;
    const shared::TimeBlend blend = probes::blendTimes(b.settings.times, 10.25);
    EXPECT_EQ(blend.lo, 3);
    EXPECT_EQ(blend.hi, 4);
    const vec3 light(1.8f, 1.6f, 1.4f);
    const shared::ProbeGiConstants constants =
        makeProbeGiConstants(gi, b.settings, b.grid, tags, blend, cam.position, light);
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
    int compared = 0, probeLit = 0, faded = 0, occluded = 0, probeSky = 0;
    float worst = 0.0f;
    for (uint32_t y = 0; y < indirect.height; ++y)
        for (uint32_t x = 0; x < indirect.width; ++x) {
            const float* pos = position.pixel(x, y);
            if (pos[3] <= 0.0f) continue;
            const vec3 p(pos[0], pos[1], pos[2]);
            const vec3 n = glm::normalize(
                vec3(normal.pixel(x, y)[0], normal.pixel(x, y)[1], normal.pixel(x, y)[2]));
            const vec3 a(albedo.pixel(x, y)[0], albedo.pixel(x, y)[1], albedo.pixel(x, y)[2]);
            const vec3 expected = evaluateProbeGi(renderer.atlas().cpu, constants, p, n, a);
            const float* got = indirect.pixel(x, y);
            for (int c = 0; c < 3; ++c) {
                const float d = std::abs(got[c] - expected[c]);
                worst = std::max(worst, d);
                EXPECT_LE(d, 1.0f / 255.0f) << "pixel " << x << "," << y << " channel " << c;
            }
            // The sky layer: the same probe sky sets, ambient cube and world-AO formula on the
            // CPU (probe_sky.h, in the default mode).
            const float ao = evaluateWorldAo(renderer.worldAo(), settings.worldAo, p, n);
            const vec3 wantSky =
                a / kPi *
                evaluateSkyLight(renderer.atlas().cpu, constants, renderer.worldAo(),
                                 settings.worldAo, lighting.sky, p, n);
            if (evaluateProbeSky(renderer.atlas().cpu, constants, renderer.worldAo(),
                                 settings.worldAo, p, n)
                    .confidence > 0.99f)
                ++probeSky;
            for (int c = 0; c < 3; ++c)
                EXPECT_LE(std::abs(sky.pixel(x, y)[c] - wantSky[c]), 1.0f / 255.0f)
                    << "sky at pixel " << x << "," << y;
            EXPECT_NEAR(sky.pixel(x, y)[3], ao, 1e-3f);
            if (ao < 0.9f) ++occluded;
            ++compared;
            if (got[3] > 0.99f) ++probeLit;
            if (got[3] < 0.5f) ++faded;
        }
    // Most of the picture is geometry; a good part is fully lit by probes, a part is faded (far
    // away, empty probes, or roofs far above the probes), so every branch was compared.
    EXPECT_GT(compared, 96 * 64 / 2);
    EXPECT_GT(probeLit, 500) << compared << " compared, " << faded << " faded";
    EXPECT_GT(faded, 50) << compared << " compared, " << probeLit << " probe-lit";
    EXPECT_GT(occluded, 50) << "world AO darkened too few pixels to test it";
    EXPECT_EQ(constants.neutral.w, float(ProbeGiSettings::kDefaultProbeSky));
    EXPECT_GT(probeSky, 500) << "too few pixels lit by the probes' sky sets";
    RecordProperty("worst_abs_difference", std::to_string(worst));
}

TEST_F(Frame, PlaneAndWallMatchClosedForm) {
    const float rhoGround = 0.9f, rhoWall = 0.7f;
    const World world = test::planeAndWall(rhoGround, rhoWall);
    const FlatScene flat = flatten(world);
    // Sun from the west-south-west, high: the wall's west face (normal -X) is lit.
    const vec3 l = glm::normalize(vec3(-0.35f, -0.2f, 0.9f));
    // Closed form for an infinite Lambertian plane of albedo rho lit by irradiance l.z (main light
    // normalized to 1): its radiance is rho l.z / pi everywhere, so a surface with normal b sees
    // it with the view factor (1 - b.z) / 2 and receives rho l.z (1 - b.z) / 2.
    probes::ProbeIrradiance plane;
    for (int k = 0; k < 4; ++k)
        plane.basis[size_t(k)] =
            vec3(rhoGround * l.z * (1.0f - shared::basisDirection(k).z) * 0.5f);
    const probes::Bake b = test::syntheticBake(
        vec2(-64.0f, -64.0f), ivec2(4, 4), 16, 2.0f, [&](ivec2, uint32_t) { return plane; },
        [](ivec2) {
            probes::ProbeInfo info;
            info.state = probes::ProbeState::Baked;
            info.z = 1.5f;
            return info;
        });

    FrameSettings settings;
    settings.cascades.mapSize = 512;
    FrameRenderer renderer = test::frameRenderer(ctx(), world, flat, 16, b.timeCount(), settings);
    Camera cam;
    // From the south-west and above: the west face, the open ground and the shadow east of the
    // wall are all in view.
    cam.position = vec3(-9.0f, -30.0f, 12.0f);
    cam.target = vec3(0.0f, -2.0f, 1.0f);
    const SlotTags tags = test::residentWindow(renderer.atlas(), b, cam.position);
    const vec3 light(2.5f, 2.2f, 2.0f);
    const shared::ProbeGiConstants constants =
        makeProbeGiConstants(ProbeGiSettings{}, b.settings, b.grid, tags,
                             shared::TimeBlend{4, 4, 0.0f}, cam.position, light);
    FrameLighting lighting;
    lighting.lightDirection = l;
    lighting.lightIrradiance = light;
    const vec3 skyUp(0.6f, 0.7f, 0.9f);
    lighting.sky = {vec3(0.3f), vec3(0.3f), vec3(0.3f), vec3(0.3f), skyUp, vec3(0.0f)};
    test::renderFrames(renderer, cam, {160, 96}, lighting, constants);

    const ImageF direct = renderer.readLayer(Layer::Direct);
    const ImageF sky = renderer.readLayer(Layer::Sky);
    const ImageF indirect = renderer.readLayer(Layer::Indirect);
    const ImageF position = renderer.readLayer(Layer::Position);
    const float invPi = 1.0f / kPi;
    auto reconstruct = [&](vec3 n) {
        return shared::reconstructIrradiance(n, plane.basis[0], plane.basis[1], plane.basis[2],
                                             plane.basis[3]);
    };
    int groundPixels = 0, wallPixels = 0;
    auto within = [](float got, float want) { return std::abs(got - want) <= 0.02f * want; };
    for (uint32_t y = 0; y < direct.height; ++y)
        for (uint32_t x = 0; x < direct.width; ++x) {
            const float* pos = position.pixel(x, y);
            if (pos[3] <= 0.0f) continue;
            const vec3 p(pos[0], pos[1], pos[2]);
            const bool onGround = p.z < 0.01f;
            const bool onWestFace = std::abs(p.x) < 0.01f && p.z > 0.3f && p.z < 2.8f &&
                                    std::abs(p.y) < 17.0f &&
                                    glm::length(vec2(p - cam.position)) < 36.0f;
            // Ground far enough west of the wall that neither the shadow nor the world AO of
            // the wall reaches it, and within the probes' full-weight distance of the camera.
            const bool openGround =
                onGround && p.x < -8.0f && glm::length(vec2(p - cam.position)) < 36.0f;
            for (int c = 0; c < 3; ++c) {
                if (openGround) {
                    const float wantDirect = rhoGround * invPi * light[c] * l.z;
                    EXPECT_TRUE(within(direct.pixel(x, y)[c], wantDirect))
                        << "ground direct at " << p.x << "," << p.y << ": " << direct.pixel(x, y)[c]
                        << " vs " << wantDirect;
                    const float wantSky = rhoGround * invPi * skyUp[c];
                    EXPECT_TRUE(within(sky.pixel(x, y)[c], wantSky))
                        << "ground sky " << sky.pixel(x, y)[c] << " vs " << wantSky;
                    const float wantIndirect =
                        rhoGround * invPi * reconstruct(vec3(0, 0, 1))[c] * light[c];
                    EXPECT_TRUE(within(indirect.pixel(x, y)[c], wantIndirect))
                        << "ground indirect " << indirect.pixel(x, y)[c] << " vs " << wantIndirect;
                }
                if (onWestFace) {
                    const float wantDirect = rhoWall * invPi * light[c] * -l.x;
                    EXPECT_TRUE(within(direct.pixel(x, y)[c], wantDirect))
                        << "wall direct at " << p.y << "," << p.z << ": " << direct.pixel(x, y)[c]
                        << " vs " << wantDirect;
                    const float wantIndirect =
                        rhoWall * invPi * reconstruct(vec3(-1, 0, 0))[c] * light[c];
                    EXPECT_TRUE(within(indirect.pixel(x, y)[c], wantIndirect))
                        << "wall indirect " << indirect.pixel(x, y)[c] << " vs " << wantIndirect
                        << " at " << p.x << "," << p.y << "," << p.z << " conf "
                        << indirect.pixel(x, y)[3];
                }
            }
            if (openGround) ++groundPixels;
            if (onWestFace) ++wallPixels;
        }
    EXPECT_GT(groundPixels, 400);
    EXPECT_GT(wallPixels, 200);

    // From the east, above: the wall's shadow. The sun's horizontal run is 0.45 m per metre of
    // height, so the shadow of the 6 m wall covers x in [0.5, 2.8] (less its penumbra).
    cam.position = vec3(12.0f, -24.0f, 16.0f);
    cam.target = vec3(1.5f, 0.0f, 0.0f);
    renderer.render(cam, {160, 96}, lighting, constants);
    const ImageF direct2 = renderer.readLayer(Layer::Direct);
    const ImageF position2 = renderer.readLayer(Layer::Position);
    int shadowPixels = 0, litPixels = 0;
    for (uint32_t y = 0; y < direct2.height; ++y)
        for (uint32_t x = 0; x < direct2.width; ++x) {
            const float* pos = position2.pixel(x, y);
            if (pos[3] <= 0.0f || pos[2] > 0.01f || std::abs(pos[1]) > 14.0f) continue;
            if (pos[0] > 0.9f && pos[0] < 2.2f) {
                EXPECT_LT(direct2.pixel(x, y)[3], 0.05f) << "shadow mask at x = " << pos[0];
                ++shadowPixels;
            }
            if (pos[0] > 4.0f && pos[0] < 12.0f) {
                EXPECT_GT(direct2.pixel(x, y)[3], 0.95f) << "lit ground at x = " << pos[0];
                ++litPixels;
            }
        }
    EXPECT_GT(shadowPixels, 20);
    EXPECT_GT(litPixels, 200);
}

// Three frames in a row with nothing read back between them (a read-back's barriers would hide
// cross-frame hazards): every target rewritten each frame, the SSAO and fog histories, the rain's
// drop buffers and counters, the atlas upload, under rain and fog with the camera moving. The
// fixture fails the test on any validation message, synchronization hazards included; the second
// frame has SSAO and SSR off, so the third reads targets that a skipped pass did not touch.
TEST_F(Frame, ThreeFramesInARowUnderRainAndFog) {
    const World world = blocks();
    const FlatScene flat = flatten(world);
    const probes::Bake b = test::syntheticBake(
        vec2(-64.0f, -64.0f), ivec2(4, 4), 16, 2.0f,
        [](ivec2, uint32_t) {
            probes::ProbeIrradiance p;
            for (vec3& v : p.basis) v = vec3(0.2f);
            return p;
        },
        [](ivec2) {
            probes::ProbeInfo info;
            info.state = probes::ProbeState::Baked;
            info.z = 1.5f;
            return info;
        });
    FrameSettings settings;
    settings.cascades.mapSize = 256;
    settings.fog.width = 32;
    settings.fog.height = 18;
    settings.fog.slices = 16;
    settings.rain.capacity = 9 * 1024;
    FrameRenderer renderer = test::frameRenderer(ctx(), world, flat, 16, b.timeCount(), settings);
    Camera cam;
    cam.position = vec3(-20.0f, -30.0f, 10.0f);
    cam.target = vec3(0.0f, 0.0f, 2.0f);
    const SlotTags tags = test::residentWindow(renderer.atlas(), b, cam.position);
    FrameLighting lighting;
    lighting.lightDirection = glm::normalize(vec3(0.3f, -0.4f, 0.8f));
    lighting.lightIrradiance = vec3(1.5f);
    lighting.sky = {vec3(0.3f), vec3(0.3f), vec3(0.3f), vec3(0.3f), vec3(0.5f), vec3(0.05f)};
    lighting.wetness = 0.8f;
    lighting.rain = 1.0f;
    lighting.wind = vec3(1.0f, 0.5f, 0.0f);
    lighting.fog.scattering = vec3(0.02f);
    lighting.fog.heightFalloff = 0.1f;

    const std::vector<std::string> scopes = {"upload",  "gbuffer", "shadows",       "lighting",
                                             "ssao",    "ssr",     "rain simulate", "rain draw",
                                             "compose", "tonemap"};
    Image8 first;
    for (int frame = 0; frame < 3; ++frame) {
        SCOPED_TRACE(frame);
        renderer.settings().ssao.enabled = frame != 1;
        renderer.settings().ssr.enabled = frame != 1;
        cam.position.x += 6.0f;
        lighting.time = 0.1 * frame;
        const shared::ProbeGiConstants constants = makeProbeGiConstants(
            ProbeGiSettings{}, b.settings, b.grid, tags, shared::TimeBlend{4, 4, 0.0f},
            cam.position, lighting.lightIrradiance);
        renderer.render(cam, {96, 64}, lighting, constants);
        std::vector<std::string> names;
        for (const PassTiming& t : renderer.timings()) names.push_back(t.name);
        for (const std::string& s : scopes)
            EXPECT_NE(std::find(names.begin(), names.end(), s), names.end()) << s;
        if (frame == 0) first = renderer.readFinal(); // read-backs only after frames 1 and 3
    }
    const Image8 last = renderer.readFinal();
    ASSERT_EQ(last.rgba.size(), first.rgba.size());
    // The camera moved 12 m: the frames differ (the last frame is not a stale one).
    size_t differing = 0;
    for (size_t i = 0; i < last.rgba.size(); ++i) differing += last.rgba[i] != first.rgba[i];
    EXPECT_GT(differing, last.rgba.size() / 100);
    EXPECT_GT(renderer.rainStats().simulated, 0u);
}
