// Internal to the baker: the stages that bakeWorld / updateBake chain together (docs/baker.md).
// Each stage works on a batch of whole sectors, is parallel over independent items (probes, or
// sector x time shadow maps) and sums only in a fixed order, so the result is the same for any
// thread count.
#pragma once

#include "bake/baker.h"
#include "bake/cube.h"
#include "shaders/shared/bake_relight.h"
#include "shaders/shared/bake_shadow.h"

#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <vector>

namespace meridian::bake::detail {

// A probe chosen by placement.
struct PlacedProbe {
    ivec2 column{0}; // grid column (gx, gy)
    vec3 position{0.0f};
    uint32_t layer = 0; // height layer in its column: 0 the highest, then downwards
};

// Headroom an extra height layer needs between its ground and the surface above it (docs/baker.md,
// "Height layers"): the navmesh agent's 1.8 m rounded up, so that the probe, lifted by at most
// half the headroom, stands at least 1 m up and 1 m under the ceiling.
constexpr float kLayerHeadroom = 2.0f;

struct PlacementResult {
    std::vector<PlacedProbe> probes; // layer 0 (one per column, the 2.5D placement), by (gy, gx)
    std::vector<PlacedProbe> layers; // layers 1.. (navmesh placement, K > 1), by (gy, gx, layer)
    uint64_t gridProbes = 0;
    uint64_t navmeshProbes = 0;
    uint64_t rays = 0;
};

// The columns considered: all columns of the grid, or only those whose centre lies in `region`.
PlacementResult placeProbes(const BakeScene& scene, const BakeSettings& settings,
                            const SectorGrid& grid, const Region* region);

// The shard of every sector of the grid ([j * sectorsX + i], in 0..count-1): runs of sectors in
// (j, i) order with about equal estimated work (docs/baker.md, "Shards"). With `probes` (every
// column of the grid placed: a shard of the whole world) the work counts the placed probes;
// without (a shard of its own world, planned before anything is placed) it estimates them from
// the standable triangles (sectorWork). Either depends only on the whole world, the settings
// and `count`.
std::vector<uint32_t> assignShards(const SectorGrid& grid, const BakeSettings& settings,
                                   const FlatScene& flat, const std::vector<PlacedProbe>* probes,
                                   uint32_t count);
// The work estimate of every sector ([j * sectorsX + i]) from the triangles alone.
std::vector<uint64_t> sectorWork(const SectorGrid& grid, const BakeSettings& settings,
                                 const FlatScene& flat);

// The XY box of a shard's sectors, and of the columns it places (those sectors and the 2 columns
// round them that the replacement of a collided probe looks at).
void shardBoxes(const SectorGrid& grid, const BakeSettings& settings,
                const std::vector<uint32_t>& owner, uint32_t index, Region* sectors,
                Region* columns);

// The XY box of the geometry the shadow rays of a map over `points` (an XY box, any height in the
// world) meet, for one light direction: the lattice rectangle that covers the points, each of its
// rays from where it enters the world's height range to where it leaves it.
Region shadowFootprint(const Aabb& worldBounds, vec3 light, float texel, const Region& points);

// The grid over a world: origin on a multiple of the spacing at or below the bounds' minimum.
SectorGrid makeSectorGrid(const Aabb& bounds, const BakeSettings& settings);

// What one batch of probes sees: for each probe, its hit texels (compact, in cube texel order).
struct CaptureBatch {
    uint32_t texelsPerProbe = 0;
    std::vector<uint32_t> hitCount;        // per probe
    std::vector<uint32_t> texel;           // [probe * texelsPerProbe + k]: cube texel index
    std::vector<vec3> position;            // hit point
    std::vector<vec3> normal;              // shading normal, turned to face the probe
    std::vector<vec3> albedo;              // linear base colour
    std::vector<float> backfaceSolidAngle; // per probe: steradians of single-sided back faces
    // Per hit: where one cosine-weighted ray from the hit about its normal lands (docs/baker.md,
    // "Bounces"): the second surface of a light path, or the sky.
    std::vector<uint8_t> next; // kNextNone, kNextHit or kNextSky
    std::vector<vec3> nextPosition, nextNormal, nextAlbedo;
    // Per hit, with 2 or more bounces: 1 when one cosine-weighted ray from the continuation point
    // leaves the capture distance upwards (the sky two surfaces away), else 0.
    std::vector<uint8_t> thirdSky;
    uint64_t rays = 0;

    void resize(size_t probes, uint32_t texelsPerProbe);
};

constexpr uint8_t kNextNone = 0; // left the capture distance downwards or sideways: nothing
constexpr uint8_t kNextHit = 1;  // hit a surface (normal turned towards the hit it came from)
constexpr uint8_t kNextSky = 2;  // left the capture distance upwards: the sky

// Traces the cube of every probe in `probes` into `batch` (resized to them), then one continuation
// ray from every hit (deterministic directions: a hash of the probe position and the texel).
void captureProbes(const BakeScene& scene, const BakeSettings& settings, uint32_t bounces,
                   const CubeLayout& cube, const std::vector<PlacedProbe>& probes,
                   CaptureBatch& batch);

// A probe is inside geometry when single-sided back faces cover more than this fraction of the
// sphere around it (docs/baker.md).
constexpr float kCollisionBackfaceFraction = 0.25f;

// One orthographic depth map along the light direction, covering a set of points.
struct ShadowMap {
    vec3 light{0.0f, 0.0f, 1.0f}; // towards the light
    vec3 axisU{1.0f, 0.0f, 0.0f}, axisV{0.0f, 1.0f, 0.0f};
    int64_t x0 = 0, y0 = 0; // lattice index of texel (0, 0): its centre is at
                            // u = (x0 + 0.5) * texel along axisU (likewise v)
    float texel = 0.25f;    // metres per texel
    float top = 0.0f;       // depth origin: depth(p) = top - dot(p, light)
    uint32_t width = 0, height = 0;
    std::vector<float> depth; // first-hit depth per texel; +inf where nothing is hit

    // Fraction of light reaching p (normal n facing the probe's side, ndotl = dot(n, light) > 0),
    // 2x2 percentage-closer filtered with a receiver-plane depth bias (docs/baker.md).
    float visibility(vec3 p, vec3 n, float ndotl) const;
};

// The receiver-plane depth bias (Isidoro, "Shadow mapping: GPU-based tips and techniques", GDC
// 2006): each PCF tap compares the occluder depth at the tap with the depth the receiver's own
// plane has there, depth(p) + (du * n.U + dv * n.V) / n.L for a tap (du, dv) metres away in light
// space, instead of the depth at p. A lit plane then never shadows itself, whatever its slope,
// and shadow edges stay where the geometry puts them; a slope-scaled normal offset would have
// moved them by ~0.3 m at 0.25 m texels (15 % of a street probe's bounce, measured against the
// Monte Carlo reference). The slope 1 / n.L is clamped at grazing light, where n.L is small and
// the texel's contribution with it. The formulas live in shaders/shared/bake_relight.h, which
// the GPU path compiles as GLSL (docs/baker.md, "GPU bake").
// (kBakeMaxReceiverSlope, kBakeNormalOffset and kBakeDepthBias there.)

// The map's frame as the shared lookup takes it (depth offset 0).
inline shared::BakeShadowFrame shadowFrame(const ShadowMap& m) {
    shared::BakeShadowFrame f;
    f.light = vec4(m.light, 0.0f);
    f.axisU = vec4(m.axisU, 0.0f);
    f.axisV = vec4(m.axisV, 0.0f);
    f.texel = m.texel;
    f.invTexel = 1.0f / m.texel;
    f.top = m.top;
    f.x0 = float(m.x0);
    f.y0 = float(m.y0);
    f.width = m.width;
    f.height = m.height;
    f.offset = 0;
    return f;
}

inline float ShadowMap::visibility(vec3 p, vec3 n, float ndotl) const {
    const shared::BakeShadowTaps t = shared::bakeShadowTaps(shadowFrame(*this), p, n, ndotl);
    const int xi = t.xi, yi = t.yi;
    float l00, l10, l01, l11;
    if (xi >= 0 && yi >= 0 && xi + 1 < int(width) && yi + 1 < int(height)) {
        // All four taps inside (the usual case: the map covers every point with a margin).
        const float* d = &depth[size_t(yi) * width + size_t(xi)];
        l00 = t.r00 <= d[0] ? 1.0f : 0.0f;
        l10 = t.r10 <= d[1] ? 1.0f : 0.0f;
        l01 = t.r01 <= d[width] ? 1.0f : 0.0f;
        l11 = t.r11 <= d[width + 1] ? 1.0f : 0.0f;
    } else {
        auto lit = [&](int x, int y, float r) -> float {
            if (x < 0 || y < 0 || x >= int(width) || y >= int(height)) return 1.0f;
            return r <= depth[size_t(y) * width + size_t(x)] ? 1.0f : 0.0f;
        };
        l00 = lit(xi, yi, t.r00), l10 = lit(xi + 1, yi, t.r10);
        l01 = lit(xi, yi + 1, t.r01), l11 = lit(xi + 1, yi + 1, t.r11);
    }
    return shared::bakeShadowBlend(t, l00, l10, l01, l11);
}

// Builds the map for light direction `light` covering `points` (the hit points and probe
// positions of one sector). `worldBounds` gives where rays start. Returns the lattice texels
// rendered (rasterized through ShadowTiles, or traced with Embree for alpha-masked worlds).
uint64_t buildShadowMap(const scene::RayScene& rays, const Aabb& worldBounds, vec3 light,
                        float texel, const std::vector<vec3>& points, ShadowMap& map);

// The world's triangles binned to lattice tiles for one light direction (docs/baker.md,
// "Relight"): the light-space triangles (shaders/shared/bake_shadow.h) whose box overlaps one of
// `tiles`, and per tile the list of them (in triangle order). The input of the rasterizer, on
// the CPU (rasterizeTile) and on the GPU (bake_shadow.comp).
struct ShadowRaster {
    float texel = 0.25f;
    std::vector<std::pair<int64_t, int64_t>> tiles; // (tx, ty)
    std::vector<uint32_t> first, count;             // per tile: its range of triIndex
    std::vector<uint32_t> triIndex;                 // into triangles
    std::vector<shared::BakeLatticeTriangle> triangles;
};

// The world's triangles by the XY cells (kCell metres) their box overlaps, so that binning the
// tiles of a few sectors projects only the triangles near them (built once, shared by the
// lattices of every time).
struct TriangleGrid {
    static constexpr float kCell = 32.0f;
    vec2 origin{0.0f};
    int64_t nx = 0, ny = 0;
    std::vector<uint32_t> first; // per cell (y-major), into tris; nx * ny + 1
    std::vector<uint32_t> tris;  // triangle indices, increasing within a cell
    // The triangles of the cells that overlap the XY box [lo, hi], each once, increasing.
    std::vector<uint32_t> near(vec2 lo, vec2 hi) const;
};
std::shared_ptr<const TriangleGrid> makeTriangleGrid(const FlatScene& flat);

// Renders tile i of `raster` into kTile x kTile depths (row-major, +inf where nothing covers a
// texel centre) with the shared rasterizer, texel by texel within each triangle's box.
void rasterizeTile(const ShadowRaster& raster, size_t i, float* depth);

// The shadow lattice of one light direction (one baked time), rendered in square tiles on demand
// and shared by the shadow maps of all sectors: neighbouring sectors' maps overlap by twice the
// capture distance, and a tile is rendered once however many sector maps cover it. A sector's map
// is assembled from the tiles (bit-identical to rendering it directly: the same lattice), so the
// result does not depend on which sector needed a tile first. Tiles are rasterized from the
// world's triangles (lattice.cpp, shaders/shared/bake_shadow.h), or traced with Embree when the
// world has alpha-masked triangles (rasterized()).
class ShadowTiles {
  public:
    static constexpr int kTile = 64;            // texels per tile side
    static int64_t tileOf(int64_t texelIndex) { // floor division by kTile
        return texelIndex >= 0 ? texelIndex / kTile : -((-texelIndex + kTile - 1) / kTile);
    }

    // `grid`: the world's triangle grid (made on the first bin() when not given).
    ShadowTiles(const scene::RayScene& rays, const Aabb& worldBounds, vec3 light, float texel,
                std::shared_ptr<const TriangleGrid> grid = nullptr);
    const std::shared_ptr<const TriangleGrid>& grid() const;

    // The lattice rectangle [x0, x1) x [y0, y1) (texel indices) that covers `points` with the
    // PCF and normal-offset margin.
    struct Rect {
        int64_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
        bool empty() const { return x1 <= x0 || y1 <= y0; }
        uint64_t texels() const { return empty() ? 0 : uint64_t(x1 - x0) * uint64_t(y1 - y0); }
    };
    Rect cover(const std::vector<vec3>& points) const;
    Rect cover(const Aabb& box) const; // the 8 corners of a box

    // Renders every tile of `rects` not yet held (in parallel); returns texels rendered.
    uint64_t ensure(const std::vector<Rect>& rects);
    // The tiles `rects` touch, each once, in order of first appearance.
    static std::vector<std::pair<int64_t, int64_t>> tilesOf(const std::vector<Rect>& rects);
    // The world's triangles binned to `tiles` (the rasterizer's input for them).
    ShadowRaster bin(const std::vector<std::pair<int64_t, int64_t>>& tiles) const;
    // Whether the lattice is rasterized from the triangles: true unless the world has
    // alpha-masked triangles, whose cut-outs only the Embree filter knows (then it is traced).
    bool rasterized() const;
    // A map's frame over `rect` (light, axes, texel, origin and size) with no depths: the GPU
    // path assembles them on the device.
    void frame(const Rect& rect, ShadowMap& map) const;
    // A map over `rect` copied from held tiles (all of them must be held).
    void assemble(const Rect& rect, ShadowMap& map) const;
    // Drops the tiles for which keep(tx, ty) is false.
    template <typename Keep>
    void evict(Keep&& keep) {
        for (auto it = tiles_.begin(); it != tiles_.end();)
            it = keep(int64_t(it->first >> 32) - kBias, int64_t(it->first & 0xffffffffu) - kBias)
                     ? std::next(it)
                     : tiles_.erase(it);
    }
    size_t tileCount() const { return tiles_.size(); }

    vec3 light, axisU, axisV;
    float texel;
    float top;  // depth(p) = top - dot(p, light)
    float tfar; // below the lowest point of the world

  private:
    static constexpr int64_t kBias = int64_t(1) << 30;
    static uint64_t key(int64_t tx, int64_t ty) {
        return (uint64_t(tx + kBias) << 32) | uint64_t(ty + kBias);
    }
    const scene::RayScene* rays_;
    Aabb bounds_;
    mutable std::shared_ptr<const TriangleGrid> grid_;
    std::map<uint64_t, std::vector<float>> tiles_;
};

// Largest shadow map in texels (2048^2, 16 MiB of depth); beyond it the texel doubles until the
// map fits (docs/baker.md).
constexpr uint64_t kMaxShadowMapTexels = uint64_t(2048) * 2048;

// Per probe, per time: the irradiance each hit texel receives from the normalized light
// (max(0, n.l) * visibility + ambient), written to shade[(probe * T + t) * texelsPerProbe + k],
// and, from 2 bounces on, the same at each hit's continuation point in shadeNext (0 where it hit
// nothing; all 0 for 1 bounce).
void relightProbes(const BakeSettings& settings, uint32_t bounces, const CaptureBatch& batch,
                   const std::vector<uint32_t>& probeSector,        // index into maps (per probe)
                   const std::vector<std::vector<ShadowMap>>& maps, // [sector][time]
                   const std::vector<vec3>& lights, std::vector<float>& shade,
                   std::vector<float>& shadeNext);

// Per probe, per time: the 4 basis irradiances E_b = sum_k (albedo_k / pi) * shade_k *
// max(0, b . w_k) * dOmega_k (exact texel solid angles), plus, with `bounces` > 1, the further
// bounces through the probe's own captured radiance in SH (docs/baker.md, "Bounces"). `sky`, per
// probe: the irradiance from a sky of unit radiance, direct and with up to `bounces` surfaces on
// the way, divided by pi.
//
// With `one` (BakeRunOptions::keepOneBounce), also what a one-bounce bake of the same capture
// gives, per probe and time and per probe: surface 1 alone (the first 12 sums) and the sky set's
// direct and one-surface parts. Both are terms of the N-bounce sums, so they cost no rays.
struct OneBounceOut {
    std::vector<ProbeIrradiance>* irradiance = nullptr; // [probe * T + t]
    std::vector<ProbeIrradiance>* sky = nullptr;        // [probe]
};
void projectProbes(const BakeSettings& settings, uint32_t bounces, const CubeLayout& cube,
                   const CaptureBatch& batch, const std::vector<float>& shade,
                   const std::vector<float>& shadeNext, std::vector<ProbeIrradiance>& out,
                   std::vector<ProbeIrradiance>& sky, OneBounceOut one = {});

// The projection's time-independent part and its finish, for sums computed elsewhere (the GPU
// path): `sums[(probe * T + t) * kBakeSumStride + j]` are the per-time sums of the products of
// every hit (bounce 1 and 2 in the basis and as SH fields: shaders/shared/bake_relight.h); the
// result is what projectProbes gives from the same sums.
void finishProjection(const BakeSettings& settings, uint32_t bounces, const CubeLayout& cube,
                      const CaptureBatch& batch, const std::vector<float>& sums,
                      std::vector<ProbeIrradiance>& out, std::vector<ProbeIrradiance>& sky,
                      OneBounceOut one = {});

// Another device for the per-time work of a batch (docs/baker.md, "GPU bake"): the shadow
// lattice from the binned triangles and the sector maps assembled from it, the relight of every
// hit and continuation point with the sector's shadow map, and the projection sums. The CPU
// stages do the rest (capture, binning, the time-independent terms, packing).
struct ShadingJob {
    const BakeSettings* settings = nullptr;
    uint32_t bounces = 1;
    const CubeLayout* cube = nullptr;
    const CaptureBatch* batch = nullptr;
    const std::vector<uint32_t>* probeSector = nullptr;        // per probe: index into maps
    const std::vector<std::vector<ShadowMap>>* maps = nullptr; // [sector][time]
    const std::vector<vec3>* lights = nullptr;                 // per time
    // Per time, when the device renders the shadow lattice (ShadingDevice::rendersShadows): the
    // triangles binned to the tiles of every map that has a frame but no depths; the device
    // renders those tiles and assembles the maps from them. Maps with depths are uploaded.
    const std::vector<ShadowRaster>* rasters = nullptr;
};

class ShadingDevice {
  public:
    virtual ~ShadingDevice() = default;
    // Whether the device renders the shadow lattice from ShadingJob::rasters.
    virtual bool rendersShadows() const { return false; }
    // Fills sums (as finishProjection takes them); adds the seconds of the shadow maps (the
    // upload of the binned triangles, the lattice and the assembly of the maps), of the relight
    // (uploads and shading) and of the projection (sums and their read-back).
    virtual void relightAndSum(const ShadingJob& job, std::vector<float>& sums,
                               double& shadowSeconds, double& relightSeconds,
                               double& projectionSeconds) = 0;
};

// Chooses, for each collided probe, the nearest usable neighbour within 2 columns; returns the
// offset (0, 0) when there is none. `usable(column)` says whether a column holds a baked probe,
// `position(column)` its position.
ivec2 chooseReplacement(ivec2 column, vec3 position, const std::function<bool(ivec2)>& usable,
                        const std::function<vec3(ivec2)>& positionOf);

} // namespace meridian::bake::detail
