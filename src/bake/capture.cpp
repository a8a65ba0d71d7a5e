// The capture (docs/baker.md, "Capture"): what each probe sees, once, as a compact cube G-buffer
// (hit position, normal facing the probe, albedo), traced 16 texels per Embree packet. Texels
// whose ray leaves the capture distance see nothing (no bounce light from them).
#include "bake/stages.h"

#include "core/world.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cmath>
#include <cstring>

namespace meridian::bake::detail {

using scene::RayHit;
using scene::RayScene;

void CaptureBatch::resize(size_t probes, uint32_t perProbe) {
    texelsPerProbe = perProbe;
    const size_t n = probes * perProbe;
    hitCount.assign(probes, 0);
    texel.resize(n);
    position.resize(n);
    normal.resize(n);
    albedo.resize(n);
    backfaceSolidAngle.assign(probes, 0.0f);
    next.assign(n, kNextNone);
    nextPosition.resize(n);
    nextNormal.resize(n);
    nextAlbedo.resize(n);
    thirdSky.assign(n, 0);
    rays = 0;
}

namespace {

// SplitMix64 (Steele, Lea, Flood, "Fast splittable pseudorandom number generators", 2014).
uint64_t mix64(uint64_t z) {
    z += 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

float unitFloat(uint64_t bits) {
    return float(bits >> 40) * (1.0f / 16777216.0f);
}

uint32_t floatBits(float f) {
    uint32_t u;
    std::memcpy(&u, &f, 4);
    return u;
}

// A cosine-weighted direction about unit n (Malley's method; frame of Duff et al., "Building an
// orthonormal basis, revisited", JCGT 2017).
vec3 cosineAbout(vec3 n, float u1, float u2) {
    const float sign = std::copysign(1.0f, n.z);
    const float a = -1.0f / (sign + n.z);
    const float c = n.x * n.y * a;
    const vec3 t(1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x);
    const vec3 b(c, sign + n.y * n.y * a, -n.y);
    const float rad = std::sqrt(u1), phi = 2.0f * kPi * u2;
    const float z = std::sqrt(std::max(0.0f, 1.0f - u1));
    return glm::normalize(t * (rad * std::cos(phi)) + b * (rad * std::sin(phi)) + n * z);
}

} // namespace

void captureProbes(const BakeScene& scene, const BakeSettings& settings, uint32_t bounces,
                   const CubeLayout& cube, const std::vector<PlacedProbe>& probes,
                   CaptureBatch& batch) {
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

                // One continuation per hit, its direction a hash of the probe's position and the
                // texel, so that any probe bakes the same wherever and however it is scheduled.
                const uint64_t seed =
                    mix64((uint64_t(floatBits(origin.x)) << 32) ^ floatBits(origin.y) ^
                          (uint64_t(floatBits(origin.z)) << 16));
                vec3 o[16], d[16];
                for (uint32_t first = 0; first < hits; first += 16) {
                    const int count = int(std::min<uint32_t>(16, hits - first));
                    for (int i = 0; i < count; ++i) {
                        const size_t k = base + first + uint32_t(i);
                        const uint64_t h1 = mix64(seed ^ (uint64_t(batch.texel[k]) * 2 + 1));
                        const uint64_t h2 = mix64(h1);
                        o[i] = batch.position[k] + batch.normal[k] * 1e-3f;
                        d[i] = cosineAbout(batch.normal[k], unitFloat(h1), unitFloat(h2));
                    }
                    rays.intersect16(count, o, d, 1e-3f, distance, packet);
                    localRays += uint64_t(count);
                    for (int i = 0; i < count; ++i) {
                        const size_t k = base + first + uint32_t(i);
                        const RayHit& h = packet[i];
                        if (!h.hit()) {
                            batch.next[k] = d[i].z > 0.0f ? kNextSky : kNextNone;
                            continue;
                        }
                        vec3 ng = h.geometricNormal;
                        if (glm::dot(ng, d[i]) > 0.0f) ng = -ng;
                        vec3 sn = rays.shadingNormal(h);
                        if (glm::dot(sn, ng) < 0.0f) sn = -sn;
                        const uint32_t mat = rays.material(h);
                        batch.next[k] = kNextHit;
                        batch.nextPosition[k] = o[i] + d[i] * h.t;
                        batch.nextNormal[k] = sn;
                        batch.nextAlbedo[k] = hasUv ? sampleBaseColor(world, mat, rays.uv(h))
                                                    : sampleBaseColor(world, mat, vec2(0.0f));
                    }
                }
                if (bounces < 2) continue;
                // From each continuation point, one more ray: does the sky light it?
                size_t lanes[16];
                int count = 0;
                auto flush = [&] {
                    if (count == 0) return;
                    rays.intersect16(count, o, d, 1e-3f, distance, packet);
                    localRays += uint64_t(count);
                    for (int i = 0; i < count; ++i)
                        batch.thirdSky[lanes[i]] = !packet[i].hit() && d[i].z > 0.0f ? 1 : 0;
                    count = 0;
                };
                for (size_t k = base; k < base + hits; ++k) {
                    if (batch.next[k] != kNextHit) continue;
                    const uint64_t h1 = mix64(seed ^ (uint64_t(batch.texel[k]) * 2 + 2));
                    const uint64_t h2 = mix64(h1);
                    o[count] = batch.nextPosition[k] + batch.nextNormal[k] * 1e-3f;
                    d[count] = cosineAbout(batch.nextNormal[k], unitFloat(h1), unitFloat(h2));
                    lanes[count++] = k;
                    if (count == 16) flush();
                }
                flush();
            }
            rayCount += localRays;
        });
    batch.rays = rayCount.load();
}

} // namespace meridian::bake::detail
