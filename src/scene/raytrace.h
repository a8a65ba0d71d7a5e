// Ray casting against a flattened world with Embree 3. One RayScene is built once and shared by
// many threads (Embree's rtcIntersect/rtcOccluded are thread-safe on a committed scene).
#pragma once

#include "core/world.h"

#include <cstdint>
#include <memory>

namespace meridian::scene {

struct RayHit {
    float t = -1.0f;                // distance along the (unit) ray; < 0 when nothing was hit
    uint32_t triangle = UINT32_MAX; // index into FlatScene triangles
    float u = 0.0f, v = 0.0f;       // barycentrics of vertices 1 and 2
    vec3 geometricNormal{0.0f};     // unit, facing the side the triangle's winding says is front
    bool hit() const { return t >= 0.0f; }
};

// The ray scene is one Embree BVH per world cell of kRayCellSize metres (a fixed grid from the
// origin; a triangle belongs to the cell of its centroid), instanced into a top-level scene, so
// that a crop of the world (scene::cropFlatScene keeps whole cells) holds cells identical to the
// whole world's and every query gives the same hit in both (docs/baker.md, "A shard's own world").
constexpr float kRayCellSize = 64.0f;
// The cell of `flat`'s triangle `triangle`.
ivec2 rayCell(const FlatScene& flat, size_t triangle);

class RayScene {
  public:
    // Builds the BVHs (robust) over the flat scene, one per cell (kRayCellSize). Keeps a reference
    // to `scene`: it must outlive the RayScene. With `alphaFrom` (the world `scene` was flattened
    // from), the alpha-masked materials (Material::alphaCutoff > 0) are cut out: a hit where
    // alphaCovers() is false is skipped by every query (an Embree intersection and occlusion
    // filter). Their materials and base-colour textures are copied, so the world need not outlive
    // the RayScene.
    explicit RayScene(const FlatScene& scene, const World* alphaFrom = nullptr);
    ~RayScene();
    RayScene(const RayScene&) = delete;
    RayScene& operator=(const RayScene&) = delete;

    const FlatScene& scene() const { return *scene_; }
    bool hasAlphaMasks() const; // some triangles are alpha-masked (built with alphaFrom)

    // Closest hit along origin + t*dir, t in [tnear, tfar]; dir need not be unit (t is in its
    // units). Of hits at the same t, the triangle with the smallest index in the whole world
    // (FlatScene::worldTriangle), whatever order the BVH meets them in.
    RayHit intersect(vec3 origin, vec3 dir, float tnear = 0.0f, float tfar = 1e30f) const;
    // True when anything blocks the segment [tnear, tfar].
    bool occluded(vec3 origin, vec3 dir, float tnear = 0.0f, float tfar = 1e30f) const;

    // Sets of up to 16 rays: count rays read from the arrays; hits[i] / blocked[i] receive the
    // results, each exactly what intersect() / occluded() give for that ray alone (traced one by
    // one: Embree's packet traversal switches between kernels by how many rays of the packet
    // reach a node, which depends on the BVH, and its kernels differ at edges).
    void intersect16(int count, const vec3* origins, const vec3* dirs, float tnear, float tfar,
                     RayHit* hits) const;
    void occluded16(int count, const vec3* origins, const vec3* dirs, float tnear, float tfar,
                    bool* blocked) const;

    // Interpolated shading normal, UV and material at a hit.
    vec3 shadingNormal(const RayHit& hit) const;
    vec2 uv(const RayHit& hit) const;
    uint32_t material(const RayHit& hit) const { return scene_->triangleMaterial[hit.triangle]; }
    vec3 hitPosition(vec3 origin, vec3 dir, const RayHit& hit) const {
        return origin + dir * hit.t;
    }

  private:
    struct Impl;
    const FlatScene* scene_;
    std::unique_ptr<Impl> impl_;
};

} // namespace meridian::scene
