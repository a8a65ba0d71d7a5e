// The frame's memory estimate (render/frame_memory.h) against the device memory the allocator
// hands out for the same change (gfx allocatorStats: the driver's own sizes and alignments, not
// the estimate's arithmetic): a larger resolution, froxel volume or shadow map costs what the
// estimate says, within 10%. And the refusal names the figures.
#include "bake/maps.h"
#include "core/error.h"
#include "render/frame.h"
#include "render/frame_memory.h"

#include "gfx/testing.h"
#include "test_scenes.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>

using namespace meridian;
using namespace meridian::render;

namespace {

class FrameMemory : public gfx::testing::GpuTest {
  protected:
    double used() {
        const gfx::AllocatorStats s = gfx::allocatorStats(ctx().allocator);
        return double(s.usedBytes) + double(s.dedicatedBytes);
    }
    std::unique_ptr<FrameRenderer> create(const FrameSettings& settings) {
        return std::make_unique<FrameRenderer>(
            ctx(), world_, flat_, bake::buildWorldMaps(rays_, flat_.bounds), 4, 1, settings);
    }
    void render(FrameRenderer& r, VkExtent2D extent) {
        Camera cam;
        cam.position = vec3(-10.0f, -10.0f, 8.0f);
        cam.target = vec3(0.0f);
        FrameLighting lighting;
        lighting.lightDirection = glm::normalize(vec3(0.3f, -0.4f, 0.8f));
        r.render(cam, extent, lighting, shared::ProbeGiConstants{});
    }
    static FrameSettings small() {
        FrameSettings s;
        s.cascades.mapSize = 64;
        s.fog.width = 8;
        s.fog.height = 8;
        s.fog.slices = 8;
        return s;
    }
    World world_ = [] {
        World w;
        w.materials = {test::greyMaterial(0.5f, "ground")};
        w.meshes.push_back(test::planeMesh(20.0f, 0));
        w.instances.push_back({0, mat4(1.0f)});
        return w;
    }();
    FlatScene flat_ = flatten(world_);
    scene::RayScene rays_{flat_};
};

void expectWithin10Percent(double estimated, double allocated, const char* what) {
    ASSERT_GT(allocated, 0.0) << what;
    EXPECT_NEAR(estimated, allocated, 0.1 * allocated)
        << what << ": estimated " << estimated << " bytes, the allocator handed out " << allocated;
}

} // namespace

TEST_F(FrameMemory, EstimateCoversWhatTheAllocatorHandsOut) {
    const FrameSettings s = small();
    const double empty = used();
    auto r = create(s);
    const VkExtent2D a{128, 64}, b{384, 256};
    render(*r, a);
    const double atA = used();
    render(*r, b);
    const double atB = used();
    expectWithin10Percent(estimateFrameMemory(s, b).targets - estimateFrameMemory(s, a).targets,
                          atB - atA, "resolution 128x64 -> 384x256");

    // The froxel volumes: the fog's settings may change between frames (new volumes).
    FrameSettings bigFog = s;
    bigFog.fog.width = 64;
    bigFog.fog.height = 48;
    bigFog.fog.slices = 32;
    r->settings().fog = bigFog.fog;
    render(*r, b);
    const double withFog = used();
    expectWithin10Percent(estimateFrameMemory(bigFog, b).froxels -
                              estimateFrameMemory(s, b).froxels,
                          withFog - atB, "froxels 8x8x8 -> 64x48x32");
    r.reset();

    // The shadow maps are sized at creation: a second renderer, the same first frame.
    const double withLo = atA - empty;
    FrameSettings bigShadow = s;
    bigShadow.cascades.mapSize = 1024;
    ASSERT_EQ(used(), empty) << "the first renderer left memory behind";
    auto hi = create(bigShadow);
    render(*hi, a);
    const double withHi = used() - empty;
    expectWithin10Percent(estimateFrameMemory(bigShadow, a).shadows -
                              estimateFrameMemory(s, a).shadows,
                          withHi - withLo, "shadow maps 64 -> 1024");
    EXPECT_EQ(gfx::validationMessageCount(ctx()), 0u);
}

TEST_F(FrameMemory, RefusalNamesTheEstimateAndTheOptions) {
    FrameSettings s = small();
    s.fog.width = 512;
    s.fog.height = 512;
    s.fog.slices = 512;
    // 512^3 froxels of 2 + 3 x 8 bytes: 3.25 GiB, over a 1 GiB limit; 8 bytes per froxel less
    // than the estimate would still be over it, the 64x64 frame alone is far under.
    const double limit = 1024.0 * 1024.0 * 1024.0;
    EXPECT_NO_THROW(checkFrameMemory(small(), {64, 64}, limit, "render"));
    try {
        checkFrameMemory(s, {64, 64}, limit, "render");
        ADD_FAILURE() << "a 512x512x512 froxel volume passed a 1 GiB limit";
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("render: refused"), std::string::npos) << m;
        EXPECT_NE(m.find("3.25 GiB"), std::string::npos) << m;
        EXPECT_NE(m.find("--fog-froxels"), std::string::npos) << m;
        EXPECT_NE(m.find("1.00 GiB"), std::string::npos) << m;
    }
}
