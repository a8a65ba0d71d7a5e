#include "bake/reference.h"

#include "shaders/shared/basis.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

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

} // namespace

ReferenceResult referenceIrradiance(const BakeScene& scene, const BakeSettings& settings,
                                    vec3 probe, vec3 lightDirection, uint32_t samples,
                                    uint64_t seed) {
    const RayScene& rays = *scene.rays;
    const World& world = *scene.world;
    const bool hasUv = !scene.flat->uvs.empty();
    const vec3 l = glm::normalize(lightDirection);
    const uint32_t side = std::max(1u, uint32_t(std::sqrt(double(samples))));
    const uint32_t total = side * side;
    ReferenceResult result;
    for (int bi = 0; bi < 4; ++bi) {
        const vec3 bdir = shared::basisDirection(bi);
        vec3 tx, ty;
        frame(bdir, &tx, &ty);
        // Per stratum row: sum and sum of squares of the radiance estimate (RGB).
        std::vector<double> sum(size_t(side) * 3, 0.0), sum2(size_t(side) * 3, 0.0);
        tbb::parallel_for(
            tbb::blocked_range<uint32_t>(0, side), [&](const tbb::blocked_range<uint32_t>& r) {
                for (uint32_t row = r.begin(); row != r.end(); ++row) {
                    SplitMix64 rng{seed * 0x9E3779B97F4A7C15ull + uint64_t(bi) * 1000003ull + row};
                    double s[3] = {0, 0, 0}, s2[3] = {0, 0, 0};
                    for (uint32_t first = 0; first < side; first += 16) {
                        const int count = int(std::min<uint32_t>(16, side - first));
                        vec3 o[16], d[16];
                        for (int i = 0; i < count; ++i) {
                            // Cosine-weighted about b (Malley's method): a uniform point on the
                            // disk lifted to the hemisphere; pdf = cos / pi, so E = pi * mean(L).
                            const float u1 =
                                (float(first + uint32_t(i)) + rng.uniform()) / float(side);
                            const float u2 = (float(row) + rng.uniform()) / float(side);
                            const float rad = std::sqrt(u1), phi = 2.0f * kPi * u2;
                            const float x = rad * std::cos(phi), y = rad * std::sin(phi);
                            const float z = std::sqrt(std::max(0.0f, 1.0f - u1));
                            o[i] = probe;
                            d[i] = glm::normalize(tx * x + ty * y + bdir * z);
                        }
                        RayHit hits[16];
                        rays.intersect16(count, o, d, 0.0f, settings.captureDistance, hits);
                        vec3 so[16], sd[16], radiance[16];
                        float ndl[16];
                        int lane[16], m = 0;
                        for (int i = 0; i < count; ++i) {
                            radiance[i] = vec3(0.0f);
                            if (!hits[i].hit()) continue;
                            vec3 ng = hits[i].geometricNormal;
                            if (glm::dot(ng, d[i]) > 0.0f) ng = -ng;
                            vec3 sn = rays.shadingNormal(hits[i]);
                            if (glm::dot(sn, ng) < 0.0f) sn = -sn;
                            const uint32_t mat = rays.material(hits[i]);
                            const vec3 albedo = hasUv
                                                    ? sampleBaseColor(world, mat, rays.uv(hits[i]))
                                                    : sampleBaseColor(world, mat, vec2(0.0f));
                            const vec3 p = probe + d[i] * hits[i].t;
                            radiance[i] = albedo / kPi; // times the irradiance, below
                            ndl[i] = glm::dot(sn, l);
                            if (ndl[i] > 0.0f) {
                                so[m] = p + ng * 1e-3f;
                                sd[m] = l;
                                lane[m++] = i;
                            } else {
                                radiance[i] *= settings.ambient;
                            }
                        }
                        bool blocked[16] = {};
                        if (m > 0) rays.occluded16(m, so, sd, 1e-4f, 1e30f, blocked);
                        for (int k = 0; k < m; ++k) {
                            const int i = lane[k];
                            radiance[i] *= (blocked[k] ? 0.0f : ndl[i]) + settings.ambient;
                        }
                        for (int i = 0; i < count; ++i)
                            for (int c = 0; c < 3; ++c) {
                                const double e = double(kPi) * radiance[i][c];
                                s[c] += e;
                                s2[c] += e * e;
                            }
                    }
                    for (int c = 0; c < 3; ++c) {
                        sum[size_t(row) * 3 + c] = s[c];
                        sum2[size_t(row) * 3 + c] = s2[c];
                    }
                }
            });
        double s[3] = {0, 0, 0}, s2[3] = {0, 0, 0};
        for (uint32_t row = 0; row < side; ++row)
            for (int c = 0; c < 3; ++c) {
                s[c] += sum[size_t(row) * 3 + c];
                s2[c] += sum2[size_t(row) * 3 + c];
            }
        for (int c = 0; c < 3; ++c) {
            const double mean = s[c] / total;
            const double var = std::max(0.0, s2[c] / total - mean * mean);
            result.irradiance[bi][c] = float(mean);
            // Stratification only lowers the variance, so this is an upper bound.
            result.stdError[bi][c] = float(std::sqrt(var / total));
        }
        result.rays += uint64_t(total) * 2;
    }
    return result;
}

} // namespace meridian::bake
