// Height field, world-AO blur and rain map on hand-made scenes whose answer is known.
#include "core/error.h"
#include "scene/heightfield.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

namespace meridian {

using scene::blurHeightField7x7;
using scene::buildHeightField;
using scene::buildRainOcclusion;
using scene::kHeightBlurSigmaTexels;
using scene::RayScene;

namespace {

// Appends the quad a-b-c-d (counter-clockwise seen from its front) as two triangles.
void addQuad(FlatScene& s, vec3 a, vec3 b, vec3 c, vec3 d) {
    const uint32_t base = uint32_t(s.positions.size());
    const vec3 n = glm::normalize(glm::cross(b - a, c - a));
    for (vec3 p : {a, b, c, d}) {
        s.positions.push_back(p);
        s.normals.push_back(n);
        s.tangents.push_back(vec4(1, 0, 0, 1));
        s.uvs.push_back(vec2(0.0f));
        s.bounds.extend(p);
    }
    for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) s.indices.push_back(base + i);
    s.triangleMaterial.push_back(0);
    s.triangleMaterial.push_back(0);
}

// A closed box with outward-facing sides.
void addBox(FlatScene& s, vec3 lo, vec3 hi) {
    addQuad(s, {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z});
    addQuad(s, {lo.x, lo.y, lo.z}, {lo.x, hi.y, lo.z}, {hi.x, hi.y, lo.z}, {hi.x, lo.y, lo.z});
    addQuad(s, {lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, lo.y, hi.z}, {lo.x, lo.y, hi.z});
    addQuad(s, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z}, {lo.x, hi.y, hi.z}, {hi.x, hi.y, hi.z});
    addQuad(s, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {hi.x, hi.y, hi.z}, {hi.x, lo.y, hi.z});
    addQuad(s, {lo.x, hi.y, lo.z}, {lo.x, lo.y, lo.z}, {lo.x, lo.y, hi.z}, {lo.x, hi.y, hi.z});
}

// A 40 m plane at z = 0 with a 4 m box, 3 m tall, in the middle.
FlatScene boxOnPlane() {
    FlatScene s;
    addQuad(s, {-20, -20, 0}, {20, -20, 0}, {20, 20, 0}, {-20, 20, 0});
    addBox(s, {-2, -2, 0}, {2, 2, 3});
    return s;
}

TEST(HeightField, BoxOnPlaneGivesBoxTopOverFootprintAndPlaneElsewhere) {
    FlatScene scene = boxOnPlane();
    RayScene rays(scene);
    HeightField f = buildHeightField(rays, {-20, -20}, {40, 40}, 0.5f);
    ASSERT_EQ(f.width, 80u);
    ASSERT_EQ(f.height, 80u);
    int inside = 0;
    for (int y = 0; y < int(f.height); ++y) {
        for (int x = 0; x < int(f.width); ++x) {
            vec2 c = f.texelCenter(x, y);
            bool onBox = std::abs(c.x) < 2.0f && std::abs(c.y) < 2.0f;
            inside += onBox;
            ASSERT_NEAR(f.at(x, y), onBox ? 3.0f : 0.0f, 1e-4f) << "texel " << x << ", " << y;
        }
    }
    EXPECT_EQ(inside, 8 * 8); // 4 m / 0.5 m per side
}

TEST(HeightField, TexelGridAndMissesFollowTheHeader) {
    FlatScene scene = boxOnPlane();
    RayScene rays(scene);
    // 60 m square: 10 m of nothing around the plane on every side, 2 m texels.
    HeightField f = buildHeightField(rays, {-30, -30}, {60, 60}, 2.0f);
    ASSERT_EQ(f.width, 30u);
    EXPECT_LT(f.minZ, 0.0f); // below the lowest triangle
    EXPECT_EQ(f.texelCenter(0, 0), vec2(-29, -29));
    EXPECT_FLOAT_EQ(f.at(0, 0), f.minZ);        // outside the plane: nothing hit
    EXPECT_FLOAT_EQ(f.at(29, 29), f.minZ);      // the north-east corner
    EXPECT_FLOAT_EQ(f.at(6, 6), 0.0f);          // (-17, -17): on the plane
    EXPECT_FLOAT_EQ(f.at(15, 15), 3.0f);        // (1, 1): on the box
    EXPECT_FLOAT_EQ(f.at(-5, 15), f.at(0, 15)); // clamped
}

TEST(HeightField, BilinearSampleInterpolatesBetweenTexelCentres) {
    HeightField f;
    f.width = 2;
    f.height = 2;
    f.origin = {10, 20};
    f.texelSize = 2.0f;
    f.heights = {0.0f, 4.0f, 8.0f, 12.0f}; // row 0 (south) then row 1
    EXPECT_FLOAT_EQ(f.sample(f.texelCenter(0, 0)), 0.0f);
    EXPECT_FLOAT_EQ(f.sample(f.texelCenter(1, 1)), 12.0f);
    EXPECT_FLOAT_EQ(f.sample({12, 22}), 6.0f); // the middle of the four centres
    EXPECT_FLOAT_EQ(f.sample({12, 21}), 2.0f); // on the south row, half way
    EXPECT_FLOAT_EQ(f.sample({0, 0}), 0.0f);   // clamped to the south-west texel
}

TEST(HeightField, BlurKeepsAConstantFieldConstant) {
    HeightField f;
    f.width = 9;
    f.height = 5; // smaller than the kernel in one direction: edges clamp
    f.heights.assign(45, 7.25f);
    HeightField b = blurHeightField7x7(f);
    ASSERT_EQ(b.heights.size(), f.heights.size());
    for (float h : b.heights) EXPECT_NEAR(h, 7.25f, 1e-5f);
}

TEST(HeightField, BlurIsANormalizedSymmetricGaussian) {
    HeightField f;
    f.width = 15;
    f.height = 15;
    f.heights.assign(225, 0.0f);
    f.heights[7 * 15 + 7] = 1.0f; // a unit impulse at the centre
    HeightField b = blurHeightField7x7(f);
    // The impulse response is the kernel: it sums to 1, is symmetric in x, y and under
    // transposition, reaches exactly 3 texels, and its centre is w0^2 with the 1D weights
    // w_i = exp(-i^2 / (2 sigma^2)) / sum_j exp(-j^2 / (2 sigma^2)).
    double sum = std::accumulate(b.heights.begin(), b.heights.end(), 0.0);
    EXPECT_NEAR(sum, 1.0, 1e-5);
    for (int y = 0; y < 15; ++y) {
        for (int x = 0; x < 15; ++x) {
            float v = b.at(x, y);
            EXPECT_NEAR(v, b.at(14 - x, y), 1e-7f);
            EXPECT_NEAR(v, b.at(x, 14 - y), 1e-7f);
            EXPECT_NEAR(v, b.at(y, x), 1e-7f);
            if (std::abs(x - 7) > 3 || std::abs(y - 7) > 3)
                EXPECT_EQ(v, 0.0f);
            else
                EXPECT_GT(v, 0.0f);
        }
    }
    const float s = kHeightBlurSigmaTexels;
    double norm = 0.0;
    for (int i = -3; i <= 3; ++i) norm += std::exp(-i * i / (2.0 * s * s));
    EXPECT_NEAR(b.at(7, 7), 1.0 / (norm * norm), 1e-6);
    EXPECT_NEAR(b.at(8, 7) / b.at(7, 7), std::exp(-1.0 / (2.0 * s * s)), 1e-5);
}

TEST(HeightField, BlurredBoxEdgeLiesBetweenPlaneAndTop) {
    FlatScene scene = boxOnPlane();
    RayScene rays(scene);
    HeightField f = buildHeightField(rays, {-20, -20}, {40, 40}, 0.5f);
    HeightField b = blurHeightField7x7(f);
    // Far from the box the blur sees only plane; at the box centre (8x8 texels, kernel radius
    // 3) only box; just outside the edge something in between.
    EXPECT_NEAR(b.sample({-15, -15}), 0.0f, 1e-5f);
    EXPECT_NEAR(b.sample({0.25f, 0.25f}), 3.0f, 1e-5f);
    float edge = b.sample({2.25f, 0.25f});
    EXPECT_GT(edge, 0.3f);
    EXPECT_LT(edge, 2.7f);
}

TEST(HeightField, RainOcclusionIsTheHighestSurface) {
    FlatScene scene = boxOnPlane();
    addQuad(scene, {5, 5, 6}, {9, 5, 6}, {9, 9, 6}, {5, 9, 6}); // an awning above the plane
    RayScene rays(scene);
    HeightField rain = buildRainOcclusion(rays, {-20, -20}, {40, 40}, 1.0f);
    HeightField f = buildHeightField(rays, {-20, -20}, {40, 40}, 1.0f);
    EXPECT_EQ(rain.heights, f.heights);
    EXPECT_FLOAT_EQ(rain.sample({7, 7}), 6.0f); // the awning, not the plane under it
    EXPECT_FLOAT_EQ(rain.sample({-10.5f, 7.5f}), 0.0f);
}

TEST(HeightField, BadResolutionIsAnError) {
    FlatScene scene = boxOnPlane();
    RayScene rays(scene);
    EXPECT_THROW(buildHeightField(rays, {0, 0}, {10, 10}, 0.0f), Error);
    EXPECT_THROW(buildHeightField(rays, {0, 0}, {10, 10}, -1.0f), Error);
    EXPECT_THROW(buildHeightField(rays, {0, 0}, {0, 10}, 1.0f), Error);
    EXPECT_THROW(buildHeightField(rays, {0, 0}, {1e6f, 10}, 1.0f), Error);
}

TEST(HeightField, EmptySceneGivesMinZEverywhere) {
    FlatScene scene;
    RayScene rays(scene);
    HeightField f = buildHeightField(rays, {0, 0}, {4, 4}, 1.0f);
    ASSERT_EQ(f.heights.size(), 16u);
    for (float h : f.heights) EXPECT_EQ(h, f.minZ);
}

} // namespace
} // namespace meridian
