// The probe placement map of the demo report (docs/demo.md, "Probe placement"): the world's
// height field drawn top-down twice, side by side. Left: every probe of grid placement (one per
// column with a surface, at its highest free spot). Right: the bake's navmesh placement, each grid
// probe coloured by what became of it: kept (over the reachable navmesh), trimmed (not over it),
// replaced (it collided with geometry and holds a neighbour's data; a short line points at that
// neighbour). A legend with the counts sits under the panels.
#pragma once

#include "app/demo_bake.h"
#include "core/image.h"

namespace meridian::app {

struct PlacementCounts {
    uint64_t grid = 0;     // probes of grid placement
    uint64_t kept = 0;     // navmesh placement: baked from their own capture
    uint64_t trimmed = 0;  // grid probes with no probe in the bake (off the navmesh, or a
                           // collision with no usable neighbour: `unresolved` of the bake stats)
    uint64_t replaced = 0; // collided, given a neighbour's data
};

struct PlacementMap {
    Image8 image;
    PlacementCounts counts;
};

// `panelSize`: pixels along the longer side of the world in each panel.
PlacementMap drawPlacementMap(const DemoWorld& world, const probes::Bake& bake, int panelSize);

} // namespace meridian::app
