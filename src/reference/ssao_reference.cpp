#include "reference/ssao_reference.h"

#include "core/error.h"
#include "shaders/shared/ssao.h"

#include <algorithm>
#include <cmath>

namespace meridian::reference {

namespace {

uint32_t hash32(uint32_t x) {
    // A 32-bit integer hash (Wellons, "Prospecting for Hash Functions", 2018: lowbias32).
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

float unit(uint32_t x) {
    return float(x >> 8) * (1.0f / 16777216.0f);
}

void checkSizes(const ImageF& a, const ImageF& b, const char* what) {
    if (a.width != b.width || a.height != b.height)
        fail("{}: images are {}x{} and {}x{}; they must be the same size", what, a.width, a.height,
             b.width, b.height);
}

} // namespace

ImageF referenceAo(const scene::RayScene& scene, const ImageF& position, const ImageF& normal,
                   float radius, uint32_t rays, uint32_t seed) {
    checkSizes(position, normal, "referenceAo");
    if (rays == 0) fail("referenceAo: ray count must be at least 1");
    if (!(radius > 0.0f)) fail("referenceAo: radius {} must be positive", radius);
    ImageF out = makeImageF(position.width, position.height, vec4(1.0f));
    // Stratified disc samples: a rays_u x rays_v grid of jittered cells (rays rounded to the grid).
    const uint32_t side = std::max(1u, uint32_t(std::lround(std::sqrt(double(rays)))));
    const uint32_t count = side * side;
    std::vector<vec3> origins(16), dirs(16);
    bool hits[16];
    for (uint32_t y = 0; y < position.height; ++y)
        for (uint32_t x = 0; x < position.width; ++x) {
            const float* pos = position.pixel(x, y);
            if (pos[3] <= 0.0f) continue;
            const vec3 p(pos[0], pos[1], pos[2]);
            const float* nn = normal.pixel(x, y);
            const vec3 n = glm::normalize(vec3(nn[0], nn[1], nn[2]));
            const vec3 t = shared::ssaoTangent(n);
            const vec3 b = glm::cross(n, t);
            // Offset off the surface: float precision at these coordinates is ~1e-5 m.
            const vec3 origin = p + n * (1e-3f + 1e-5f * glm::length(p));
            uint32_t h = hash32(seed * 0x9e3779b9u ^ hash32(x * 73856093u ^ y * 19349663u));
            uint32_t occluded = 0;
            for (uint32_t first = 0; first < count; first += 16) {
                const int batch = int(std::min<uint32_t>(16, count - first));
                for (int i = 0; i < batch; ++i) {
                    const uint32_t j = first + uint32_t(i);
                    h = hash32(h);
                    const float u1 = (float(j % side) + unit(h)) / float(side);
                    h = hash32(h);
                    const float u2 = (float(j / side) + unit(h)) / float(side);
                    // Malley: a uniform point of the unit disc lifted onto the hemisphere.
                    const float rho = std::sqrt(u1);
                    const float phi = 2.0f * float(M_PI) * u2;
                    const vec3 d(rho * std::cos(phi), rho * std::sin(phi),
                                 std::sqrt(std::max(0.0f, 1.0f - u1)));
                    origins[size_t(i)] = origin;
                    dirs[size_t(i)] = t * d.x + b * d.y + n * d.z;
                }
                scene.occluded16(batch, origins.data(), dirs.data(), 0.0f, radius, hits);
                for (int i = 0; i < batch; ++i) occluded += hits[i] ? 1u : 0u;
            }
            const float ao = 1.0f - float(occluded) / float(count);
            float* o = out.pixel(x, y);
            o[0] = o[1] = o[2] = ao;
        }
    return out;
}

double aoMeanSquaredError(const ImageF& a, const ImageF& b, const ImageF& position) {
    checkSizes(a, b, "aoMeanSquaredError");
    checkSizes(a, position, "aoMeanSquaredError");
    double sum = 0.0;
    size_t n = 0;
    for (uint32_t y = 0; y < a.height; ++y)
        for (uint32_t x = 0; x < a.width; ++x) {
            if (position.pixel(x, y)[3] <= 0.0f) continue;
            const double d = double(a.pixel(x, y)[0]) - double(b.pixel(x, y)[0]);
            sum += d * d;
            ++n;
        }
    if (n == 0) fail("aoMeanSquaredError: no pixel has geometry");
    return sum / double(n);
}

} // namespace meridian::reference
