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


// Light-space axes: u and v span the plane perpendicular to the light.
void lightFrame(vec3 l, vec3* u, vec3* v) {
    const vec3 ref = std::abs(l.z) < 0.9f ? vec3(0, 0, 1) : vec3(1, 0, 0);
    *u = glm::normalize(glm::cross(ref, l));
    *v = glm::cross(l, *u);
}

// Depth origin above every corner of the world along the light, and the depth below all of it.
void depthRange(const Aabb& b, vec3 l, float* top, float* far) {
    float hi = -INFINITY, lo = INFINITY;
    for (int c = 0; c < 8; ++c) {
        const vec3 corner((c & 1) ? b.max.x : b.min.x, (c & 2) ? b.max.y : b.min.y,
                          (c & 4) ? b.max.z : b.min.z);
        hi = std::max(hi, glm::dot(corner, l));
        lo = std::min(lo, glm::dot(corner, l));
    }
    *top = hi + 1.0f;
    *far = hi - lo + 2.0f;
}

// Traces rows [y0, y0 + rows) x columns [x0, x0 + cols) of the lattice into depth (row stride
// `stride`), 16 parallel rays per packet.
void traceLattice(const RayScene& rays, vec3 l, vec3 axisU, vec3 axisV, float texel, float top,
                  float tfar, int64_t x0, int64_t y0, uint32_t cols, uint32_t rows, float* depth,
                  size_t stride) {
    vec3 o[16], d[16];
    RayHit hits[16];
    for (int i = 0; i < 16; ++i) d[i] = -l;
    for (uint32_t y = 0; y < rows; ++y) {
        const float v = (float(y0 + int64_t(y)) + 0.5f) * texel;
        for (uint32_t x = 0; x < cols; x += 16) {
            const int count = int(std::min<uint32_t>(16, cols - x));
            for (int i = 0; i < count; ++i) {
                const float u = (float(x0 + int64_t(x) + i) + 0.5f) * texel;
                o[i] = axisU * u + axisV * v + l * top;
            }
            rays.intersect16(count, o, d, 0.0f, tfar, hits);
            for (int i = 0; i < count; ++i)
                depth[size_t(y) * stride + x + uint32_t(i)] = hits[i].hit() ? hits[i].t : INFINITY;
        }
    }
}

} // namespace

ShadowTiles::ShadowTiles(const RayScene& rays, const Aabb& worldBounds, vec3 l, float texelSize)
    : light(glm::normalize(l)), texel(texelSize), rays_(&rays) {
    lightFrame(light, &axisU, &axisV);
    depthRange(worldBounds, light, &top, &tfar);
}

ShadowTiles::Rect ShadowTiles::cover(const std::vector<vec3>& points) const {
    Rect r;
    if (points.empty()) return r;
    float umin = INFINITY, umax = -INFINITY, vmin = INFINITY, vmax = -INFINITY;
    for (const vec3& p : points) {
        const float u = glm::dot(p, axisU), v = glm::dot(p, axisV);
        umin = std::min(umin, u), umax = std::max(umax, u);
        vmin = std::min(vmin, v), vmax = std::max(vmax, v);
    }
    // Margin: the PCF footprint plus the largest normal offset.
    const float margin = 4.0f * texel;
    r.x0 = int64_t(std::floor((umin - margin) / texel));
    r.y0 = int64_t(std::floor((vmin - margin) / texel));
    r.x1 = std::max(r.x0 + 1, int64_t(std::ceil((umax + margin) / texel)));
    r.y1 = std::max(r.y0 + 1, int64_t(std::ceil((vmax + margin) / texel)));
    return r;
}

ShadowTiles::Rect ShadowTiles::cover(const Aabb& box) const {
    std::vector<vec3> corners;
    for (int c = 0; c < 8; ++c)
        corners.push_back(vec3((c & 1) ? box.max.x : box.min.x, (c & 2) ? box.max.y : box.min.y,
                               (c & 4) ? box.max.z : box.min.z));
    return cover(corners);
}

uint64_t ShadowTiles::ensure(const std::vector<Rect>& rects) {
    std::vector<std::pair<int64_t, int64_t>> missing;
    std::map<uint64_t, bool> seen;
    for (const Rect& r : rects) {
        if (r.empty()) continue;
        for (int64_t ty = tileOf(r.y0); ty <= tileOf(r.y1 - 1); ++ty)
            for (int64_t tx = tileOf(r.x0); tx <= tileOf(r.x1 - 1); ++tx) {
                const uint64_t k = key(tx, ty);
                if (tiles_.count(k) || seen.count(k)) continue;
                seen[k] = true;
                missing.emplace_back(tx, ty);
            }
    }
    std::vector<std::vector<float>> traced(missing.size());
    tbb::parallel_for(size_t(0), missing.size(), [&](size_t i) {
        traced[i].resize(size_t(kTile) * kTile);
        traceLattice(*rays_, light, axisU, axisV, texel, top, tfar, missing[i].first * kTile,
                     missing[i].second * kTile, kTile, kTile, traced[i].data(), kTile);
    });
    for (size_t i = 0; i < missing.size(); ++i)
        tiles_[key(missing[i].first, missing[i].second)] = std::move(traced[i]);
    return uint64_t(missing.size()) * kTile * kTile;
}

void ShadowTiles::assemble(const Rect& r, ShadowMap& map) const {
    map.light = light;
    map.axisU = axisU;
    map.axisV = axisV;
    map.texel = texel;
    map.top = top;
    map.x0 = r.x0;
    map.y0 = r.y0;
    map.width = uint32_t(r.x1 - r.x0);
    map.height = uint32_t(r.y1 - r.y0);
    map.depth.resize(size_t(map.width) * map.height);
    for (int64_t y = r.y0; y < r.y1; ++y) {
        const int64_t ty = tileOf(y);
        for (int64_t x = r.x0; x < r.x1;) {
            const int64_t tx = tileOf(x);
            const std::vector<float>& tile = tiles_.at(key(tx, ty));
            const int64_t end = std::min(r.x1, (tx + 1) * kTile);
            const float* src = &tile[size_t(y - ty * kTile) * kTile + size_t(x - tx * kTile)];
            std::copy(src, src + (end - x),
                      &map.depth[size_t(y - r.y0) * map.width + size_t(x - r.x0)]);
            x = end;
        }
    }
}


uint64_t buildShadowMap(const RayScene& rays, const Aabb& worldBounds, vec3 light, float texel,
                        const std::vector<vec3>& points, ShadowMap& map) {
    // The same lattice as ShadowTiles, with the texel doubled until the map fits
    // kMaxShadowMapTexels.
    float size = texel;
    ShadowTiles frame(rays, worldBounds, light, size);
    ShadowTiles::Rect r = frame.cover(points);
    while (r.texels() > kMaxShadowMapTexels) {
        size *= 2.0f;
        frame = ShadowTiles(rays, worldBounds, light, size);
        r = frame.cover(points);
    }
    map.light = frame.light;
    map.axisU = frame.axisU;
    map.axisV = frame.axisV;
    map.texel = size;
    map.top = frame.top;
    map.x0 = r.x0;
    map.y0 = r.y0;
    map.width = uint32_t(r.x1 - r.x0);
    map.height = uint32_t(r.y1 - r.y0);
    map.depth.assign(size_t(map.width) * map.height, INFINITY);
    if (r.empty()) {
        map.width = map.height = 0;
        return 0;
    }
    tbb::parallel_for(tbb::blocked_range<uint32_t>(0, map.height, 8),
                      [&](const tbb::blocked_range<uint32_t>& rows) {
                          traceLattice(rays, map.light, map.axisU, map.axisV, size, map.top,
                                       frame.tfar, r.x0, r.y0 + int64_t(rows.begin()), map.width,
                                       rows.end() - rows.begin(),
                                       &map.depth[size_t(rows.begin()) * map.width], map.width);
                      });
    return r.texels();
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
    // Blocks of probes (consecutive probes share a sector), time by time, so that one shadow map
    // stays in cache for the whole block.
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, probes, 8), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t t = 0; t < times; ++t) {
                const vec3 l = lights[t];
                for (size_t p = r.begin(); p != r.end(); ++p) {
                    const ShadowMap& map = maps[probeSector[p]][t];
                    const size_t base = p * tpp;
                    const uint32_t hits = batch.hitCount[p];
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
