// The world's top-down maps that the bake file carries for the renderer (docs/heightfield.md):
// world AO's height field (top and 7x7-blurred) and the rain-occlusion map. Cast with Embree by
// the baker so that the renderer uploads data and traces nothing.
#pragma once

#include "probes/bakefile.h"
#include "scene/raytrace.h"

#include <functional>
#include <vector>

namespace meridian::bake {

struct MapSettings {
    float worldAoTexel = 1.0f; // metres per world-AO texel (before the blur)
    float rainTexel = 0.5f;    // metres per rain-map texel
};

// Both maps over `bounds`' XY plus a margin of 4 texels, at most 4096 texels a side (the texel
// grows for larger worlds).
probes::WorldMaps buildWorldMaps(const scene::RayScene& rays, const Aabb& bounds,
                                 const MapSettings& settings = {});

// The maps of shard `index` alone: the texels whose sector (probes::mapTexelSector) `owner`
// gives to it are those of the whole world's maps; every other texel is the map's minZ. The merge
// takes each texel from its sector's part (docs/baker.md, "A shard's own world").
probes::WorldMaps buildShardMaps(const scene::RayScene& rays, const Aabb& bounds,
                                 const probes::SectorGrid& grid, float sectorSize,
                                 const std::vector<uint32_t>& owner, uint32_t index,
                                 const MapSettings& settings = {});

// The largest texel of the two maps over `bounds` (they grow past 4096 texels a side), metres.
float largestMapTexel(const Aabb& bounds, const MapSettings& settings = {});

// The main light of each baked time: the direction the bake used (BakeScene::lightDirection),
// with the kind and intensity scale of core/sun.h mainLight when that is where the direction came
// from, else kind Other at full intensity (an art-directed light).
std::vector<probes::BakedLight> bakedLights(const struct BakeScene& scene,
                                            const probes::BakeSettings& settings);

// The light directions to bake `times` with: `lights`' own when they are art-directed (one per
// time, probes/lights.h), else the sky model's for `location` (core/sun.h mainLight).
std::function<vec3(double)> lightDirections(std::vector<probes::BakedLight> lights,
                                            std::vector<float> times, const GeoLocation& location);

} // namespace meridian::bake
