// --walk-from seeds and the navmesh built with them (app/walk_seeds.h).
#include "app/walk_seeds.h"

#include "core/error.h"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cmath>
#include <sstream>

namespace meridian::app {

using scene::NavAgent;
using scene::NavMesh;
using scene::ReachRule;
using scene::WalkSeed;

// --walk-from X,Y,Z (each one three numbers), as navmesh seeds.
std::vector<WalkSeed> parseSeeds(const std::vector<std::string>& texts) {
    std::vector<WalkSeed> seeds;
    for (const std::string& text : texts) {
        std::vector<float> v;
        bool numbers = true;
        std::stringstream ss(text);
        std::string item;
        while (numbers && std::getline(ss, item, ',')) {
            try {
                size_t used = 0;
                v.push_back(std::stof(item, &used));
                numbers = used == item.size() && std::isfinite(v.back());
            } catch (const std::exception&) {
                numbers = false;
            }
        }
        if (!numbers || v.size() != 3)
            throw CLI::ValidationError("--walk-from",
                                       fmt::format("'{}' is not X,Y,Z (three numbers)", text));
        seeds.push_back({vec3(v[0], v[1], v[2]), "--walk-from " + text});
    }
    return seeds;
}

// The navmesh with its kept regions: the --walk-from seeds when given (checked here, since they
// are options: exit 2), else the world's spawn nodes, else the default rule (docs/navmesh.md).
std::unique_ptr<NavMesh> buildNavmesh(const World& world, const Aabb& bounds,
                                      const std::string& sceneName,
                                      const std::vector<WalkSeed>& seeds, bool requireWalkable,
                                      const FlatScene* flat) {
    for (const WalkSeed& s : seeds) {
        // A seed may stand up to the search distance outside the geometry's box.
        const vec3 lo = bounds.min - vec3(1.0f, 1.0f, 2.0f),
                   hi = bounds.max + vec3(1.0f, 1.0f, 2.0f);
        if (glm::any(glm::lessThan(s.point, lo)) || glm::any(glm::greaterThan(s.point, hi)))
            throw CLI::ValidationError(
                "--walk-from",
                fmt::format("{} lies outside the world {} (bounds ({:.2f}, {:.2f}, "
                            "{:.2f}) to ({:.2f}, {:.2f}, {:.2f}))",
                            s.name.substr(sizeof("--walk-from ") - 1), sceneName, bounds.min.x,
                            bounds.min.y, bounds.min.z, bounds.max.x, bounds.max.y, bounds.max.z));
    }
    ReachRule rule;
    rule.useWorldSpawns = seeds.empty();
    // `flat`: a shard's cropped world (docs/baker.md, "A shard's own world").
    auto nav = std::make_unique<NavMesh>(flat ? NavMesh::build(world, *flat, NavAgent{}, rule)
                                              : NavMesh::build(world, NavAgent{}, rule));
    if (requireWalkable && nav->polygons().empty())
        fail("{}: no walkable surface: the navmesh is empty (no surface within {}° of horizontal "
             "with {} m of headroom); --placement grid places probes without it",
             sceneName, NavAgent{}.slopeDeg, NavAgent{}.height);
    if (!seeds.empty()) {
        for (const WalkSeed& s : seeds)
            if (nav->regionNear(s.point, rule.seedSearchXY, rule.seedSearchZ) < 0)
                throw CLI::ValidationError(
                    "--walk-from",
                    fmt::format("{}: no walkable ground of {} within {} m horizontally and {} m "
                                "vertically",
                                s.name.substr(sizeof("--walk-from ") - 1), sceneName,
                                rule.seedSearchXY, rule.seedSearchZ));
        rule.seeds = seeds;
        nav->chooseRegions(rule);
    }
    return nav;
}

} // namespace meridian::app
