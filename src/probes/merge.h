// Merging the parts of a sharded bake (`bake --shard I/N`, docs/baker.md, "Shards") into the
// bake a single process makes: the same bytes.
#pragma once

#include "probes/bakefile.h"

#include <filesystem>
#include <vector>

namespace meridian::probes {

struct MergeStats {
    uint32_t parts = 0;
    uint64_t sectors = 0;    // stored sectors of the merged bake
    uint64_t crossLinks = 0; // replaced probes whose source another part holds (bytes copied)
};

// The sector ([j * sectorsX + i]) under the centre of a world-map texel (clamped to the grid):
// a shard traces the map texels of its own sectors and the merge takes each texel from the part
// that holds its sector (docs/baker.md, "A shard's own world").
size_t mapTexelSector(const HeightField& map, int x, int y, const SectorGrid& grid,
                      float sectorSize);

// Reads every part (each a partial bake with a SHRD section) and combines them. Throws Error
// naming the part when one is not a part (a full bake, a broken file), belongs to another world,
// other settings or another N, repeats a shard, or when a shard of the N is missing; nothing is
// written here.
Bake mergeParts(const std::vector<std::filesystem::path>& parts, MergeStats* stats = nullptr);

} // namespace meridian::probes
