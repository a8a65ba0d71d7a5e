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

using scene::RayHit;
using scene::RayScene;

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

Region shadowFootprint(const Aabb& worldBounds, vec3 light, float texel, const Region& points) {
    const vec3 l = glm::normalize(light);
    // A light at the horizon (or below it) sweeps the whole world.
    if (!(l.z > 1e-3f)) return Region{vec2(worldBounds.min), vec2(worldBounds.max)};
    vec3 axisU, axisV;
    lightFrame(l, &axisU, &axisV);
    const float z0 = worldBounds.min.z - 1.0f, z1 = worldBounds.max.z + 1.0f;
    float umin = INFINITY, umax = -INFINITY, vmin = INFINITY, vmax = -INFINITY;
    for (int c = 0; c < 8; ++c) {
        const vec3 p((c & 1) ? points.max.x : points.min.x, (c & 2) ? points.max.y : points.min.y,
                     (c & 4) ? z1 : z0);
        umin = std::min(umin, glm::dot(p, axisU)), umax = std::max(umax, glm::dot(p, axisU));
        vmin = std::min(vmin, glm::dot(p, axisV)), vmax = std::max(vmax, glm::dot(p, axisV));
    }
    // The covering rectangle's margin is 4 texels (cover); 64 allow for a map whose texel was
    // doubled to fit (buildShadowMap) and the rounding to whole texels.
    const float margin = 64.0f * texel;
    Region out{vec2(INFINITY), vec2(-INFINITY)};
    for (int c = 0; c < 4; ++c) {
        const vec3 base = axisU * ((c & 1) ? umax + margin : umin - margin) +
                          axisV * ((c & 2) ? vmax + margin : vmin - margin);
        // The ray through this corner, from where it enters the world's heights to where it
        // leaves them.
        for (float z : {z0, z1}) {
            const vec2 p = vec2(base + l * ((z - base.z) / l.z));
            out.min = glm::min(out.min, p);
            out.max = glm::max(out.max, p);
        }
    }
    return out;
}

ShadowTiles::ShadowTiles(const RayScene& rays, const Aabb& worldBounds, vec3 l, float texelSize,
                         std::shared_ptr<const TriangleGrid> grid)
    : light(glm::normalize(l)), texel(texelSize), rays_(&rays), bounds_(worldBounds),
      grid_(std::move(grid)) {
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
    for (const auto& tile : tilesOf(rects))
        if (!tiles_.count(key(tile.first, tile.second))) missing.push_back(tile);
    std::vector<std::vector<float>> rendered(missing.size());
    if (rasterized()) {
        const ShadowRaster raster = bin(missing);
        tbb::parallel_for(size_t(0), missing.size(), [&](size_t i) {
            rendered[i].resize(size_t(kTile) * kTile);
            rasterizeTile(raster, i, rendered[i].data());
        });
    } else {
        tbb::parallel_for(size_t(0), missing.size(), [&](size_t i) {
            rendered[i].resize(size_t(kTile) * kTile);
            traceLattice(*rays_, light, axisU, axisV, texel, top, tfar, missing[i].first * kTile,
                         missing[i].second * kTile, kTile, kTile, rendered[i].data(), kTile);
        });
    }
    for (size_t i = 0; i < missing.size(); ++i)
        tiles_[key(missing[i].first, missing[i].second)] = std::move(rendered[i]);
    return uint64_t(missing.size()) * kTile * kTile;
}

void ShadowTiles::assemble(const Rect& r, ShadowMap& map) const {
    frame(r, map);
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
    if (r.empty()) {
        frame.frame(r, map);
        map.width = map.height = 0;
        return 0;
    }
    if (frame.rasterized()) {
        // Rendered through the tiles: the very texels a tiled map of this lattice holds.
        const uint64_t texels = frame.ensure({r});
        frame.assemble(r, map);
        return texels;
    }
    frame.frame(r, map);
    map.depth.assign(size_t(map.width) * map.height, INFINITY);
    tbb::parallel_for(tbb::blocked_range<uint32_t>(0, map.height, 8),
                      [&](const tbb::blocked_range<uint32_t>& rows) {
                          traceLattice(rays, map.light, map.axisU, map.axisV, size, map.top,
                                       frame.tfar, r.x0, r.y0 + int64_t(rows.begin()), map.width,
                                       rows.end() - rows.begin(),
                                       &map.depth[size_t(rows.begin()) * map.width], map.width);
                      });
    return r.texels();
}

void relightProbes(const BakeSettings& settings, uint32_t bounces, const CaptureBatch& batch,
                   const std::vector<uint32_t>& probeSector,
                   const std::vector<std::vector<ShadowMap>>& maps, const std::vector<vec3>& lights,
                   std::vector<float>& shade, std::vector<float>& shadeNext) {
    const size_t probes = batch.hitCount.size();
    const size_t times = lights.size();
    const size_t tpp = batch.texelsPerProbe;
    shade.resize(probes * times * tpp);
    shadeNext.assign(probes * times * tpp, 0.0f);
    const float ambient = settings.ambient;
    const bool lightNext = bounces >= 2;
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
                    float* outNext = &shadeNext[(p * times + t) * tpp];
                    for (uint32_t k = 0; k < hits; ++k) {
                        const vec3 n = batch.normal[base + k];
                        const float ndotl = shared::bakeDot(n, l);
                        const float v = ndotl > 0.0f
                                            ? map.visibility(batch.position[base + k], n, ndotl)
                                            : 0.0f;
                        out[k] = shared::bakeShade(ndotl, v, ambient);
                        float en = 0.0f;
                        if (lightNext && batch.next[base + k] == kNextHit) {
                            const vec3 nn = batch.nextNormal[base + k];
                            const float nl = shared::bakeDot(nn, l);
                            const float vn =
                                nl > 0.0f ? map.visibility(batch.nextPosition[base + k], nn, nl)
                                          : 0.0f;
                            en = shared::bakeShade(nl, vn, ambient);
                        }
                        outNext[k] = en;
                    }
                }
            }
        });
}

namespace {

// Real spherical harmonics up to l = 2 (Ramamoorthi and Hanrahan, "An efficient representation
// for irradiance environment maps", SIGGRAPH 2001, eq. 3), for a unit direction d.
void shBasis(vec3 d, float y[9]) {
    for (int i = 0; i < 9; ++i) y[i] = shared::bakeShBasis(d, i);
}

// The clamped-cosine kernel's SH coefficients (same paper, eq. 8): irradiance for normal n is
// E(n) = sum_lm A_l L_lm Y_lm(n) with A_0 = pi, A_1 = 2 pi / 3, A_2 = pi / 4.
constexpr float kShCosine[9] = {kPi,     2.0f * kPi / 3, 2.0f * kPi / 3, 2.0f * kPi / 3, kPi / 4,
                                kPi / 4, kPi / 4,        kPi / 4,        kPi / 4};

// c <- T c for one colour channel's 9 x 9 transfer matrix.
void applyTransfer(const float* t, const float* c, float* out) {
    for (int i = 0; i < 9; ++i) {
        float s = 0.0f;
        for (int j = 0; j < 9; ++j) s += t[i * 9 + j] * c[j];
        out[i] = s;
    }
}

} // namespace

namespace {

// Per hit k, the products that one pass per time multiplies by shade_k (the first 39) and by
// shadeNext_k (the next 39), channel-major (a = albedo / pi, a' = the continuation's albedo):
//   [0, 12)  a_c w_b          -> bounce 1 in the basis
//   [12, 39) a_c Y_i dOmega   -> bounce 1 as an SH field F1 (needed from 3 bounces)
//   [39, 51) a_c a'_c w_b     -> bounce 2 in the basis (from 2 bounces)
//   [51, 78) a_c a'_c Y_i dOmega -> bounce 2 as an SH field F2 (from 4 bounces)
constexpr size_t kStride = 78;

// What one probe's capture gives once, for every time.
struct ProbeTerms {
    // Surfaces beyond the second (docs/baker.md, "Bounces"): the continuation point s of hit k
    // receives, from paths of j surfaces, the irradiance z(n_s) . F_j of the probe's own captured
    // field F_j (SH, 9 per channel; z = A_l Y_lm, the cosine lobe), and sends
    // L = a_k a'_k z(n_s) . F_j back along texel k. In the basis that is B F_j with
    // B_c[b][j] = sum_k a_kc a'_kc w_b(k) z_j(n_s); as a field, G F_j with
    // G_c[i][j] = sum_k a_kc a'_kc Y_i(w_k) dOmega_k z_j(n_s).
    float bm[3][36] = {}, gm[3][81] = {};
    // The sky of unit radiance: seen directly (texels that hit nothing and look up), in the basis;
    // after one surface (the continuation left upwards), in the basis and as the field S_1.
    float skyDirect[4] = {};
    float sky1[3][4] = {}, s1[3][9] = {};
    // Two surfaces away (the continuation's own ray left upwards): the basis and S_2.
    float sky2[3][4] = {}, s2[3][9] = {};
};

// Stage 1: walks probe p's cube texels once, filling the per-hit products `aw` (kStride each) and
// the time-independent terms.
void gatherProbeTerms(const CubeLayout& cube, const CaptureBatch& batch, size_t p, bool needG,
                      std::vector<float>& aw, ProbeTerms& pt) {
    const size_t tpp = batch.texelsPerProbe;
    const size_t base = p * tpp;
    const uint32_t hits = batch.hitCount[p];
    const float invPi = 1.0f / kPi;
    uint32_t k = 0;
    for (uint32_t t = 0; t < tpp; ++t) {
        const bool isHit = k < hits && batch.texel[base + k] == t;
        float y[9];
        shBasis(cube.direction[t], y);
        for (float& v : y) v *= cube.solidAngle[t];
        const vec4 wb = cube.basisWeight[t];
        if (!isHit) {
            if (cube.direction[t].z > 0.0f)
                for (int b = 0; b < 4; ++b) pt.skyDirect[b] += wb[b];
            continue;
        }
        const size_t h = base + k;
        const vec3 albedo = batch.albedo[h];
        const vec3 a = albedo * invPi;
        const uint8_t next = batch.next[h];
        const vec3 a2 = next == kNextHit ? a * batch.nextAlbedo[h] : vec3(0.0f);
        float* dst = &aw[size_t(k) * kStride];
        for (int c = 0; c < 3; ++c) {
            for (int b = 0; b < 4; ++b) {
                dst[c * 4 + b] = a[c] * wb[b];
                dst[39 + c * 4 + b] = a2[c] * wb[b];
            }
            for (int i = 0; i < 9; ++i) {
                dst[12 + c * 9 + i] = a[c] * y[i];
                dst[51 + c * 9 + i] = a2[c] * y[i];
            }
        }
        if (next == kNextSky)
            for (int c = 0; c < 3; ++c) {
                for (int b = 0; b < 4; ++b) pt.sky1[c][b] += albedo[c] * wb[b];
                for (int i = 0; i < 9; ++i) pt.s1[c][i] += albedo[c] * y[i];
            }
        if (next == kNextHit && batch.thirdSky[h])
            for (int c = 0; c < 3; ++c) {
                // L = a a' pi: the continuation's sky irradiance estimated as pi.
                for (int b = 0; b < 4; ++b) pt.sky2[c][b] += kPi * a2[c] * wb[b];
                for (int i = 0; i < 9; ++i) pt.s2[c][i] += kPi * a2[c] * y[i];
            }
        if (next == kNextHit) {
            float z[9];
            shBasis(batch.nextNormal[h], z);
            for (int j = 0; j < 9; ++j) z[j] *= kShCosine[j];
            for (int c = 0; c < 3; ++c) {
                for (int b = 0; b < 4; ++b)
                    for (int j = 0; j < 9; ++j) pt.bm[c][b * 9 + j] += dst[39 + c * 4 + b] * z[j];
                if (needG)
                    for (int i = 0; i < 9; ++i)
                        for (int j = 0; j < 9; ++j)
                            pt.gm[c][i * 9 + j] += dst[51 + c * 9 + i] * z[j];
            }
        }
        ++k;
    }
}

// E_b += B (sum of the fields F_first .. F_last), with F_j = G F_{j-2} beyond the two given ones
// (per channel).
void addFields(const ProbeTerms& pt, const float f0[3][9], const float f1[3][9], uint32_t count,
               vec3* e) {
    for (int c = 0; c < 3; ++c) {
        float prev2[9], prev1[9], sum[9] = {};
        std::copy(f0[c], f0[c] + 9, prev2);
        std::copy(f1[c], f1[c] + 9, prev1);
        for (uint32_t m = 0; m < count; ++m) {
            const float* cur = m == 0 ? prev2 : prev1;
            for (int i = 0; i < 9; ++i) sum[i] += cur[i];
            if (m >= 1) {
                float next[9];
                applyTransfer(pt.gm[c], prev2, next);
                std::copy(prev1, prev1 + 9, prev2);
                std::copy(next, next + 9, prev1);
            }
        }
        for (int b = 0; b < 4; ++b) {
            float v = 0.0f;
            for (int j = 0; j < 9; ++j) v += pt.bm[c][b * 9 + j] * sum[j];
            e[b][c] += v;
        }
    }
}

// Stage 2: the sky set, divided by pi (an unoccluded surface facing straight up gets 1): direct,
// one surface (traced), two surfaces (traced), then B (S_1 + ... + S_{n-2}).
ProbeIrradiance skySet(const ProbeTerms& pt, uint32_t n) {
    ProbeIrradiance sk;
    for (int b = 0; b < 4; ++b) {
        sk.basis[b] = vec3(pt.skyDirect[b]) + vec3(pt.sky1[0][b], pt.sky1[1][b], pt.sky1[2][b]);
        if (n >= 2) sk.basis[b] += vec3(pt.sky2[0][b], pt.sky2[1][b], pt.sky2[2][b]);
    }
    if (n >= 3) addFields(pt, pt.s1, pt.s2, n - 2, sk.basis.data());
    for (int b = 0; b < 4; ++b) sk.basis[b] *= 1.0f / kPi;
    return sk;
}

// Stage 3a: one time's sums over the hits of the shading of the hits (s) and of their
// continuation points (sn) times the per-hit products (only the parts n bounces need).
void sumTime(const std::vector<float>& aw, uint32_t hits, const float* s, const float* sn,
             uint32_t n, float* acc) {
    const bool needF1 = n >= 3, needL2 = n >= 2, needF2 = n >= 4;
    for (uint32_t hk = 0; hk < hits; ++hk) {
        const float* src = &aw[size_t(hk) * kStride];
        const float a1 = s[hk], a2 = sn[hk];
        for (size_t j = 0; j < 12; ++j) acc[j] += a1 * src[j];
        if (needF1)
            for (size_t j = 12; j < 39; ++j) acc[j] += a1 * src[j];
        if (needL2)
            for (size_t j = 39; j < 51; ++j) acc[j] += a2 * src[j];
        if (needF2)
            for (size_t j = 51; j < 78; ++j) acc[j] += a2 * src[j];
    }
}

// Stage 3b: one time's basis values from its sums.
ProbeIrradiance finishTime(const ProbeTerms& pt, const float* acc, uint32_t n) {
    const bool needF1 = n >= 3, needL2 = n >= 2;
    ProbeIrradiance e;
    for (int c = 0; c < 3; ++c)
        for (int b = 0; b < 4; ++b)
            e.basis[b][c] = acc[c * 4 + b] + (needL2 ? acc[39 + c * 4 + b] : 0.0f);
    if (!needF1) return e;
    // Surfaces 3..n: B (F_1 + ... + F_{n-2}).
    float f1[3][9], f2[3][9];
    for (int c = 0; c < 3; ++c)
        for (int i = 0; i < 9; ++i) {
            f1[c][i] = acc[12 + c * 9 + i];
            f2[c][i] = acc[51 + c * 9 + i];
        }
    addFields(pt, f1, f2, n - 2, e.basis.data());
    return e;
}

static_assert(kStride == shared::kBakeSumStride, "the GPU sums the same products");

} // namespace

namespace {

// Runs `perTime(p, pt, aw)` for every probe after its time-independent terms and sky set (and,
// with `sky1`, the sky set a one-bounce bake gives: direct and one surface).
template <typename PerTime>
void eachProbe(uint32_t bounces, const CubeLayout& cube, const CaptureBatch& batch,
               std::vector<ProbeIrradiance>& sky, std::vector<ProbeIrradiance>* sky1,
               PerTime&& perTime) {
    const size_t probes = batch.hitCount.size();
    const size_t tpp = batch.texelsPerProbe;
    const uint32_t n = std::max(1u, bounces);
    sky.assign(probes, ProbeIrradiance{});
    if (sky1) sky1->assign(probes, ProbeIrradiance{});
    const bool needG = n >= 5; // F_j, S_j = G X_{j-2} from j = 3 (n >= 5)
    tbb::enumerable_thread_specific<std::vector<float>> scratch;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, probes, 4),
                      [&](const tbb::blocked_range<size_t>& r) {
                          std::vector<float>& aw = scratch.local();
                          aw.resize(tpp * kStride);
                          for (size_t p = r.begin(); p != r.end(); ++p) {
                              ProbeTerms pt;
                              gatherProbeTerms(cube, batch, p, needG, aw, pt);
                              sky[p] = skySet(pt, n);
                              if (sky1) (*sky1)[p] = skySet(pt, 1);
                              perTime(p, pt, aw);
                          }
                      });
}

} // namespace

void projectProbes(const BakeSettings& settings, uint32_t bounces, const CubeLayout& cube,
                   const CaptureBatch& batch, const std::vector<float>& shade,
                   const std::vector<float>& shadeNext, std::vector<ProbeIrradiance>& out,
                   std::vector<ProbeIrradiance>& sky, OneBounceOut one) {
    const size_t times = settings.times.size();
    const size_t tpp = batch.texelsPerProbe;
    const uint32_t n = std::max(1u, bounces);
    out.assign(batch.hitCount.size() * times, ProbeIrradiance{});
    if (one.irradiance) one.irradiance->assign(out.size(), ProbeIrradiance{});
    eachProbe(bounces, cube, batch, sky, one.sky,
              [&](size_t p, const ProbeTerms& pt, const std::vector<float>& aw) {
                  for (size_t t = 0; t < times; ++t) {
                      float acc[kStride] = {};
                      sumTime(aw, batch.hitCount[p], &shade[(p * times + t) * tpp],
                              &shadeNext[(p * times + t) * tpp], n, acc);
                      out[p * times + t] = finishTime(pt, acc, n);
                      // Surface 1 alone: the first 12 sums, what a one-bounce bake stores.
                      if (one.irradiance) (*one.irradiance)[p * times + t] = finishTime(pt, acc, 1);
                  }
              });
}

void finishProjection(const BakeSettings& settings, uint32_t bounces, const CubeLayout& cube,
                      const CaptureBatch& batch, const std::vector<float>& sums,
                      std::vector<ProbeIrradiance>& out, std::vector<ProbeIrradiance>& sky,
                      OneBounceOut one) {
    const size_t times = settings.times.size();
    const uint32_t n = std::max(1u, bounces);
    out.assign(batch.hitCount.size() * times, ProbeIrradiance{});
    if (one.irradiance) one.irradiance->assign(out.size(), ProbeIrradiance{});
    eachProbe(bounces, cube, batch, sky, one.sky,
              [&](size_t p, const ProbeTerms& pt, const std::vector<float>&) {
                  for (size_t t = 0; t < times; ++t) {
                      const float* acc = &sums[(p * times + t) * kStride];
                      out[p * times + t] = finishTime(pt, acc, n);
                      if (one.irradiance) (*one.irradiance)[p * times + t] = finishTime(pt, acc, 1);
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
