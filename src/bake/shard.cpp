// Which sectors each shard of a bake holds (docs/baker.md, "Shards"): the sectors in (j, i) order
// cut into runs of about equal estimated work. Everything here is integer arithmetic on counts,
// so every shard process computes the same assignment.
#include "bake/maps.h"
#include "bake/stages.h"
#include "core/error.h"
#include "scene/navmesh.h"

#include <algorithm>
#include <cmath>

namespace meridian::bake::detail {

// Work of a sector: each probe costs its 6 R^2 capture rays (the capture, relight and projection
// all scale with them, and they dominate the bake: docs/baker.md, "Bounces"), and each triangle
// whose centroid lies over the sector one unit (placement and the shadow tiles near it; this only
// orders sectors that have no probe, whose cost is otherwise not zero). The probes are estimated
// from the geometry alone, without placing them (a shard's world is only its own region, so it
// cannot place the whole grid): the XY area of the standable triangles (normal within 72 degrees
// of up, placement's test) over the sector, divided by the spacing squared. That counts roofs and
// every layer of a column, an over-estimate of the same order in every built-up sector.
std::vector<uint64_t> sectorWork(const SectorGrid& grid, const BakeSettings& settings,
                                 const FlatScene& flat) {
    const size_t sx = grid.sectorsX, sy = grid.sectorsY;
    const int n = int(settings.sectorProbes);
    const double perColumn = 6.0 * settings.faceResolution * settings.faceResolution /
                             (double(settings.spacing) * double(settings.spacing));
    const float cosStandable = 0.30901699f; // cos 72 degrees (placement.cpp)
    std::vector<double> standable(sx * sy, 0.0);
    std::vector<uint64_t> work(sx * sy, 0);
    const float side = settings.spacing * float(n);
    for (size_t t = 0; t + 2 < flat.indices.size(); t += 3) {
        const vec3 a = flat.positions[flat.indices[t]], b = flat.positions[flat.indices[t + 1]],
                   c = flat.positions[flat.indices[t + 2]];
        const vec3 centre = (a + b + c) / 3.0f;
        const float fx = std::floor((centre.x - grid.origin.x) / side);
        const float fy = std::floor((centre.y - grid.origin.y) / side);
        const size_t i = size_t(std::clamp(fx, 0.0f, float(sx - 1)));
        const size_t j = size_t(std::clamp(fy, 0.0f, float(sy - 1)));
        work[j * sx + i] += 1;
        const vec3 nrm = glm::cross(b - a, c - a);
        const float len = glm::length(nrm);
        if (len > 0.0f && std::abs(nrm.z) >= cosStandable * len)
            standable[j * sx + i] += 0.5 * double(std::abs(nrm.z)); // projected area
    }
    for (size_t k = 0; k < work.size(); ++k) work[k] += uint64_t(standable[k] * perColumn);
    return work;
}

// The work of a sector from its placed probes (the whole grid placed: a shard of the whole world,
// docs/baker.md, "Shards"): 6 R^2 per probe and one per triangle whose centroid lies over
// it.
std::vector<uint64_t> sectorWorkPlaced(const SectorGrid& grid, const BakeSettings& settings,
                                       const FlatScene& flat,
                                       const std::vector<PlacedProbe>& probes) {
    const size_t sx = grid.sectorsX, sy = grid.sectorsY;
    const int n = int(settings.sectorProbes);
    const uint64_t perProbe = 6ull * settings.faceResolution * settings.faceResolution;
    std::vector<uint64_t> work(sx * sy, 0);
    for (const PlacedProbe& p : probes)
        work[size_t(p.column.y / n) * sx + size_t(p.column.x / n)] += perProbe;
    const float side = settings.spacing * float(n);
    for (size_t t = 0; t + 2 < flat.indices.size(); t += 3) {
        const vec3 c = (flat.positions[flat.indices[t]] + flat.positions[flat.indices[t + 1]] +
                        flat.positions[flat.indices[t + 2]]) /
                       3.0f;
        const float fx = std::floor((c.x - grid.origin.x) / side);
        const float fy = std::floor((c.y - grid.origin.y) / side);
        const size_t i = size_t(std::clamp(fx, 0.0f, float(sx - 1)));
        const size_t j = size_t(std::clamp(fy, 0.0f, float(sy - 1)));
        work[j * sx + i] += 1;
    }
    return work;
}

std::vector<uint32_t> assignShards(const SectorGrid& grid, const BakeSettings& settings,
                                   const FlatScene& flat, const std::vector<PlacedProbe>* probes,
                                   uint32_t count) {
    const std::vector<uint64_t> work =
        probes ? sectorWorkPlaced(grid, settings, flat, *probes) : sectorWork(grid, settings, flat);
    uint64_t total = 0;
    for (uint64_t w : work) total += w;
    std::vector<uint32_t> owner(work.size(), 0);
    uint64_t before = 0;
    for (size_t k = 0; k < work.size(); ++k) {
        // The shard whose share of the total holds the middle of this sector's work.
        const uint64_t s = total > 0 ? (uint64_t(count) * (2 * before + work[k])) / (2 * total)
                                     : uint64_t(count) * k / work.size();
        owner[k] = uint32_t(std::min<uint64_t>(s, count - 1));
        before += work[k];
    }
    return owner;
}

void shardBoxes(const SectorGrid& grid, const BakeSettings& settings,
                const std::vector<uint32_t>& owner, uint32_t index, Region* sectors,
                Region* columns) {
    const float side = settings.spacing * float(settings.sectorProbes);
    Region box{vec2(INFINITY), vec2(-INFINITY)};
    for (uint32_t j = 0; j < grid.sectorsY; ++j)
        for (uint32_t i = 0; i < grid.sectorsX; ++i)
            if (owner[size_t(j) * grid.sectorsX + i] == index) {
                box.min = glm::min(box.min, grid.origin + vec2(float(i), float(j)) * side);
                box.max = glm::max(box.max, grid.origin + vec2(float(i + 1), float(j + 1)) * side);
            }
    if (!(box.min.x <= box.max.x)) box = Region{grid.origin, grid.origin}; // no sector at all
    *sectors = box;
    // Column centres lie half a spacing inside; the two rings round the sectors end 1.5
    // spacings outside.
    *columns =
        Region{box.min - vec2(2.0f * settings.spacing), box.max + vec2(2.0f * settings.spacing)};
}

} // namespace meridian::bake::detail

namespace meridian::bake {

using namespace detail;

ShardPlan planShard(const BakeScene& whole, const BakeSettings& settings, uint32_t bounces,
                    const ShardSpec& shard) {
    if (!whole.flat) fail("bake: no world to plan the shard of");
    validateSettings(settings, "bake");
    ShardPlan plan;
    const Aabb& bounds = whole.flat->bounds;
    const SectorGrid grid = makeSectorGrid(bounds, settings);
    plan.owner = assignShards(grid, settings, *whole.flat, nullptr, shard.count);
    shardBoxes(grid, settings, plan.owner, shard.index, &plan.sectors, &plan.columns);
    Region need = plan.columns;
    auto add = [&](const Region& r) {
        need.min = glm::min(need.min, r.min);
        need.max = glm::max(need.max, r.max);
    };
    // Rays: a capture ray reaches the capture distance D from a probe (the halo's too), its
    // continuation D from the hit, and from 2 bounces on one more ray D from the continuation.
    const float d = settings.captureDistance;
    const float reach = (bounces >= 2 ? 3.0f : 2.0f) * d + 1.0f;
    add(Region{plan.columns.min - vec2(reach), plan.columns.max + vec2(reach)});
    // Shadow maps cover the shard's probes, their hits and continuation points (2 D).
    const Region points{plan.sectors.min - vec2(2.0f * d + 1.0f),
                        plan.sectors.max + vec2(2.0f * d + 1.0f)};
    for (float hour : settings.times)
        add(shadowFootprint(bounds, bakeLightDirection(whole, hour), settings.shadowTexel, points));
    // The world maps: vertical rays at the texels of the shard's sectors (those beyond the
    // grid's edge belong to the edge sectors) and the blur's 3 texels round them.
    const float texel = largestMapTexel(bounds);
    add(Region{plan.sectors.min - vec2(8.0f * texel), plan.sectors.max + vec2(8.0f * texel)});
    // The navmesh tiles under the placed columns (the reachability query searches half a
    // spacing round a surface point), each built from its tile and Recast's border.
    if (settings.placement == Placement::Navmesh) {
        Region tiles;
        const float search = 0.5f * settings.spacing + 1.0f; // placement's isReachable box
        scene::navmeshFootprint(bounds, scene::NavAgent{}, plan.columns.min - vec2(search),
                                plan.columns.max + vec2(search), &tiles.min, &tiles.max);
        add(tiles);
    }
    plan.world = need;
    plan.cropped = need.min.x > bounds.min.x || need.min.y > bounds.min.y ||
                   need.max.x < bounds.max.x || need.max.y < bounds.max.y;
    return plan;
}

} // namespace meridian::bake
