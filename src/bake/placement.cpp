// Probe placement (docs/baker.md, "Placement"): one candidate per grid column, found by casting a
// ray straight down through every surface of the column (16 columns per Embree packet).
#include "bake/stages.h"

#include "core/error.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cmath>

namespace meridian::bake::detail {

using scene::RayHit;
using scene::RayScene;

namespace {

// Surfaces followed per column for its layer-0 probe (roof, balcony, arcade, street, ...), and
// as many more below it per further height layer.
constexpr int kSurfacesPerLayer = 8;
// Probes per column at most (mbake.h kMaxLayers).
constexpr int kMaxLayers = int(mbake::kMaxLayers);
// A surface counts as standable when its normal is within ~72° of straight up.
constexpr float kMinUpNormal = 0.3f;
// Vertical half-size of the navmesh search box around a surface point (Recast polygons lie
// within a few voxels of the surface they were built from).
constexpr float kNavSearchZ = 0.75f;

} // namespace

SectorGrid makeSectorGrid(const Aabb& bounds, const BakeSettings& settings) {
    SectorGrid grid;
    const float sp = settings.spacing;
    if (!bounds.valid()) {
        grid.sectorsX = grid.sectorsY = 1;
        return grid;
    }
    grid.origin = vec2(std::floor(bounds.min.x / sp) * sp, std::floor(bounds.min.y / sp) * sp);
    const double cols = std::max(1.0, std::ceil((double(bounds.max.x) - grid.origin.x) / sp));
    const double rows = std::max(1.0, std::ceil((double(bounds.max.y) - grid.origin.y) / sp));
    const double n = settings.sectorProbes;
    if (cols / n > 1e6 || rows / n > 1e6)
        fail("bake: the world ({} x {} m) needs more than a million sectors per side at spacing {}",
             bounds.extent().x, bounds.extent().y, sp);
    grid.sectorsX = uint32_t(std::ceil(cols / n));
    grid.sectorsY = uint32_t(std::ceil(rows / n));
    return grid;
}

namespace {

// The columns to place, row by row. With a region, the packets of 16 are still those of the
// whole grid (a block is traced whole when any of its columns is in the region, and only the
// region's columns are kept): Embree's packet traversal may resolve a ray that grazes an edge
// differently next to other rays, and an update must place exactly what a full bake places.
void collectColumns(const SectorGrid& grid, const BakeSettings& settings, const Region* region,
                    std::vector<ivec2>& columns, std::vector<uint8_t>& keep) {
    const float sp = settings.spacing;
    const int n = int(settings.sectorProbes);
    const int cols = int(grid.sectorsX) * n, rows = int(grid.sectorsY) * n;
    auto inRegion = [&](int gx, int gy) {
        const vec2 c = grid.origin + (vec2(float(gx), float(gy)) + 0.5f) * sp;
        return !region || !(c.x < region->min.x || c.x > region->max.x || c.y < region->min.y ||
                            c.y > region->max.y);
    };
    const size_t total = size_t(cols) * size_t(rows);
    for (size_t first = 0; first < total; first += 16) {
        const size_t end = std::min(total, first + 16);
        bool any = false;
        for (size_t i = first; i < end && !any; ++i)
            any = inRegion(int(i % size_t(cols)), int(i / size_t(cols)));
        if (!any) continue;
        for (size_t i = first; i < end; ++i) {
            const int gx = int(i % size_t(cols)), gy = int(i / size_t(cols));
            columns.push_back({gx, gy});
            keep.push_back(inRegion(gx, gy) ? 1 : 0);
        }
    }
}

struct ColumnResult {
    uint8_t grid = 0, chosen = 0; // chosen: probes placed in the column (its height layers)
    vec3 position[kMaxLayers]{};  // from the highest down
};

// What every column's downward walk needs.
struct ColumnTrace {
    const BakeScene& scene;
    const BakeSettings& settings;
    const SectorGrid& grid;
    bool navmesh = false;
    int layers = 1;     // probes per column at most (settings.layers)
    float top = 0.0f;   // rays start here, above everything
    float reach = 0.0f; // and go at most this far
};

// Whether the surface a downward ray hit can be stood on: facing up, or facing down on a
// double-sided material (a floor modelled with the other winding).
bool standableHit(const World& world, const RayScene& rays, const RayHit& h) {
    const bool doubleSided =
        world.materials.empty()
            ? false
            : world.materials[std::min<size_t>(rays.material(h), world.materials.size() - 1)]
                  .doubleSided;
    const float nz = h.geometricNormal.z;
    return nz > kMinUpNormal || (doubleSided && nz < -kMinUpNormal);
}

// One packet's downward walk: per lane, where the next ray starts and the surface above it.
struct Walk {
    vec3 origin[16];
    float ceiling[16]; // z of the surface above the current one
    bool active[16];
};

// Walks the active lanes of `w` down through at most `surfaces` surfaces each. Pass 0 chooses
// each column's layer-0 probe (grid: the highest surface; navmesh: the highest standable,
// reachable one) and stops the lane there, exactly as one-layer placement always has (the same
// rays in the same packets, so K does not change layer 0); pass 1 goes on below it for the
// further height layers. Returns the rays cast.
uint64_t walkDown(const ColumnTrace& c, int count, int surfaces, bool layers, Walk& w,
                  ColumnResult* results) {
    const RayScene& rays = *c.scene.rays;
    const float sp = c.settings.spacing;
    uint64_t localRays = 0;
    for (int surface = 0; surface < surfaces; ++surface) {
        // Gather the still-active lanes into one packet.
        int lanes[16], m = 0;
        vec3 o[16], d[16];
        for (int i = 0; i < count; ++i)
            if (w.active[i]) {
                lanes[m] = i;
                o[m] = w.origin[i];
                d[m] = vec3(0.0f, 0.0f, -1.0f);
                ++m;
            }
        if (m == 0) break;
        RayHit hits[16];
        rays.intersect16(m, o, d, 0.0f, c.reach, hits);
        localRays += uint64_t(m);
        for (int k = 0; k < m; ++k) {
            const int i = lanes[k];
            const RayHit& h = hits[k];
            if (!h.hit()) {
                w.active[i] = false;
                continue;
            }
            vec3 p = o[k] + d[k] * h.t;
            ColumnResult& res = results[i];
            const bool standable = standableHit(*c.scene.world, rays, h);
            const float headroom = w.ceiling[i] - p.z;
            const float lift = std::min(c.settings.probeHeight, 0.5f * headroom);
            bool done = false;
            if (!layers && surface == 0) {
                // Grid placement: the highest surface of the column, whatever it is.
                res.grid = 1;
                if (!c.navmesh) {
                    res.chosen = 1;
                    res.position[0] = vec3(p.x, p.y, p.z + c.settings.probeHeight);
                    done = true;
                }
            }
            // Navmesh: the highest reachable surface, then (height layers) each further one
            // below it with kLayerHeadroom under the surface above it.
            if (c.navmesh && !done && standable && (!layers || headroom >= kLayerHeadroom) &&
                c.scene.navmesh->isReachable(p + vec3(0.0f, 0.0f, 0.1f), 0.5f * sp, kNavSearchZ)) {
                res.position[res.chosen++] = vec3(p.x, p.y, p.z + lift);
                done = !layers || res.chosen >= c.layers;
            }
            w.ceiling[i] = p.z;
            // Continue just below this surface (pass 1 starts there after pass 0's probe).
            w.origin[i] = vec3(p.x, p.y, p.z - 1e-3f);
            if (done) w.active[i] = false;
        }
    }
    return localRays;
}

// Traces one packet of up to 16 columns (columns[first..first+count)) down through their
// surfaces, choosing each column's probes; returns the rays cast.
uint64_t traceBlock(const ColumnTrace& c, const std::vector<ivec2>& columns, size_t first,
                    int count, ColumnResult* results) {
    Walk w;
    for (int i = 0; i < count; ++i) {
        const vec2 xy = c.grid.origin + (vec2(columns[first + i]) + 0.5f) * c.settings.spacing;
        w.origin[i] = vec3(xy, c.top);
        w.ceiling[i] = INFINITY;
        w.active[i] = true;
    }
    uint64_t rays = walkDown(c, count, kSurfacesPerLayer, false, w, results);
    if (c.layers <= 1) return rays;
    // Height layers: the columns that have their layer-0 probe walk on below it.
    for (int i = 0; i < count; ++i) w.active[i] = results[i].chosen == 1;
    return rays + walkDown(c, count, kSurfacesPerLayer * (c.layers - 1), true, w, results);
}

} // namespace

PlacementResult placeProbes(const BakeScene& scene, const BakeSettings& settings,
                            const SectorGrid& grid, const Region* region) {
    const bool navmesh = settings.placement == Placement::Navmesh;
    if (navmesh && !scene.navmesh) fail("bake: navmesh placement needs a navmesh");
    const Aabb bounds = scene.flat->bounds;
    std::vector<ivec2> columns;
    std::vector<uint8_t> keep;
    collectColumns(grid, settings, region, columns, keep);

    std::vector<ColumnResult> results(columns.size());
    std::atomic<uint64_t> rayCount{0};
    if (!bounds.valid() || columns.empty()) return {};
    const ColumnTrace trace{scene,
                            settings,
                            grid,
                            navmesh,
                            navmesh ? int(std::clamp(settings.layers, 1u, uint32_t(kMaxLayers)))
                                    : 1,
                            bounds.max.z + 1.0f,
                            bounds.max.z - bounds.min.z + 2.0f};
    tbb::parallel_for(tbb::blocked_range<size_t>(0, (columns.size() + 15) / 16),
                      [&](const tbb::blocked_range<size_t>& r) {
                          uint64_t localRays = 0;
                          for (size_t block = r.begin(); block != r.end(); ++block) {
                              const size_t first = block * 16;
                              const int count = int(std::min<size_t>(16, columns.size() - first));
                              localRays +=
                                  traceBlock(trace, columns, first, count, &results[first]);
                          }
                          rayCount += localRays;
                      });

    PlacementResult out;
    out.rays = rayCount.load();
    for (size_t i = 0; i < columns.size(); ++i) {
        if (!keep[i]) continue;
        out.gridProbes += results[i].grid;
        if (!results[i].chosen) continue;
        out.probes.push_back({columns[i], results[i].position[0], 0});
        for (uint32_t l = 1; l < results[i].chosen; ++l)
            out.layers.push_back({columns[i], results[i].position[l], l});
    }
    out.navmeshProbes = navmesh ? out.probes.size() : out.gridProbes;
    return out;
}

} // namespace meridian::bake::detail
