// A small generated two-level test world that is not the town (docs/navmesh.md, "The courtyard"):
// an arcade with a gallery above it, a ramp up to the gallery, a bridge over a street to a
// terrace, and a room with a door. Every solid is a closed box (or wedge) with outward faces, so
// the navmesh's closed-interior test and the baker's collision test see them as solid.
// `meridian export-scene --scene courtyard` writes it as glTF (scripts/make-test-courtyard.sh
// keeps tests/data/courtyard/courtyard.glb).
#pragma once

#include "core/world.h"

#include <string>
#include <vector>

namespace meridian::scene {

struct CourtyardParams {
    // The ramp from the court up to the gallery. Without it the gallery, the bridge and the
    // terrace form a walkable region of their own that nobody reaches from the ground.
    bool ramp = true;
};

// An axis-aligned rectangle of walkable surface at one height.
struct CourtyardFloor {
    std::string name;
    vec2 min{0.0f}, max{0.0f};
    float z = 0.0f;        // the surface's height
    float ceiling = 1e30f; // the underside of what covers it (1e30: open sky)
};

struct CourtyardInfo {
    Aabb bounds;              // x, y of the ground plane; z from below the ground to the roofs
    std::vector<Aabb> solids; // every closed box: buildings, slabs, pillars, walls (not the ramp)
    CourtyardFloor court;     // open ground west of the street (x in [0, 44], y in [0, 28])
    CourtyardFloor arcade;    // ground under the gallery
    CourtyardFloor gallery;   // the gallery's floor (upper level)
    CourtyardFloor bridge;    // the bridge deck over the street (upper level)
    CourtyardFloor street;    // the street under the bridge (ground level)
    CourtyardFloor terrace;   // the east building's flat top, reached over the bridge
    CourtyardFloor room;      // the room's floor (inside, ceiling = its roof slab)
    CourtyardFloor roof;      // the north building's roof and the gallery's roof (not reachable)
    CourtyardFloor roomRoof;  // the room's roof (not reachable)
    Aabb rampFootprint;       // x, y under the ramp (empty without the ramp); z its rise
    Aabb door;                // the room's door opening
    vec3 spawn{0.0f};         // the spawn node (meridian_spawn_court) in the court
};

struct Courtyard {
    World world;
    CourtyardInfo info;
};

// Deterministic: the same world for the same parameters.
Courtyard generateCourtyard(const CourtyardParams& params = {});

} // namespace meridian::scene
