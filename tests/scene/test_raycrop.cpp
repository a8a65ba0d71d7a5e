// A cropped world gives the same ray hits as the whole world (docs/baker.md, "A shard's own
// world"): every ray that stays inside the crop's rectangle meets the same triangle at the same
// t with the same barycentrics. Vertical rays on the town's metre grid run along edges and box
// faces (a single BVH missed or swapped them by how it grouped the triangles); random rays meet
// coincident faces of opposite winding at equal t (Embree returned whichever it met last).
#include "scene/raytrace.h"
#include "scene/scene.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <random>

namespace meridian {

using scene::RayHit;
using scene::RayScene;

namespace {

struct Diff {
    size_t rays = 0, hits = 0, differ = 0;
};

// `b` is the crop's hit, its triangle in the crop's numbering (worldTriangle maps it).
void compare(const RayHit& a, const RayHit& b, const std::vector<uint32_t>& world, Diff& d) {
    ++d.rays;
    d.hits += a.hit() ? 1 : 0;
    const bool same =
        a.hit() == b.hit() &&
        (!a.hit() || (a.triangle == world[b.triangle] &&
                      std::bit_cast<uint32_t>(a.t) == std::bit_cast<uint32_t>(b.t) && a.u == b.u &&
                      a.v == b.v && a.geometricNormal == b.geometricNormal));
    d.differ += same ? 0 : 1;
}

} // namespace

TEST(RayCrop, ACropHitsWhatTheWholeWorldHits) {
    const World world = scene::generateTown({2, 240.0f});
    const FlatScene flat = flatten(world);
    const vec2 lo(-30.0f, -120.0f), hi(40.0f, 120.0f);
    const FlatScene crop = scene::cropFlatScene(flat, lo, hi);
    ASSERT_EQ(crop.worldTriangle.size(), crop.indices.size() / 3);
    EXPECT_LT(crop.worldTriangle.size(), flat.indices.size() / 3 * 3 / 4);
    const RayScene whole(flat, &world), part(crop, &world);
    const float top = flat.bounds.max.z + 1.0f, down = flat.bounds.extent().z + 2.0f;

    // Vertical rays every half metre (on the metre grid of the town's edges), as placement and
    // the world maps cast them, 16 at a time.
    Diff vertical;
    for (float y = lo.y + 1.0f; y < hi.y - 1.0f; y += 0.5f)
        for (float x = lo.x + 1.0f; x + 8.0f < hi.x - 1.0f; x += 8.0f) {
            vec3 o[16], d[16];
            for (int i = 0; i < 16; ++i) {
                o[i] = vec3(x + 0.5f * float(i), y, top);
                d[i] = vec3(0, 0, -1);
            }
            RayHit a[16], b[16];
            whole.intersect16(16, o, d, 0.0f, down, a);
            part.intersect16(16, o, d, 0.0f, down, b);
            for (int i = 0; i < 16; ++i) compare(a[i], b[i], crop.worldTriangle, vertical);
        }
    // Random rays of 8 m from inside the rectangle (shrunk by their length), as the capture's.
    const float reach = 8.0f;
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> ux(lo.x + reach, hi.x - reach),
        uy(lo.y + reach, hi.y - reach), uz(flat.bounds.min.z, flat.bounds.max.z), un(-1.0f, 1.0f);
    Diff random;
    for (int n = 0; n < 8000; ++n) {
        vec3 o[16], d[16];
        for (int i = 0; i < 16; ++i) {
            o[i] = vec3(ux(rng), uy(rng), uz(rng));
            vec3 v;
            do v = vec3(un(rng), un(rng), un(rng));
            while (glm::dot(v, v) > 1.0f || glm::dot(v, v) < 1e-4f);
            d[i] = glm::normalize(v);
        }
        RayHit a[16], b[16];
        whole.intersect16(16, o, d, 0.0f, reach, a);
        part.intersect16(16, o, d, 0.0f, reach, b);
        for (int i = 0; i < 16; ++i) compare(a[i], b[i], crop.worldTriangle, random);
        bool ba[16], bb[16];
        whole.occluded16(16, o, d, 0.0f, reach, ba);
        part.occluded16(16, o, d, 0.0f, reach, bb);
        for (int i = 0; i < 16; ++i) EXPECT_EQ(ba[i], bb[i]);
    }
    // Rays from the vertices of the crop's triangles (building corners, where a probe can stand
    // on two walls at once: hits at t = 0 on several triangles).
    Diff corner;
    std::uniform_int_distribution<size_t> pick(0, crop.positions.size() - 1);
    for (int n = 0; n < 1000; ++n) {
        const vec3 p = crop.positions[pick(rng)];
        if (p.x < lo.x + reach || p.x > hi.x - reach || p.y < lo.y + reach || p.y > hi.y - reach)
            continue;
        vec3 o[16], d[16];
        for (int i = 0; i < 16; ++i) {
            o[i] = p;
            d[i] = glm::normalize(vec3(un(rng), un(rng), un(rng)) + vec3(0.0f, 0.0f, 1e-3f));
        }
        RayHit a[16], b[16];
        whole.intersect16(16, o, d, 0.0f, reach, a);
        part.intersect16(16, o, d, 0.0f, reach, b);
        for (int i = 0; i < 16; ++i) compare(a[i], b[i], crop.worldTriangle, corner);
    }
    // Rays in the plane of a triangle (along a wall), from the line of one of its edges outside
    // it: such a hit's t is two rounding errors divided (raytrace.cpp refuses grazing hits; the
    // case that needed it, a 2 km crop, is in docs/baker.md, "Why a crop gives the same hits").
    Diff inPlane;
    std::uniform_int_distribution<size_t> pickTriangle(0, crop.indices.size() / 3 - 1);
    std::uniform_real_distribution<float> along(1.5f, 4.0f);
    for (int n = 0; n < 4000; ++n) {
        const uint32_t* tri = &crop.indices[pickTriangle(rng) * 3];
        const vec3 a = crop.positions[tri[0]], b = crop.positions[tri[1]],
                   c = crop.positions[tri[2]];
        const vec3 o = a + (b - a) * along(rng);
        if (o.x < lo.x + reach || o.x > hi.x - reach || o.y < lo.y + reach || o.y > hi.y - reach)
            continue;
        const vec3 d = glm::normalize(glm::mix(a, c, 0.5f) - o);
        compare(whole.intersect(o, d, 0.0f, reach), part.intersect(o, d, 0.0f, reach),
                crop.worldTriangle, inPlane);
    }
    // The rays meet things (most vertical ones; a good share of the random ones).
    EXPECT_GT(vertical.hits, vertical.rays * 9 / 10);
    EXPECT_GT(random.hits, random.rays / 10);
    EXPECT_EQ(vertical.differ, 0u) << "of " << vertical.rays << " vertical rays";
    EXPECT_EQ(random.differ, 0u) << "of " << random.rays << " random rays";
    EXPECT_GT(corner.rays, 1000u);
    EXPECT_GT(inPlane.rays, 1000u);
    EXPECT_EQ(inPlane.differ, 0u) << "of " << inPlane.rays << " rays in a triangle's plane";
    EXPECT_EQ(corner.differ, 0u) << "of " << corner.rays << " rays from vertices";
}

} // namespace meridian
