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

class RayScene {
  public:
    // Builds the BVH (high quality, robust) over the flat scene. Keeps a reference to `scene`:
    // it must outlive the RayScene. With `alphaFrom` (the world `scene` was flattened from), the
    // alpha-masked materials (Material::alphaCutoff > 0) are cut out: a hit where alphaCovers()
    // is false is skipped by every query (an Embree intersection and occlusion filter). Their
    // materials and base-colour textures are copied, so the world need not outlive the RayScene.
    explicit RayScene(const FlatScene& scene, const World* alphaFrom = nullptr);
    ~RayScene();
    RayScene(const RayScene&) = delete;
    RayScene& operator=(const RayScene&) = delete;

    const FlatScene& scene() const { return *scene_; }
    bool hasAlphaMasks() const; // some triangles are alpha-masked (built with alphaFrom)

    // Closest hit along origin + t*dir, t in [tnear, tfar]; dir need not be unit (t is in its
    // units).
    RayHit intersect(vec3 origin, vec3 dir, float tnear = 0.0f, float tfar = 1e30f) const;
    // True when anything blocks the segment [tnear, tfar].
    bool occluded(vec3 origin, vec3 dir, float tnear = 0.0f, float tfar = 1e30f) const;

    // Packets of up to 16 rays (Embree's rtcIntersect16 / rtcOccluded16): count rays read from the
    // arrays; hits[i] / blocked[i] receive the results. Faster than single rays for coherent sets.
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
