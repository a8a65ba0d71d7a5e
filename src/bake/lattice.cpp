// The shadow lattice rasterized from the world's triangles (docs/baker.md, "Relight"): per light
// direction and call, the triangles near the 64 x 64 tiles that the sector maps need (a world
// grid gives them) are projected to light space and binned to those tiles, and each tile is
// rendered with the rasterizer of shaders/shared/bake_shadow.h, the one the GPU path runs
// (bake_shadow.comp.glsl). Built with -ffp-contract=off (CMakeLists.txt), so that no multiply
// and add is fused here.
#include "bake/stages.h"

#include "scene/raytrace.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>

namespace meridian::bake::detail {

namespace {

using Tile = std::pair<int64_t, int64_t>;
constexpr int kTile = ShadowTiles::kTile;
static_assert(kTile == shared::kBakeShadowTile, "the GPU renders the same tiles");

uint64_t tileKey(int64_t tx, int64_t ty) {
    return (uint64_t(uint32_t(int32_t(tx))) << 32) | uint64_t(uint32_t(int32_t(ty)));
}

// A triangle in light space: u, v as floats (the rasterizer's inputs), depth as double.
struct LightVertex {
    float u = 0.0f, v = 0.0f;
    double d = 0.0;
};

LightVertex toLight(vec3 p, const ShadowTiles& frame) {
    const glm::dvec3 q(p);
    LightVertex out;
    out.u = float(glm::dot(q, glm::dvec3(frame.axisU)));
    out.v = float(glm::dot(q, glm::dvec3(frame.axisV)));
    out.d = double(frame.top) - glm::dot(q, glm::dvec3(frame.light));
    return out;
}

// The counter-clockwise light-space triangle with its plane gradients; false when it has no area
// in light space (edge-on to the light: no ray of the lattice hits it but along an edge).
bool latticeTriangle(LightVertex p0, LightVertex p1, LightVertex p2,
                     shared::BakeLatticeTriangle& out) {
    const float area = shared::bakeEdge(vec2(p0.u, p0.v), vec2(p1.u, p1.v), vec2(p2.u, p2.v));
    if (area == 0.0f || !std::isfinite(area)) return false;
    if (area < 0.0f) std::swap(p1, p2); // a back face: the lattice's rays hit both sides
    // The plane d = d0 + (u - u0) ddu + (v - v0) ddv through the three vertices (Cramer's rule,
    // in double: the GPU only evaluates it).
    const double e1u = double(p1.u) - p0.u, e1v = double(p1.v) - p0.v, e1d = p1.d - p0.d;
    const double e2u = double(p2.u) - p0.u, e2v = double(p2.v) - p0.v, e2d = p2.d - p0.d;
    const double det = e1u * e2v - e2u * e1v;
    if (!(std::abs(det) > 0.0)) return false;
    const double ddu = (e1d * e2v - e2d * e1v) / det, ddv = (e1u * e2d - e2u * e1d) / det;
    out.a = vec4(p0.u, p0.v, p1.u, p1.v);
    out.b = vec4(p2.u, p2.v, float(p0.d), float(ddu));
    out.c = vec4(float(ddv), 0.0f, 0.0f, 0.0f);
    return std::isfinite(out.b.w) && std::isfinite(out.c.x);
}

// The lattice indices whose centre may lie in [lo, hi] (one texel of slack each side: the
// rasterizer's exact box test decides).
void indexRange(float lo, float hi, float texel, int64_t* first, int64_t* last) {
    *first = int64_t(std::floor(double(lo) / texel - 0.5)) - 1;
    *last = int64_t(std::ceil(double(hi) / texel - 0.5)) + 1;
}

// The tile range of a triangle's box, clipped to [lo, hi] on each axis; false when empty.
bool tileRange(const shared::BakeLatticeTriangle& t, float texel, const Tile& lo, const Tile& hi,
               Tile* first, Tile* last) {
    const float umin = std::min({t.a.x, t.a.z, t.b.x}), umax = std::max({t.a.x, t.a.z, t.b.x});
    const float vmin = std::min({t.a.y, t.a.w, t.b.y}), vmax = std::max({t.a.y, t.a.w, t.b.y});
    int64_t x0, x1, y0, y1;
    indexRange(umin, umax, texel, &x0, &x1);
    indexRange(vmin, vmax, texel, &y0, &y1);
    first->first = std::max(lo.first, ShadowTiles::tileOf(x0));
    last->first = std::min(hi.first, ShadowTiles::tileOf(x1));
    first->second = std::max(lo.second, ShadowTiles::tileOf(y0));
    last->second = std::min(hi.second, ShadowTiles::tileOf(y1));
    return first->first <= last->first && first->second <= last->second;
}

// The XY box of the lattice rays through tiles [lo, hi] (their corners' rays, from the world's
// top to its bottom), grown by 1 m; the whole world for a light within 0.06 degrees of the
// horizon, whose rays sweep it.
void tileFootprint(const ShadowTiles& f, const Aabb& bounds, const Tile& lo, const Tile& hi,
                   vec2* outLo, vec2* outHi) {
    *outLo = vec2(bounds.min) - vec2(1.0f);
    *outHi = vec2(bounds.max) + vec2(1.0f);
    if (!(f.light.z > 1e-3f)) return;
    const float z0 = bounds.min.z - 1.0f, z1 = bounds.max.z + 1.0f;
    const float side = float(kTile) * f.texel;
    vec2 a(INFINITY), b(-INFINITY);
    for (int c = 0; c < 4; ++c) {
        const float u = float((c & 1) ? hi.first + 1 : lo.first) * side;
        const float v = float((c & 2) ? hi.second + 1 : lo.second) * side;
        const vec3 base = f.axisU * u + f.axisV * v;
        for (float z : {z0, z1}) {
            const vec2 p = vec2(base + f.light * ((z - base.z) / f.light.z));
            a = glm::min(a, p), b = glm::max(b, p);
        }
    }
    *outLo = glm::max(*outLo, a - vec2(1.0f));
    *outHi = glm::min(*outHi, b + vec2(1.0f));
}

// Where a triangle crosses a row of texel centres, to skip the texels far from it (the cover
// test decides: the slopes may round, the slack of a sixteenth of a texel covers that).
struct RowSpans {
    float vlo[3], vhi[3], ua[3], va[3], slope[3], ulo[3], uhi[3];
    bool flat[3];
    float slack;
    RowSpans(const shared::BakeLatticeTriangle& t, float texel) : slack(texel / 16.0f) {
        const vec2 p[3] = {vec2(t.a.x, t.a.y), vec2(t.a.z, t.a.w), vec2(t.b.x, t.b.y)};
        for (int i = 0; i < 3; ++i) {
            const vec2 a = p[i], b = p[(i + 1) % 3];
            vlo[i] = std::min(a.y, b.y), vhi[i] = std::max(a.y, b.y);
            ulo[i] = std::min(a.x, b.x), uhi[i] = std::max(a.x, b.x);
            ua[i] = a.x, va[i] = a.y;
            flat[i] = a.y == b.y;
            slope[i] = flat[i] ? 0.0f : (b.x - a.x) / (b.y - a.y);
        }
    }
    // The u range of the row v, widened by the slack (lo > hi: the row misses the triangle).
    void at(float v, float* lo, float* hi) const {
        float l = INFINITY, h = -INFINITY;
        for (int i = 0; i < 3; ++i) {
            if (v < vlo[i] || v > vhi[i]) continue;
            if (flat[i]) {
                l = std::min(l, ulo[i]), h = std::max(h, uhi[i]);
                continue;
            }
            const float u = std::clamp(ua[i] + (v - va[i]) * slope[i], ulo[i], uhi[i]);
            l = std::min(l, u), h = std::max(h, u);
        }
        *lo = l - slack;
        *hi = h + slack;
    }
};

// The first of the kTile increasing centres c[] that is >= x (after: > x), from an estimate:
// centre k is about (first + k + 0.5) texel.
int firstAtLeast(const float* c, float x, double guess) {
    int k = int(std::clamp(std::ceil(guess), 0.0, double(kTile)));
    while (k > 0 && c[k - 1] >= x) --k;
    while (k < kTile && c[k] < x) ++k;
    return k;
}
int firstAbove(const float* c, float x, double guess) {
    int k = int(std::clamp(std::floor(guess) + 1.0, 0.0, double(kTile)));
    while (k > 0 && c[k - 1] > x) --k;
    while (k < kTile && c[k] <= x) ++k;
    return k;
}

} // namespace

std::shared_ptr<const TriangleGrid> makeTriangleGrid(const FlatScene& flat) {
    auto g = std::make_shared<TriangleGrid>();
    const float cell = TriangleGrid::kCell;
    g->origin = vec2(flat.bounds.min);
    g->nx = std::max<int64_t>(1, int64_t(std::ceil((flat.bounds.max.x - g->origin.x) / cell)));
    g->ny = std::max<int64_t>(1, int64_t(std::ceil((flat.bounds.max.y - g->origin.y) / cell)));
    auto cellOf = [&](float x, float o, int64_t n) {
        return std::clamp<int64_t>(int64_t(std::floor((x - o) / cell)), 0, n - 1);
    };
    // Counted, then filled in triangle order (each cell's list increasing).
    std::vector<std::array<int64_t, 4>> range(flat.indices.size() / 3);
    std::vector<uint32_t> count(size_t(g->nx * g->ny) + 1, 0);
    for (size_t k = 0; k < range.size(); ++k) {
        Aabb b;
        for (int c = 0; c < 3; ++c) b.extend(flat.positions[flat.indices[3 * k + size_t(c)]]);
        range[k] = {cellOf(b.min.x, g->origin.x, g->nx), cellOf(b.max.x, g->origin.x, g->nx),
                    cellOf(b.min.y, g->origin.y, g->ny), cellOf(b.max.y, g->origin.y, g->ny)};
        for (int64_t y = range[k][2]; y <= range[k][3]; ++y)
            for (int64_t x = range[k][0]; x <= range[k][1]; ++x) ++count[size_t(y * g->nx + x)];
    }
    g->first.assign(count.size(), 0);
    for (size_t c = 1; c < count.size(); ++c) g->first[c] = g->first[c - 1] + count[c - 1];
    g->tris.resize(g->first.back());
    std::vector<uint32_t> fill(g->first.begin(), g->first.end() - 1);
    for (size_t k = 0; k < range.size(); ++k)
        for (int64_t y = range[k][2]; y <= range[k][3]; ++y)
            for (int64_t x = range[k][0]; x <= range[k][1]; ++x)
                g->tris[fill[size_t(y * g->nx + x)]++] = uint32_t(k);
    return g;
}

std::vector<uint32_t> TriangleGrid::near(vec2 lo, vec2 hi) const {
    auto cellOf = [&](float x, float o, int64_t n) {
        return std::clamp<int64_t>(int64_t(std::floor((x - o) / kCell)), 0, n - 1);
    };
    std::vector<uint32_t> out;
    for (int64_t y = cellOf(lo.y, origin.y, ny); y <= cellOf(hi.y, origin.y, ny); ++y)
        for (int64_t x = cellOf(lo.x, origin.x, nx); x <= cellOf(hi.x, origin.x, nx); ++x)
            out.insert(out.end(), tris.begin() + first[size_t(y * nx + x)],
                       tris.begin() + first[size_t(y * nx + x) + 1]);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

const std::shared_ptr<const TriangleGrid>& ShadowTiles::grid() const {
    if (!grid_) grid_ = makeTriangleGrid(rays_->scene());
    return grid_;
}

bool ShadowTiles::rasterized() const {
    return !rays_->hasAlphaMasks();
}

std::vector<Tile> ShadowTiles::tilesOf(const std::vector<Rect>& rects) {
    std::vector<Tile> out;
    std::unordered_map<uint64_t, bool> seen;
    for (const Rect& r : rects) {
        if (r.empty()) continue;
        for (int64_t ty = tileOf(r.y0); ty <= tileOf(r.y1 - 1); ++ty)
            for (int64_t tx = tileOf(r.x0); tx <= tileOf(r.x1 - 1); ++tx)
                if (seen.emplace(tileKey(tx, ty), true).second) out.emplace_back(tx, ty);
    }
    return out;
}

ShadowRaster ShadowTiles::bin(const std::vector<Tile>& tiles) const {
    ShadowRaster raster;
    raster.texel = texel;
    raster.tiles = tiles;
    raster.first.assign(tiles.size(), 0);
    raster.count.assign(tiles.size(), 0);
    if (tiles.empty()) return raster;
    std::unordered_map<uint64_t, uint32_t> slot;
    Tile lo = tiles[0], hi = tiles[0];
    for (size_t i = 0; i < tiles.size(); ++i) {
        slot[tileKey(tiles[i].first, tiles[i].second)] = uint32_t(i);
        lo = {std::min(lo.first, tiles[i].first), std::min(lo.second, tiles[i].second)};
        hi = {std::max(hi.first, tiles[i].first), std::max(hi.second, tiles[i].second)};
    }
    // (tile, triangle) pairs in triangle order, then counted into per-tile lists. Only the
    // triangles near the tiles: a triangle that covers a texel centre of them holds a point of
    // its ray, whose XY lies in the tiles' footprint.
    std::vector<std::pair<uint32_t, uint32_t>> pairs;
    const FlatScene& flat = rays_->scene();
    vec2 xyLo, xyHi;
    tileFootprint(*this, bounds_, lo, hi, &xyLo, &xyHi);
    for (uint32_t tri : grid()->near(xyLo, xyHi)) {
        const size_t k = size_t(tri) * 3;
        shared::BakeLatticeTriangle t;
        if (!latticeTriangle(toLight(flat.positions[flat.indices[k]], *this),
                             toLight(flat.positions[flat.indices[k + 1]], *this),
                             toLight(flat.positions[flat.indices[k + 2]], *this), t))
            continue;
        Tile first, last;
        if (!tileRange(t, texel, lo, hi, &first, &last)) continue;
        bool used = false;
        for (int64_t ty = first.second; ty <= last.second; ++ty)
            for (int64_t tx = first.first; tx <= last.first; ++tx) {
                auto it = slot.find(tileKey(tx, ty));
                if (it == slot.end()) continue;
                pairs.emplace_back(it->second, uint32_t(raster.triangles.size()));
                used = true;
            }
        if (used) raster.triangles.push_back(t);
    }
    for (const auto& p : pairs) ++raster.count[p.first];
    for (size_t i = 1; i < tiles.size(); ++i)
        raster.first[i] = raster.first[i - 1] + raster.count[i - 1];
    raster.triIndex.resize(pairs.size());
    std::vector<uint32_t> fill = raster.first;
    for (const auto& p : pairs) raster.triIndex[fill[p.first]++] = p.second;
    return raster;
}

void rasterizeTile(const ShadowRaster& raster, size_t i, float* depth) {
    std::fill(depth, depth + size_t(kTile) * kTile, INFINITY);
    // The texel centres of the tile's columns and rows (increasing: rounding is monotonic).
    float cu[kTile], cv[kTile];
    for (int k = 0; k < kTile; ++k) {
        cu[k] = shared::bakeLatticeCentre(float(raster.tiles[i].first * kTile + k), raster.texel);
        cv[k] = shared::bakeLatticeCentre(float(raster.tiles[i].second * kTile + k), raster.texel);
    }
    // Texel centre index k of the tile is about value / texel - 0.5 - first.
    const double invTexel = 1.0 / double(raster.texel);
    const double ox = double(raster.tiles[i].first * kTile) + 0.5,
                 oy = double(raster.tiles[i].second * kTile) + 0.5;
    for (uint32_t j = raster.first[i]; j < raster.first[i] + raster.count[i]; ++j) {
        const shared::BakeLatticeTriangle& t = raster.triangles[raster.triIndex[j]];
        // Only the centres inside the triangle's box can be covered; within the box, the cover
        // test of bakeLatticeCovers is its three edge tests, each set up once per triangle and
        // once per row.
        const float umin = std::min({t.a.x, t.a.z, t.b.x}), umax = std::max({t.a.x, t.a.z, t.b.x});
        const float vmin = std::min({t.a.y, t.a.w, t.b.y}), vmax = std::max({t.a.y, t.a.w, t.b.y});
        const int x0 = firstAtLeast(cu, umin, umin * invTexel - ox);
        const int x1 = firstAbove(cu, umax, umax * invTexel - ox);
        const int y0 = firstAtLeast(cv, vmin, vmin * invTexel - oy);
        const int y1 = firstAbove(cv, vmax, vmax * invTexel - oy);
        if (x0 >= x1 || y0 >= y1) continue;
        const vec2 p0(t.a.x, t.a.y), p1(t.a.z, t.a.w), p2(t.b.x, t.b.y);
        const shared::BakeEdgeSetup e0 = shared::bakeEdgeSetup(p0, p1),
                                    e1 = shared::bakeEdgeSetup(p1, p2),
                                    e2 = shared::bakeEdgeSetup(p2, p0);
        const RowSpans spans(t, raster.texel);
        for (int y = y0; y < y1; ++y) {
            float* row = depth + size_t(y) * kTile;
            // Scanline: only the texels near the row's crossing of the triangle.
            float lo, hi;
            spans.at(cv[y], &lo, &hi);
            const int xa = std::max(x0, firstAtLeast(cu, lo, lo * invTexel - ox));
            const int xb = std::min(x1, firstAbove(cu, hi, hi * invTexel - ox));
            const float r0 = shared::bakeEdgeRow(e0, cv[y]), r1 = shared::bakeEdgeRow(e1, cv[y]),
                        r2 = shared::bakeEdgeRow(e2, cv[y]);
            for (int x = xa; x < xb; ++x) {
                if (!shared::bakeEdgeCoversAt(e0, r0, cu[x]) ||
                    !shared::bakeEdgeCoversAt(e1, r1, cu[x]) ||
                    !shared::bakeEdgeCoversAt(e2, r2, cu[x]))
                    continue;
                row[x] = std::min(row[x], shared::bakeLatticePlaneDepth(t, vec2(cu[x], cv[y])));
            }
        }
    }
}

void ShadowTiles::frame(const Rect& r, ShadowMap& map) const {
    map.light = light;
    map.axisU = axisU;
    map.axisV = axisV;
    map.texel = texel;
    map.top = top;
    map.x0 = r.x0;
    map.y0 = r.y0;
    map.width = uint32_t(r.x1 - r.x0);
    map.height = uint32_t(r.y1 - r.y0);
    map.depth.clear();
}

} // namespace meridian::bake::detail
