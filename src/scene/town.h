// The procedural harbour town with a description of what it built, for tests and tools that need
// to know where things are (docs/town.md). generateTown() in scene.h returns only the world.
#pragma once

#include "scene/scene.h"

#include <vector>

namespace meridian::scene {

struct TownInfo {
    // The town covers x, y in [-halfSize, halfSize] (halfSize = floor(size) / 2). The sea lies
    // south of shoreY at z = 0; the quay promenade runs from shoreY to quayNorthY at quayHeight;
    // north of it the ground rises by hillRise metres towards the northern edge.
    float halfSize = 0.0f;
    float shoreY = 0.0f;
    float quayNorthY = 0.0f;
    float quayHeight = 0.0f;
    float hillRise = 0.0f;

    std::vector<Aabb> buildings;        // closed shells: walls from below ground to the roof top
    std::vector<Aabb> closedCourtyards; // open to the sky, walled all round by buildings;
                                        // z from the lowest ground to the lowest eave around
    std::vector<Aabb> overhangs;        // open ground under an arcade roof or a balcony:
                                        // z.min = ground, z.max = the underside above it
    std::vector<Aabb> plazas;           // z.max = the platform's top
    std::vector<Aabb> piers;            // z.max = the deck's top

    float openGroundArea = 0.0f;   // m²: streets, quay, yards open to them, plazas, pier decks
    float closedGroundArea = 0.0f; // m²: ground of the closed courtyards
    size_t windowCount = 0;

    // Street-level ground height at a northing y (the terrain follows y only; plazas are flat
    // platforms cut into it).
    float groundHeight(float y) const;
};

struct Town {
    World world;
    TownInfo info;
};

// The same world as generateTown(params), with the description. Throws Error when params.size is
// outside [40, 5000] metres or not finite.
Town generateTownWithInfo(const TownParams& params);

} // namespace meridian::scene
