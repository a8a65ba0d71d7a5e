// The capture (docs/baker.md, "Capture"): what each probe sees, once, as a compact cube G-buffer
// (hit position, normal facing the probe, albedo), traced 16 texels per Embree packet. Texels
// whose ray leaves the capture distance see nothing (no bounce light from them).
#include "bake/stages.h"

#include "core/world.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>

namespace meridian::bake::detail {

void CaptureBatch::resize(size_t probes, uint32_t perProbe) {
    texelsPerProbe = perProbe;
    const size_t n = probes * perProbe;
    hitCount.assign(probes, 0);
    texel.resize(n);
    position.resize(n);
    normal.resize(n);
    albedo.resize(n);
    backfaceSolidAngle.assign(probes, 0.0f);
    rays = 0;
}

void captureProbes(const BakeScene& scene, const BakeSettings& settings, const CubeLayout& cube,
                   const std::vector<PlacedProbe>& probes, CaptureBatch& batch) {
    const uint32_t texels = cube.texelCount();
    batch.resize(probes.size(), texels);
    const RayScene& rays = *scene.rays;
    const World& world = *scene.world;
    const FlatScene& flat = *scene.flat;
    const bool hasUv = !flat.uvs.empty();
    const float distance = settings.captureDistance;
    std::atomic<uint64_t> rayCount{0};

    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, probes.size(), 4), [&](const tbb::blocked_range<size_t>& r) {
            uint64_t localRays = 0;
            for (size_t p = r.begin(); p != r.end(); ++p) {
                const vec3 origin = probes[p].position;
                const size_t base = p * texels;
                uint32_t hits = 0;
                float backface = 0.0f;
                vec3 origins[16];
                for (int i = 0; i < 16; ++i) origins[i] = origin;
                RayHit packet[16];
                for (uint32_t first = 0; first < texels; first += 16) {
                    const int count = int(std::min<uint32_t>(16, texels - first));
                    rays.intersect16(count, origins, &cube.direction[first], 0.0f, distance,
                                     packet);
                    localRays += uint64_t(count);
                    for (int i = 0; i < count; ++i) {
                        const RayHit& h = packet[i];
                        if (!h.hit()) continue;
                        const uint32_t t = first + uint32_t(i);
                        const vec3 d = cube.direction[t];
                        const uint32_t mat = rays.material(h);
                        const bool doubleSided =
                            mat < world.materials.size() && world.materials[mat].doubleSided;
                        vec3 ng = h.geometricNormal;
                        if (glm::dot(ng, d) > 0.0f) {
                            // The back of a triangle: inside a closed solid unless the material is
                            // meant to be seen from both sides (cloth, leaves).
                            if (!doubleSided) backface += cube.solidAngle[t];
                            ng = -ng;
                        }
                        vec3 sn = rays.shadingNormal(h);
                        if (glm::dot(sn, ng) < 0.0f) sn = -sn;
                        const size_t k = base + hits;
                        batch.texel[k] = t;
                        batch.position[k] = origin + d * h.t;
                        batch.normal[k] = sn;
                        batch.albedo[k] = hasUv ? sampleBaseColor(world, mat, rays.uv(h))
                                                : sampleBaseColor(world, mat, vec2(0.0f));
                        ++hits;
                    }
                }
                batch.hitCount[p] = hits;
                batch.backfaceSolidAngle[p] = backface;
            }
            rayCount += localRays;
        });
    batch.rays = rayCount.load();
}

} // namespace meridian::bake::detail
