// `meridian merge`: the parts of a sharded bake combined (docs/baker.md, "Shards"). Each part
// holds the sectors of its shard, baked exactly as the single-process bake bakes them; what a
// part cannot hold is the data of a replaced probe whose source column another shard baked, and
// that is a copy of the source's bytes (the full bake encodes the same values: encode(x) of the
// copied floats is the source's bytes). So the merge copies those bytes and writes the union.
#include "probes/merge.h"

#include "core/error.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

namespace meridian::probes {

namespace {

bool sectorLess(ivec2 a, ivec2 b) {
    return a.y != b.y ? a.y < b.y : a.x < b.x;
}

// The same texel grid (each part traces only its own sectors' texels: assembleMaps).
bool sameMapGrid(const HeightField& a, const HeightField& b) {
    return a.width == b.width && a.height == b.height && a.origin == b.origin &&
           a.texelSize == b.texelSize && a.minZ == b.minZ && a.heights.size() == b.heights.size();
}

bool sameLights(const std::vector<BakedLight>& a, const std::vector<BakedLight>& b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
        if (a[i].direction != b[i].direction || a[i].kind != b[i].kind ||
            a[i].intensityScale != b[i].intensityScale || a[i].sunWeight != b[i].sunWeight)
            return false;
    return true;
}

struct Part {
    std::string name;
    Bake bake;
};

// The checks of one part against the first: same N, world, settings, lights and maps; a shard
// index not seen before.
void checkPart(const Part& p, const Part& first, std::map<uint32_t, std::string>& seen) {
    const ShardInfo &s = *p.bake.shard, &f = *first.bake.shard;
    if (s.count != f.count)
        fail("{}: is shard {} of {}, but {} is shard {} of {}: parts of differently split bakes",
             p.name, s.index, s.count, first.name, f.index, f.count);
    if (s.worldHash != f.worldHash)
        fail("{}: another world (content hash {:016x}; {} has {:016x})", p.name, s.worldHash,
             first.name, f.worldHash);
    if (s.settingsHash != f.settingsHash)
        fail("{}: other settings, place, date or world arguments (settings hash {:016x}; {} has "
             "{:016x})",
             p.name, s.settingsHash, first.name, f.settingsHash);
    if (p.bake.settings.layers != first.bake.settings.layers)
        fail("{}: {} height layers per column (LAYR), {} has {}", p.name, p.bake.settings.layers,
             first.name, first.bake.settings.layers);
    if (!sameLights(p.bake.lights, first.bake.lights) ||
        !sameMapGrid(p.bake.maps.aoBlurred, first.bake.maps.aoBlurred) ||
        !sameMapGrid(p.bake.maps.aoTop, first.bake.maps.aoTop) ||
        !sameMapGrid(p.bake.maps.rain, first.bake.maps.rain))
        fail("{}: its main lights or world maps (LITE, WAOM, RAIN) differ from those of {}", p.name,
             first.name);
    auto [it, fresh] = seen.emplace(s.index, p.name);
    if (!fresh)
        fail("{}: shard {} of {} again ({} is that shard too)", p.name, s.index, s.count,
             it->second);
}

// Every sector of the grid is held by exactly one part; returns the holder of each.
std::vector<int32_t> checkCoverage(const std::vector<Part>& parts) {
    const SectorGrid& g = parts[0].bake.grid;
    std::vector<int32_t> holder(size_t(g.sectorsX) * g.sectorsY, -1);
    for (size_t k = 0; k < parts.size(); ++k)
        for (ivec2 s : parts[k].bake.shard->sectors) {
            int32_t& h = holder[size_t(s.y) * g.sectorsX + size_t(s.x)];
            if (h >= 0)
                fail("{}: sector ({}, {}) is also held by {}", parts[k].name, s.x, s.y,
                     parts[size_t(h)].name);
            h = int32_t(k);
        }
    for (size_t k = 0; k < holder.size(); ++k)
        if (holder[k] < 0)
            fail("{}: sector ({}, {}) is held by no part", parts[0].name, k % g.sectorsX,
                 k / g.sectorsX);
    return holder;
}

// Each texel of each world map from the part that holds its sector (the part traced it).
void assembleMaps(std::vector<Part>& parts, const std::vector<int32_t>& holder) {
    const Bake& first = parts[0].bake;
    const float sectorSize = first.settings.spacing * float(first.settings.sectorProbes);
    auto assemble = [&](HeightField WorldMaps::*which) {
        HeightField& out = parts[0].bake.maps.*which;
        for (uint32_t y = 0; y < out.height; ++y)
            for (uint32_t x = 0; x < out.width; ++x) {
                const size_t s = mapTexelSector(out, int(x), int(y), first.grid, sectorSize);
                const size_t k = size_t(y) * out.width + x;
                out.heights[k] = (parts[size_t(holder[s])].bake.maps.*which).heights[k];
            }
    };
    assemble(&WorldMaps::aoBlurred);
    assemble(&WorldMaps::aoTop);
    assemble(&WorldMaps::rain);
}

// Replaced probes get their source's bytes (those of another part, or already equal).
uint64_t copyLinkedData(Bake& bake, const std::vector<int32_t>& partOf,
                        const std::vector<Part>& parts) {
    const uint32_t n = bake.settings.sectorProbes, times = bake.timeCount();
    uint64_t cross = 0;
    for (size_t si = 0; si < bake.sectors.size(); ++si) {
        Sector& sec = bake.sectors[si];
        for (uint32_t v = 0; v < n; ++v)
            for (uint32_t u = 0; u < n; ++u) {
                const ProbeInfo& p = sec.probes[v * n + u];
                if (p.state != ProbeState::Replaced) continue;
                const ivec2 col = sec.index * int(n) + ivec2(int(u), int(v));
                const ivec2 src = col + ivec2(p.linkDx, p.linkDy);
                const ivec2 ss(src.x / int(n), src.y / int(n));
                const int k = src.x < 0 || src.y < 0 ? -1 : bake.findSector(ss);
                const uint32_t su = uint32_t(src.x) - uint32_t(ss.x) * n,
                               sv = uint32_t(src.y) - uint32_t(ss.y) * n;
                if (k < 0 || bake.sectors[size_t(k)].probes[sv * n + su].state != ProbeState::Baked)
                    fail(
                        "{}: the replaced probe of column ({}, {}) links to column ({}, {}), which "
                        "is not a baked probe of any part",
                        parts[size_t(partOf[si])].name, col.x, col.y, src.x, src.y);
                if (partOf[size_t(k)] != partOf[si]) ++cross;
                // The texels, the scale (PSCL) and the sky set (SKYS) are the source's: the full
                // bake encodes the same floats.
                copyProbeData(sec, u, v, bake.sectors[size_t(k)], su, sv, n, times);
            }
    }
    return cross;
}

} // namespace

size_t mapTexelSector(const HeightField& map, int x, int y, const SectorGrid& grid,
                      float sectorSize) {
    const vec2 c = map.texelCenter(x, y);
    const float fx = std::floor((c.x - grid.origin.x) / sectorSize);
    const float fy = std::floor((c.y - grid.origin.y) / sectorSize);
    const size_t i = size_t(std::clamp(fx, 0.0f, float(grid.sectorsX) - 1.0f));
    const size_t j = size_t(std::clamp(fy, 0.0f, float(grid.sectorsY) - 1.0f));
    return j * grid.sectorsX + i;
}

Bake mergeParts(const std::vector<std::filesystem::path>& paths, MergeStats* stats) {
    if (paths.empty()) fail("merge: no parts given");
    std::vector<Part> parts;
    std::map<uint32_t, std::string> seen;
    for (const std::filesystem::path& path : paths) {
        Part p{path.string(), readBake(path)};
        if (!p.bake.shard)
            fail("{}: not a part of a sharded bake (no SHRD section: a full bake, or one made "
                 "without --shard)",
                 p.name);
        if (parts.empty())
            seen.emplace(p.bake.shard->index, p.name);
        else
            checkPart(p, parts[0], seen);
        parts.push_back(std::move(p));
    }
    const uint32_t count = parts[0].bake.shard->count;
    std::string missing;
    for (uint32_t k = 0; k < count; ++k)
        if (!seen.count(k)) missing += (missing.empty() ? "" : ", ") + std::to_string(k);
    if (!missing.empty())
        fail("merge: shard {} of {} missing ({} parts given, the first {})", missing, count,
             parts.size(), parts[0].name);
    assembleMaps(parts, checkCoverage(parts));

    Bake merged = std::move(parts[0].bake);
    std::vector<std::pair<Sector, int32_t>> all;
    for (Sector& s : merged.sectors) all.emplace_back(std::move(s), 0);
    for (size_t k = 1; k < parts.size(); ++k)
        for (Sector& s : parts[k].bake.sectors) all.emplace_back(std::move(s), int32_t(k));
    std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) {
        return sectorLess(a.first.index, b.first.index);
    });
    merged.sectors.clear();
    std::vector<int32_t> partOf;
    for (auto& [sector, part] : all) {
        merged.sectors.push_back(std::move(sector));
        partOf.push_back(part);
    }
    const uint64_t cross = copyLinkedData(merged, partOf, parts);
    merged.shard.reset();
    if (stats) *stats = MergeStats{uint32_t(parts.size()), merged.sectors.size(), cross};
    return merged;
}

} // namespace meridian::probes
