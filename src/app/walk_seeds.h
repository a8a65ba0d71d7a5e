// `--walk-from X,Y,Z` (repeatable) for the commands that build a navmesh (bake, inspect): the
// seeds of the walkable regions (docs/navmesh.md, "Reachability").
#pragma once

#include "scene/navmesh.h"

#include <memory>
#include <string>
#include <vector>

namespace meridian::app {

// Each text must be three comma-separated numbers; CLI::ValidationError otherwise.
std::vector<scene::WalkSeed> parseSeeds(const std::vector<std::string>& texts);

// The navmesh of `world` with its kept regions: the seeds when given (checked here, since they
// are options: CLI::ValidationError, exit 2, for a seed outside the world or off walkable
// ground), else the world's spawn nodes, else the default rule. With `requireWalkable`, an Error
// when nothing is walkable.
std::unique_ptr<scene::NavMesh> buildNavmesh(const World& world, const Aabb& bounds,
                                             const std::string& sceneName,
                                             const std::vector<scene::WalkSeed>& seeds,
                                             bool requireWalkable, const FlatScene* flat = nullptr);

} // namespace meridian::app
