// Relighting (docs/baker.md, "Relight" and "Projection"): per sector and baked time one
// orthographic shadow map along the light, shared by the sector's probes; each captured texel is
// shaded as a diffuse surface under the normalized white light, then projected onto the 4 basis
// directions with exact cube texel solid angles.
#include "bake/stages.h"

#include "core/error.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cmath>

namespace meridian::bake::detail {

namespace {

// Normal offset in shadow-map texels, scaled by sin(angle between n and l): with 2x2 PCF the taps
// lie up to 1.5 * sqrt(2) ~ 2.1 texels from the point, where a plane tilted by theta is
// 2.1 * texel * tan(theta) deeper; offsetting along n by 2.2 * texel * sin(theta) moves the point
// d / cos(theta) above its own plane along the light, which covers that (docs/baker.md).
constexpr float kNormalOffsetTexels = 2.2f;
// Constant offsets (metres) for floating-point noise in the traced depth.
constexpr float kNormalOffsetMin = 0.01f;
constexpr float kDepthBias = 0.02f;

} // namespace

float ShadowMap::visibility(vec3 p, vec3 n, float ndotl) const {
    const float sinTheta = std::sqrt(std::max(0.0f, 1.0f - ndotl * ndotl));
    const vec3 q = p + n * (kNormalOffsetTexels * texel * sinTheta + kNormalOffsetMin);
    const float depthQ = top - glm::dot(q, light) - kDepthBias;
    const float fx = glm::dot(q, axisU) / texel - 0.5f - float(x0);
    const float fy = glm::dot(q, axisV) / texel - 0.5f - float(y0);
    const float x0f = std::floor(fx), y0f = std::floor(fy);
    const float wx = fx - x0f, wy = fy - y0f;
    const int xi = int(x0f), yi = int(y0f);
    auto lit = [&](int x, int y) -> float {
        if (x < 0 || y < 0 || x >= int(width) || y >= int(height)) return 1.0f;
        return depthQ <= depth[size_t(y) * width + size_t(x)] ? 1.0f : 0.0f;
    };
    const float l00 = lit(xi, yi), l10 = lit(xi + 1, yi);
    const float l01 = lit(xi, yi + 1), l11 = lit(xi + 1, yi + 1);
    const float a = l00 + wx * (l10 - l00);
    const float b = l01 + wx * (l11 - l01);
    return a + wy * (b - a);
}

uint64_t buildShadowMap(const RayScene& rays, const Aabb& worldBounds, vec3 light, float texel,
                        const std::vector<vec3>& points, ShadowMap& map) {
    const vec3 l = glm::normalize(light);
    const vec3 ref = std::abs(l.z) < 0.9f ? vec3(0, 0, 1) : vec3(1, 0, 0);
    map.light = l;
    map.axisU = glm::normalize(glm::cross(ref, l));
    map.axisV = glm::cross(l, map.axisU);
    float umin = INFINITY, umax = -INFINITY, vmin = INFINITY, vmax = -INFINITY;
    float lmin = INFINITY;
    for (const vec3& p : points) {
        const float u = glm::dot(p, map.axisU), v = glm::dot(p, map.axisV);
        umin = std::min(umin, u), umax = std::max(umax, u);
        vmin = std::min(vmin, v), vmax = std::max(vmax, v);
        lmin = std::min(lmin, glm::dot(p, l));
    }
    map.depth.clear();
    map.width = map.height = 0;
    if (points.empty()) return 0;
    // Margin: the PCF footprint plus the largest normal offset.
    const float margin = 4.0f * texel;
    umin -= margin, vmin -= margin, umax += margin, vmax += margin;
    // Texels lie on one lattice in light space (multiples of the texel, itself the requested size
    // times a power of two when the map would exceed kMaxShadowMapTexels), so two maps of the same
    // light that overlap trace the very same rays there: an --update rebake sees the same shadows.
    float size = texel;
    while (double(umax - umin) / size * double(vmax - vmin) / size > double(kMaxShadowMapTexels))
        size *= 2.0f;
    map.texel = size;
    const float ix0 = std::floor(umin / size), iy0 = std::floor(vmin / size);
    map.x0 = int64_t(ix0);
    map.y0 = int64_t(iy0);
    map.width = std::max(1u, uint32_t(std::ceil(umax / size) - ix0));
    map.height = std::max(1u, uint32_t(std::ceil(vmax / size) - iy0));
    float top = -INFINITY;
    for (int c = 0; c < 8; ++c) {
        vec3 corner((c & 1) ? worldBounds.max.x : worldBounds.min.x,
                    (c & 2) ? worldBounds.max.y : worldBounds.min.y,
                    (c & 4) ? worldBounds.max.z : worldBounds.min.z);
        top = std::max(top, glm::dot(corner, l));
    }
    map.top = top + 1.0f;
    const float tfar = map.top - lmin + 1.0f;
    map.depth.assign(size_t(map.width) * map.height, INFINITY);
    const uint32_t w = map.width;
    tbb::parallel_for(
        tbb::blocked_range<uint32_t>(0, map.height, 8), [&](const tbb::blocked_range<uint32_t>& r) {
            vec3 o[16], d[16];
            RayHit hits[16];
            for (int i = 0; i < 16; ++i) d[i] = -l;
            for (uint32_t y = r.begin(); y != r.end(); ++y) {
                const float v = (float(map.y0 + int64_t(y)) + 0.5f) * map.texel;
                for (uint32_t x0 = 0; x0 < w; x0 += 16) {
                    const int count = int(std::min<uint32_t>(16, w - x0));
                    for (int i = 0; i < count; ++i) {
                        const float u =
                            (float(map.x0 + int64_t(x0 + uint32_t(i))) + 0.5f) * map.texel;
                        o[i] = map.axisU * u + map.axisV * v + l * map.top;
                    }
                    rays.intersect16(count, o, d, 0.0f, tfar, hits);
                    for (int i = 0; i < count; ++i)
                        if (hits[i].hit()) map.depth[size_t(y) * w + x0 + uint32_t(i)] = hits[i].t;
                }
            }
        });
    return uint64_t(map.width) * map.height;
}

void relightProbes(const BakeSettings& settings, const CaptureBatch& batch,
                   const std::vector<uint32_t>& probeSector,
                   const std::vector<std::vector<ShadowMap>>& maps, const std::vector<vec3>& lights,
                   std::vector<float>& shade) {
    const size_t probes = batch.hitCount.size();
    const size_t times = lights.size();
    const size_t tpp = batch.texelsPerProbe;
    shade.resize(probes * times * tpp);
    const float ambient = settings.ambient;
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, probes, 4), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t p = r.begin(); p != r.end(); ++p) {
                const size_t base = p * tpp;
                const uint32_t hits = batch.hitCount[p];
                for (size_t t = 0; t < times; ++t) {
                    const ShadowMap& map = maps[probeSector[p]][t];
                    const vec3 l = lights[t];
                    float* out = &shade[(p * times + t) * tpp];
                    for (uint32_t k = 0; k < hits; ++k) {
                        const vec3 n = batch.normal[base + k];
                        const float ndotl = glm::dot(n, l);
                        float e = ambient;
                        if (ndotl > 0.0f)
                            e += ndotl * map.visibility(batch.position[base + k], n, ndotl);
                        out[k] = e;
                    }
                }
            }
        });
}

void projectProbes(const BakeSettings& settings, const CubeLayout& cube, const CaptureBatch& batch,
                   const std::vector<float>& shade, std::vector<ProbeIrradiance>& out) {
    const size_t probes = batch.hitCount.size();
    const size_t times = settings.times.size();
    const size_t tpp = batch.texelsPerProbe;
    out.assign(probes * times, ProbeIrradiance{});
    // Per thread: the 12 products albedo_c * weight_b / pi of each hit texel (channel-major), so
    // that each time is one pass of 12 multiply-adds per texel.
    tbb::enumerable_thread_specific<std::vector<float>> scratch;
    const float invPi = 1.0f / kPi;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, probes, 4),
                      [&](const tbb::blocked_range<size_t>& r) {
                          std::vector<float>& aw = scratch.local();
                          aw.resize(tpp * 12);
                          for (size_t p = r.begin(); p != r.end(); ++p) {
                              const size_t base = p * tpp;
                              const uint32_t hits = batch.hitCount[p];
                              for (uint32_t k = 0; k < hits; ++k) {
                                  const vec3 a = batch.albedo[base + k] * invPi;
                                  const vec4 w = cube.basisWeight[batch.texel[base + k]];
                                  float* dst = &aw[size_t(k) * 12];
                                  for (int c = 0; c < 3; ++c)
                                      for (int b = 0; b < 4; ++b) dst[c * 4 + b] = a[c] * w[b];
                              }
                              for (size_t t = 0; t < times; ++t) {
                                  const float* s = &shade[(p * times + t) * tpp];
                                  float acc[12] = {};
                                  for (uint32_t k = 0; k < hits; ++k) {
                                      const float sk = s[k];
                                      const float* src = &aw[size_t(k) * 12];
                                      for (int j = 0; j < 12; ++j) acc[j] += sk * src[j];
                                  }
                                  ProbeIrradiance& e = out[p * times + t];
                                  for (int c = 0; c < 3; ++c)
                                      for (int b = 0; b < 4; ++b) e.basis[b][c] = acc[c * 4 + b];
                              }
                          }
                      });
}

ivec2 chooseReplacement(ivec2 column, vec3 position, const std::function<bool(ivec2)>& usable,
                        const std::function<vec3(ivec2)>& positionOf) {
    for (int ring = 1; ring <= 2; ++ring) {
        ivec2 best(0);
        float bestD = INFINITY;
        for (int dy = -ring; dy <= ring; ++dy)
            for (int dx = -ring; dx <= ring; ++dx) {
                if (std::max(std::abs(dx), std::abs(dy)) != ring) continue;
                const ivec2 c = column + ivec2(dx, dy);
                if (!usable(c)) continue;
                const vec3 d = positionOf(c) - position;
                const float d2 = glm::dot(d, d);
                if (d2 < bestD) {
                    bestD = d2;
                    best = ivec2(dx, dy);
                }
            }
        if (best != ivec2(0)) return best;
    }
    return ivec2(0);
}

} // namespace meridian::bake::detail
