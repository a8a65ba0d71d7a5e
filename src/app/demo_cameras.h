// The demo's cameras (docs/demo.md, "Cameras"), chosen from the town's layout (scene/town.h
// TownInfo) and checked against its geometry with rays, so that they stay good for any town size
// and seed:
//   street  — eye height in the longest straight street with buildings close on both sides;
//   plaza   — from the edge of the largest plaza across it, a little above eye height;
//   harbour — from the end of a pier, looking back at the quay and the town;
//   high    — above the sea front, looking down over the roofs into the town.
#pragma once

#include "app/demo_bake.h"
#include "render/camera.h"

#include <string>
#include <vector>

namespace meridian::app {

struct DemoCamera {
    std::string name;        // file-name friendly: "street", "plaza", ...
    std::string description; // one line for the report
    render::Camera camera;
};

std::vector<DemoCamera> chooseCameras(const DemoWorld& world);

} // namespace meridian::app
