// The shadow lattice rasterizer (shaders/shared/bake_shadow.h, src/bake/lattice.cpp) against
// Embree and against its own tie rule: on the 60 m town, for three suns, the rasterized lattice
// equals the first hits of Embree rays along -light (the reference, not the code under test) on
// at least 99.5 % of the texels within 1 mm, and every other texel centre lies on a triangle's
// edge; two triangles sharing an edge through texel centres cover each of them exactly once.
#include "bake/stages.h"
#include "core/sun.h"
#include "scene/scene.h"
#include "worlds.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

namespace meridian::bake::test {
namespace {

using detail::ShadowMap;
using detail::ShadowTiles;

double secondsSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The top of the lattice above map texel (x, y): where its ray along -light starts.
vec3 lattice(const ShadowMap& m, uint32_t x, uint32_t y) {
    const float u = (float(m.x0 + int64_t(x)) + 0.5f) * m.texel;
    const float v = (float(m.y0 + int64_t(y)) + 0.5f) * m.texel;
    return m.axisU * u + m.axisV * v + m.light * m.top;
}

// Distance of p to segment a-b (light space).
float segmentDistance(vec2 p, vec2 a, vec2 b) {
    const vec2 ab = b - a;
    const float len2 = glm::dot(ab, ab);
    const float s = len2 > 0.0f ? glm::clamp(glm::dot(p - a, ab) / len2, 0.0f, 1.0f) : 0.0f;
    return glm::length(p - (a + ab * s));
}

// The smallest distance of light-space point p to an edge of any of the world's triangles.
float nearestEdge(const FlatScene& flat, const ShadowMap& m, vec2 p) {
    float best = INFINITY;
    auto proj = [&](uint32_t i) {
        return vec2(glm::dot(flat.positions[i], m.axisU), glm::dot(flat.positions[i], m.axisV));
    };
    for (size_t k = 0; k + 2 < flat.indices.size(); k += 3) {
        const vec2 a = proj(flat.indices[k]), b = proj(flat.indices[k + 1]),
                   c = proj(flat.indices[k + 2]);
        best = std::min(
            {best, segmentDistance(p, a, b), segmentDistance(p, b, c), segmentDistance(p, c, a)});
    }
    return best;
}

TEST(ShadowLattice, RasterizedEqualsEmbreeOffTriangleEdges) {
    const World world = scene::loadScene(scene::SceneSpec{"town", 60.0f, 1});
    const FlatScene flat = flatten(world);
    const scene::RayScene rays(flat, &world);
    ASSERT_FALSE(rays.hasAlphaMasks());
    for (float hour : {7.0f, 12.0f, 18.5f}) {
        const vec3 l = glm::normalize(mainLight(world.location, hour).direction);
        ShadowTiles tiles(rays, flat.bounds, l, 0.25f);
        ASSERT_TRUE(tiles.rasterized());
        const ShadowTiles::Rect r = tiles.cover(flat.bounds); // the whole town
        auto t0 = std::chrono::steady_clock::now();
        tiles.ensure({r});
        const double rasterSeconds = secondsSince(t0);
        ShadowMap m;
        tiles.assemble(r, m);
        // The reference: Embree's first hits along -light from the lattice's top, 16 per packet.
        t0 = std::chrono::steady_clock::now();
        std::vector<float> embree(size_t(m.width) * m.height);
        for (uint32_t y = 0; y < m.height; ++y)
            for (uint32_t x = 0; x < m.width; x += 16) {
                vec3 o[16], d[16];
                scene::RayHit hit[16];
                const int n = int(std::min<uint32_t>(16, m.width - x));
                for (int i = 0; i < n; ++i) {
                    o[i] = lattice(m, x + uint32_t(i), y);
                    d[i] = -m.light;
                }
                rays.intersect16(n, o, d, 0.0f, 1e30f, hit);
                for (int i = 0; i < n; ++i)
                    embree[size_t(y) * m.width + x + uint32_t(i)] =
                        hit[i].hit() ? hit[i].t : INFINITY;
            }
        const double embreeSeconds = secondsSince(t0);
        size_t equal = 0, same = 0, hits = 0, offEdge = 0;
        float worstOffEdge = 0.0f;
        for (uint32_t y = 0; y < m.height; ++y)
            for (uint32_t x = 0; x < m.width; ++x) {
                const float u = (float(m.x0 + int64_t(x)) + 0.5f) * m.texel;
                const float v = (float(m.y0 + int64_t(y)) + 0.5f) * m.texel;
                const float ref = embree[size_t(y) * m.width + x];
                const float got = m.depth[size_t(y) * m.width + x];
                hits += std::isfinite(ref);
                same += ref == got;
                if (ref == got || std::abs(ref - got) <= 1e-3f) {
                    ++equal;
                    continue;
                }
                const float e = nearestEdge(flat, m, vec2(u, v));
                worstOffEdge = std::max(worstOffEdge, e);
                offEdge += e > 1e-3f;
            }
        const size_t texels = size_t(m.width) * m.height;
        std::printf("hour %.1f: %zu of %zu lattice texels equal Embree's within 1 mm (%zu the "
                    "same float, %zu hit), the other %zu within %.2g m of a triangle edge\n",
                    hour, equal, texels, same, hits, texels - equal, worstOffEdge);
        std::printf(
            "  binned and rasterized in %.1f ms (tbb), Embree packets %.1f ms (one thread)\n",
            rasterSeconds * 1e3, embreeSeconds * 1e3);
        EXPECT_GT(hits, texels / 4) << hour;
        EXPECT_GE(double(equal), 0.995 * double(texels)) << hour;
        EXPECT_EQ(offEdge, 0u) << hour << ": texels differ away from any edge";
    }
}

// Covers of lattice centre (X + 0.5, Y + 0.5) (1 m texels) by each of `tris`.
int coverCount(const std::vector<shared::BakeLatticeTriangle>& tris, int x, int y) {
    const vec2 p(shared::bakeLatticeCentre(float(x), 1.0f),
                 shared::bakeLatticeCentre(float(y), 1.0f));
    int n = 0;
    for (const auto& t : tris) n += shared::bakeLatticeCovers(t, p) ? 1 : 0;
    return n;
}

TEST(ShadowLattice, SharedEdgeThroughCentresIsCoveredOnce) {
    // A quadrilateral in a world seen straight from above (light +z: u = -y, v = x), cut along
    // A-B, which passes through the texel centres (0.5 + 3k, 0.5 + k) of the light-space lattice;
    // its two triangles are wound in opposite directions (one a back face to the light).
    TestScene ts;
    const uint32_t mat = addMaterial(ts.world, vec3(0.5f));
    auto world = [](float u, float v) { return vec3(v, -u, 0.0f); };
    const vec3 a = world(0.5f, 0.5f), b = world(9.5f, 3.5f), c = world(4.5f, 9.5f),
               d = world(6.5f, -5.5f);
    Mesh mesh;
    mesh.positions = {a, b, c, d};
    mesh.normals.assign(4, vec3(0, 0, 1));
    mesh.uvs.assign(4, vec2(0));
    mesh.indices = {0, 1, 2, 0, 1, 3};
    mesh.material = mat;
    ts.world.meshes.push_back(mesh);
    ts.world.instances.push_back(Instance{});
    ts.build(false);
    ShadowTiles tiles(*ts.rays, ts.flat->bounds, vec3(0, 0, 1), 1.0f);
    ASSERT_NEAR(glm::dot(tiles.axisU, vec3(0, -1, 0)), 1.0f, 1e-6f);
    ASSERT_NEAR(glm::dot(tiles.axisV, vec3(1, 0, 0)), 1.0f, 1e-6f);
    const detail::ShadowRaster raster = tiles.bin({{0, 0}, {0, -1}});
    ASSERT_EQ(raster.triangles.size(), 2u);
    int onEdge = 0;
    for (int y = -8; y < 12; ++y)
        for (int x = -2; x < 12; ++x) {
            const int n = coverCount(raster.triangles, x, y);
            EXPECT_LE(n, 1) << x << ", " << y << ": covered twice";
            // The centres inside edge A-B (its ends are the quad's corners, where the tie rule
            // need not cover a centre that only two triangles meet at).
            const bool onShared = (x == 3 && y == 1) || (x == 6 && y == 2);
            if (onShared) {
                ++onEdge;
                EXPECT_EQ(n, 1) << x << ", " << y << ": a hole on the shared edge";
            }
        }
    EXPECT_EQ(onEdge, 2);
    // The same through the tiles: the shared-edge centres hold the plane's depth (top - 0).
    float depth[64 * 64];
    detail::rasterizeTile(raster, 0, depth);
    for (int k = 1; k <= 2; ++k) EXPECT_FLOAT_EQ(depth[k * 64 + 3 * k], tiles.top) << k;
}

} // namespace
} // namespace meridian::bake::test
