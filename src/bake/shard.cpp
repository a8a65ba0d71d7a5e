// Which sectors each shard of a bake holds (docs/baker.md, "Shards"): the sectors in (j, i) order
// cut into runs of about equal estimated work. Everything here is integer arithmetic on counts,
// so every shard process computes the same assignment.
#include "bake/stages.h"

#include <algorithm>

namespace meridian::bake::detail {

// Work of a sector: each probe costs its 6 R^2 capture rays (the capture, relight and projection
// all scale with them, and they dominate the bake: docs/baker.md, "Bounces"), and each triangle
// whose centroid lies over the sector one unit (placement and the shadow tiles near it; this only
// orders sectors that have no probe, whose cost is otherwise not zero).
std::vector<uint64_t> sectorWork(const SectorGrid& grid, const BakeSettings& settings,
                                 const FlatScene& flat, const std::vector<PlacedProbe>& probes) {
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
                                   const FlatScene& flat, const std::vector<PlacedProbe>& probes,
                                   uint32_t count) {
    const std::vector<uint64_t> work = sectorWork(grid, settings, flat, probes);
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

} // namespace meridian::bake::detail
