// SSAO on the GPU (validation on, zero messages), driven by the renderer's G-buffer pass on
// hand-made worlds: a flat plane is unoccluded (AO = 1), the floor and wall of a 90 degree
// corner match the analytic AO of the estimator (shaders/shared/ssao.h ssaoCornerAo, derived in
// docs/ssao.md), temporal accumulation converges, and on a town view the mean squared error
// against the Embree ground truth (src/reference/ssao_reference.cpp) stays within a bound.
#include "render/ssao_pass.h"
#include "reference/ssao_reference.h"
#include "scene/raytrace.h"
#include "scene/town.h"

#include "gfx/testing.h"
#include "pass_harness.h"
#include "test_scenes.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace meridian;
using namespace meridian::render;
using scene::generateTownWithInfo;
using scene::RayScene;
using scene::Town;
using scene::TownParams;

using meridian::reference::aoMeanSquaredError;
using meridian::reference::referenceAo;

namespace {

class Ssao : public gfx::testing::GpuTest {};

// Records the G-buffer once, then `frames` SSAO frames (each its own submission) and returns the
// AO read back after each frame (only the last one when `everyFrame` is false).
std::vector<ImageF> runSsao(gfx::Context& ctx, test::GBufferHarness& g, SsaoPass& ssao,
                            const Camera& cam, VkExtent2D extent, int frames, bool everyFrame) {
    g.prepare(extent);
    resize(ctx, ssao, extent);
    gfx::submitOnce(ctx, [&](VkCommandBuffer cmd) { g.record(cmd, cam); });
    const SsaoCamera sc{test::GBufferHarness::viewProj(cam, extent), cam.position};
    std::vector<ImageF> out;
    for (int f = 0; f < frames; ++f) {
        gfx::submitOnce(ctx, [&](VkCommandBuffer cmd) { record(cmd, ssao, g.gbuffer, sc); });
        if (everyFrame || f == frames - 1) out.push_back(g.read(ssao.ao));
    }
    return out;
}

// A floor (z = 0) meeting a wall whose face is the plane x = 0, facing -x; both much larger
// than the SSAO radius.
World corner() {
    World w;
    w.materials = {test::greyMaterial(0.5f, "floor"), test::greyMaterial(0.5f, "wall")};
    w.meshes = {test::planeMesh(60.0f, 0),
                test::boxMesh(vec3(0.0f, -30.0f, 0.0f), vec3(4.0f, 30.0f, 12.0f), 1)};
    w.instances = {{0, mat4(1.0f)}, {1, mat4(1.0f)}};
    return w;
}

Camera cornerCamera() {
    Camera cam;
    cam.position = vec3(-4.0f, -3.0f, 2.6f);
    cam.target = vec3(0.0f, 1.5f, 0.4f);
    return cam;
}

} // namespace

TEST_F(Ssao, FlatPlaneIsUnoccluded) {
    World w;
    w.materials = {test::greyMaterial(0.5f, "ground")};
    w.meshes = {test::planeMesh(200.0f, 0)};
    w.instances = {{0, mat4(1.0f)}};
    test::GBufferHarness g(ctx(), w);
    Camera cam;
    cam.position = vec3(0.0f, -8.0f, 3.0f);
    cam.target = vec3(0.0f, 4.0f, 0.0f);
    for (bool half : {false, true}) {
        SsaoSettings settings;
        settings.halfResolution = half;
        SsaoPass ssao = createSsaoPass(ctx(), settings);
        const ImageF ao = runSsao(ctx(), g, ssao, cam, {96, 64}, 3, false).back();
        const ImageF pos = g.read(g.gbuffer.position);
        int ground = 0;
        for (uint32_t y = 0; y < ao.height; ++y)
            for (uint32_t x = 0; x < ao.width; ++x) {
                if (pos.pixel(x, y)[3] <= 0.0f) continue;
                ++ground;
                EXPECT_GE(ao.pixel(x, y)[0], 0.999f) << "pixel " << x << "," << y << " half " << half;
            }
        EXPECT_GT(ground, 96 * 64 / 2);
        destroy(ctx(), ssao);
    }
}

TEST_F(Ssao, CornerMatchesTheAnalyticValue) {
    const World w = corner();
    test::GBufferHarness g(ctx(), w);
    const Camera cam = cornerCamera();
    SsaoSettings settings;
    SsaoPass ssao = createSsaoPass(ctx(), settings);
    const ImageF ao = runSsao(ctx(), g, ssao, cam, {128, 96}, 24, false).back();
    const ImageF pos = g.read(g.gbuffer.position);
    // Bins of c = distance to the other plane / radius; mean GPU AO against the mean analytic AO
    // of the same pixels. Floor pixels (z ~ 0) measure their distance to the wall (-x), wall
    // pixels (x ~ 0) their height above the floor: the corner is symmetric.
    constexpr int kBins = 6; // c in [0, 1.2) by 0.2
    double got[kBins] = {}, want[kBins] = {};
    int count[kBins] = {};
    for (uint32_t y = 0; y < ao.height; ++y)
        for (uint32_t x = 0; x < ao.width; ++x) {
            const float* p = pos.pixel(x, y);
            if (p[3] <= 0.0f) continue;
            float d;
            if (std::abs(p[2]) < 1e-3f && p[0] < 0.0f)
                d = -p[0];
            else if (std::abs(p[0]) < 1e-3f && p[2] > 0.0f)
                d = p[2];
            else
                continue;
            // Stay away from the far ends of the wall and the edges of the image, where the
            // screen holds no occluder information.
            if (std::abs(p[1]) > 6.0f || x < 8 || y < 8 || x >= ao.width - 8 || y >= ao.height - 8)
                continue;
            const float c = d / settings.radius;
            const int bin = int(c / 0.2f);
            if (bin >= kBins) continue;
            got[bin] += ao.pixel(x, y)[0];
            want[bin] += shared::ssaoCornerAo(c);
            ++count[bin];
        }
    for (int b = 0; b < kBins; ++b) {
        ASSERT_GE(count[b], 20) << "bin " << b;
        const double g = got[b] / count[b], e = want[b] / count[b];
        EXPECT_NEAR(g, e, 0.06) << "c in [" << 0.2 * b << ", " << 0.2 * (b + 1) << "), "
                                << count[b] << " pixels";
    }
    // The analytic curve itself: 1/2 in the corner, 1 at one radius.
    EXPECT_NEAR(shared::ssaoCornerAo(0.0f), 0.5f, 1e-6f);
    EXPECT_NEAR(shared::ssaoCornerAo(1.0f), 1.0f, 1e-6f);
    destroy(ctx(), ssao);
}

TEST_F(Ssao, TemporalAccumulationConverges) {
    const World w = corner();
    test::GBufferHarness g(ctx(), w);
    const Camera cam = cornerCamera();
    SsaoSettings settings;
    settings.blurRadius = 0; // the change measured is the accumulation's alone
    SsaoPass ssao = createSsaoPass(ctx(), settings);
    const std::vector<ImageF> frames = runSsao(ctx(), g, ssao, cam, {96, 64}, 16, true);
    const auto change = [&](size_t f) {
        double sum = 0.0;
        for (size_t i = 0; i < frames[f].rgba.size(); i += 4)
            sum += std::abs(frames[f].rgba[i] - frames[f - 1].rgba[i]);
        return sum / double(frames[f].rgba.size() / 4);
    };
    const double first = change(1), last = change(15);
    EXPECT_GT(first, 1e-3) << "the kernel rotation must change the estimate";
    EXPECT_LT(last, 0.3 * first) << "first " << first << ", last " << last;
    EXPECT_LT(change(15), change(4));
    // A reset history starts over: the change jumps back up.
    resetHistory(ssao);
    const std::vector<ImageF> again = runSsao(ctx(), g, ssao, cam, {96, 64}, 1, true);
    double restart = 0.0;
    for (size_t i = 0; i < again[0].rgba.size(); i += 4)
        restart += std::abs(again[0].rgba[i] - frames[15].rgba[i]);
    EXPECT_GT(restart / double(again[0].rgba.size() / 4), 2.0 * last);
    destroy(ctx(), ssao);
}

TEST_F(Ssao, TownMatchesTheEmbreeReference) {
    const Town town = generateTownWithInfo(TownParams{3, 96.0f});
    test::GBufferHarness g(ctx(), town.world);
    const RayScene rays(g.flat);
    Camera cam;
    cam.position = vec3(-10.0f, -16.0f, town.info.groundHeight(-16.0f) + 6.0f);
    cam.target = vec3(0.0f, 0.0f, town.info.groundHeight(0.0f) + 1.0f);
    SsaoSettings settings;
    SsaoPass ssao = createSsaoPass(ctx(), settings);
    const ImageF ao = runSsao(ctx(), g, ssao, cam, {128, 80}, 16, false).back();
    const ImageF pos = g.read(g.gbuffer.position);
    const ImageF nrm = g.read(g.gbuffer.normal);
    const ImageF ref = referenceAo(rays, pos, nrm, settings.radius, 256);
    const double mse = aoMeanSquaredError(ao, ref, pos);
    // What "everything unoccluded" would score: the bound must be well below it.
    const ImageF ones = makeImageF(ao.width, ao.height, vec4(1.0f));
    const double mseOfOne = aoMeanSquaredError(ones, ref, pos);
    std::printf("SSAO vs Embree on the town: MSE %.5f (AO = 1 everywhere: %.5f)\n", mse, mseOfOne);
    EXPECT_LT(mse, 0.02);
    EXPECT_LT(mse, 0.5 * mseOfOne);
    destroy(ctx(), ssao);
}
