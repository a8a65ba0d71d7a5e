#include "bake/reference.h"

#include "shaders/shared/basis.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cmath>

namespace meridian::bake {

namespace {

// SplitMix64 (Steele, Lea, Flood, "Fast splittable pseudorandom number generators", 2014):
// a tiny, well-mixed generator; one stream per stratum row keeps the result thread-independent.
struct SplitMix64 {
    uint64_t state;
    uint64_t next() {
        uint64_t z = (state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    float uniform() { return float(next() >> 40) * (1.0f / 16777216.0f); }
};

// Orthonormal frame around a unit vector (Duff et al., "Building an orthonormal basis,
// revisited", JCGT 2017).
void frame(vec3 n, vec3* t, vec3* b) {
    const float sign = std::copysign(1.0f, n.z);
    const float a = -1.0f / (sign + n.z);
    const float c = n.x * n.y * a;
    *t = vec3(1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x);
    *b = vec3(c, sign + n.y * n.y * a, -n.y);
}

// A cosine-weighted direction about unit n (Malley's method: a uniform point on the disk lifted
// to the hemisphere; pdf = cos / pi).
vec3 cosineDirection(vec3 n, float u1, float u2) {
    vec3 tx, ty;
    frame(n, &tx, &ty);
    const float rad = std::sqrt(u1), phi = 2.0f * kPi * u2;
    const float z = std::sqrt(std::max(0.0f, 1.0f - u1));
    return glm::normalize(tx * (rad * std::cos(phi)) + ty * (rad * std::sin(phi)) + n * z);
}

// What every path of the reference needs to know about the scene.
struct PathContext {
    const scene::RayScene& rays;
    const World& world;
    bool hasUv;
    vec3 light;
    float captureDistance, ambient;
    uint32_t maxSurfaces;
};

// Up to 16 paths traced together (one Embree packet), and which of them are still going.
struct Packet {
    vec3 o[16], d[16], beta[16], sun[16], sky[16];
    int lane[16];
    int count = 0, active = 0;
};

// Stage 1: the packet's first directions, stratified cells (first + i, row) of the side x side
// grid, jittered, mapped to cosine-weighted directions about the basis direction.
void startPacket(vec3 probe, vec3 bdir, uint32_t row, uint32_t first, uint32_t side,
                 SplitMix64& rng, Packet& pk) {
    pk.count = int(std::min<uint32_t>(16, side - first));
    pk.active = pk.count;
    for (int i = 0; i < pk.count; ++i) {
        const float u1 = (float(first + uint32_t(i)) + rng.uniform()) / float(side);
        const float u2 = (float(row) + rng.uniform()) / float(side);
        pk.o[i] = probe;
        pk.d[i] = cosineDirection(bdir, u1, u2);
        pk.beta[i] = vec3(1.0f);
        pk.sun[i] = pk.sky[i] = vec3(0.0f);
        pk.lane[i] = i;
    }
}

// Stage 2: segment `seg` of the active paths (it leaves the seg-th surface): escape to the sky,
// or a surface that adds its next-event estimate of the light and continues cosine-weighted.
// Returns the rays traced.
uint64_t traceSegment(const PathContext& cx, uint32_t seg, SplitMix64& walk, Packet& pk) {
    vec3 po[16], pd[16];
    for (int a = 0; a < pk.active; ++a) po[a] = pk.o[pk.lane[a]], pd[a] = pk.d[pk.lane[a]];
    scene::RayHit hits[16];
    cx.rays.intersect16(pk.active, po, pd, 0.0f, cx.captureDistance, hits);
    uint64_t traced = uint64_t(pk.active);
    vec3 so[16], sd[16];
    float ndl[16];
    int shadowLane[16], m = 0, next = 0, nextLane[16];
    for (int a = 0; a < pk.active; ++a) {
        const int i = pk.lane[a];
        if (!hits[a].hit()) {
            if (pd[a].z > 0.0f) pk.sky[i] += pk.beta[i];
            continue;
        }
        if (seg == cx.maxSurfaces) continue;
        vec3 g = hits[a].geometricNormal;
        if (glm::dot(g, pd[a]) > 0.0f) g = -g;
        vec3 n = cx.rays.shadingNormal(hits[a]);
        if (glm::dot(n, g) < 0.0f) n = -n;
        const uint32_t mat = cx.rays.material(hits[a]);
        const vec3 albedo = cx.hasUv ? sampleBaseColor(cx.world, mat, cx.rays.uv(hits[a]))
                                     : sampleBaseColor(cx.world, mat, vec2(0.0f));
        const vec3 p = po[a] + pd[a] * hits[a].t;
        // pi * (albedo / pi) * E at this surface, times what the path picked up before: each
        // cosine-weighted continuation is an estimate of E / pi, so the throughput is the albedo
        // product.
        pk.beta[i] *= albedo;
        pk.sun[i] += pk.beta[i] * cx.ambient;
        const float nl = glm::dot(n, cx.light);
        if (nl > 0.0f) {
            so[m] = p + g * 1e-3f;
            sd[m] = cx.light;
            ndl[m] = nl;
            shadowLane[m++] = i;
        }
        pk.o[i] = p + g * 1e-3f;
        pk.d[i] = cosineDirection(n, walk.uniform(), walk.uniform());
        nextLane[next++] = i;
    }
    bool blocked[16] = {};
    if (m > 0) cx.rays.occluded16(m, so, sd, 1e-4f, 1e30f, blocked);
    traced += uint64_t(m);
    for (int k = 0; k < m; ++k)
        if (!blocked[k]) pk.sun[shadowLane[k]] += pk.beta[shadowLane[k]] * ndl[k];
    std::copy(nextLane, nextLane + next, pk.lane);
    pk.active = next;
    return traced;
}

// Stage 3: one stratum row of basis direction bi: the sums and sums of squares of the estimates
// (RGB; sun then sky) into s[6], s2[6]. Returns the rays traced.
uint64_t traceRow(const PathContext& cx, vec3 probe, vec3 bdir, int bi, uint32_t row, uint32_t side,
                  uint64_t seed, double s[6], double s2[6]) {
    SplitMix64 rng{seed * 0x9E3779B97F4A7C15ull + uint64_t(bi) * 1000003ull + row};
    // The continuations draw from their own stream, so that the first bounce uses the very
    // samples it did before bounces existed.
    SplitMix64 walk{rng.state ^ 0xD1B54A32D192ED03ull};
    uint64_t traced = 0;
    for (uint32_t first = 0; first < side; first += 16) {
        Packet pk;
        startPacket(probe, bdir, row, first, side, rng, pk);
        // Segment k leaves the (k-1)-th surface; a path that escapes upwards after at most
        // maxSurfaces surfaces sees the sky.
        for (uint32_t seg = 0; seg <= cx.maxSurfaces && pk.active > 0; ++seg)
            traced += traceSegment(cx, seg, walk, pk);
        for (int i = 0; i < pk.count; ++i)
            for (int c = 0; c < 3; ++c) {
                const double e = pk.sun[i][c], k = pk.sky[i][c];
                s[c] += e;
                s2[c] += e * e;
                s[3 + c] += k;
                s2[3 + c] += k * k;
            }
    }
    return traced;
}

} // namespace

ReferenceNormals referenceIrradianceAt(const BakeScene& scene, const BakeSettings& settings,
                                       vec3 probe, vec3 lightDirection,
                                       const std::vector<vec3>& normals, uint32_t samples,
                                       uint64_t seed, uint32_t bounces) {
    const PathContext cx{*scene.rays,
                         *scene.world,
                         !scene.flat->uvs.empty(),
                         glm::normalize(lightDirection),
                         settings.captureDistance,
                         settings.ambient,
                         std::max(1u, bounces)};
    const uint32_t side = std::max(1u, uint32_t(std::sqrt(double(samples))));
    const uint32_t total = side * side;
    ReferenceNormals result;
    for (auto* v : {&result.irradiance, &result.stdError, &result.sky, &result.skyStdError})
        v->assign(normals.size(), vec3(0.0f));
    std::atomic<uint64_t> rayCount{0};
    for (size_t bi = 0; bi < normals.size(); ++bi) {
        const vec3 bdir = normals[bi];
        // Per stratum row: sum and sum of squares of the estimates (RGB; sun then sky).
        std::vector<double> sum(size_t(side) * 6, 0.0), sum2(size_t(side) * 6, 0.0);
        tbb::parallel_for(
            tbb::blocked_range<uint32_t>(0, side), [&](const tbb::blocked_range<uint32_t>& r) {
                uint64_t localRays = 0;
                for (uint32_t row = r.begin(); row != r.end(); ++row)
                    localRays += traceRow(cx, probe, bdir, int(bi), row, side, seed,
                                          &sum[size_t(row) * 6], &sum2[size_t(row) * 6]);
                rayCount += localRays;
            });
        double s[6] = {}, s2[6] = {};
        for (uint32_t row = 0; row < side; ++row)
            for (int c = 0; c < 6; ++c) {
                s[c] += sum[size_t(row) * 6 + c];
                s2[c] += sum2[size_t(row) * 6 + c];
            }
        for (int c = 0; c < 6; ++c) {
            const double mean = s[c] / total;
            const double var = std::max(0.0, s2[c] / total - mean * mean);
            // Stratification only lowers the variance, so this is an upper bound.
            const float se = float(std::sqrt(var / total));
            if (c < 3) {
                result.irradiance[bi][c] = float(mean);
                result.stdError[bi][c] = se;
            } else {
                result.sky[bi][c - 3] = float(mean);
                result.skyStdError[bi][c - 3] = se;
            }
        }
    }
    result.rays = rayCount.load();
    return result;
}

ReferenceResult referenceIrradiance(const BakeScene& scene, const BakeSettings& settings,
                                    vec3 probe, vec3 lightDirection, uint32_t samples,
                                    uint64_t seed, uint32_t bounces) {
    std::vector<vec3> dirs;
    for (int bi = 0; bi < 4; ++bi) dirs.push_back(shared::basisDirection(bi));
    const ReferenceNormals r =
        referenceIrradianceAt(scene, settings, probe, lightDirection, dirs, samples, seed, bounces);
    ReferenceResult result;
    for (size_t bi = 0; bi < 4; ++bi) {
        result.irradiance[bi] = r.irradiance[bi];
        result.stdError[bi] = r.stdError[bi];
        result.sky[bi] = r.sky[bi];
        result.skyStdError[bi] = r.skyStdError[bi];
    }
    result.rays = r.rays;
    return result;
}

} // namespace meridian::bake
