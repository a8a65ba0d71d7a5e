// The walkable navmesh of a world (Recast) and reachability queries on it (Detour).
// Implemented in scene/navmesh.cpp.
#pragma once

#include "scene/world.h"

#include <memory>
#include <vector>

namespace meridian {

struct NavAgent {
    float height = 1.8f;    // metres of headroom needed
    float radius = 0.4f;    // metres kept clear of walls
    float climb = 0.5f;     // highest step climbed, metres
    float slopeDeg = 45.0f; // steepest walkable slope
    float cellSize = 0.3f;  // Recast voxel size in XY, metres
    float cellHeight = 0.2f; // Recast voxel size in Z, metres
};

// One navmesh polygon, in world axes (+Z up), for drawing and statistics.
struct NavPolygon {
    std::vector<vec3> vertices;
    float area = 0.0f; // m², projected on XY
    bool reachable = false; // connected to the main walkable region
};

class NavMesh {
public:
    // Builds the navmesh over the flat scene. The main walkable region is the connected component
    // of polygons with the largest area; a polygon is reachable when it belongs to it.
    static NavMesh build(const FlatScene& scene, const NavAgent& agent = {});
    NavMesh();
    ~NavMesh();
    NavMesh(NavMesh&&) noexcept;
    NavMesh& operator=(NavMesh&&) noexcept;

    const std::vector<NavPolygon>& polygons() const;
    float walkableArea() const;  // m², all polygons
    float reachableArea() const; // m², reachable polygons

    // Nearest point of the navmesh to p within `searchXY` metres horizontally and `searchZ`
    // vertically; false when none. `reachableOnly` restricts to the main region.
    bool nearestPoint(vec3 p, float searchXY, float searchZ, bool reachableOnly, vec3* nearest) const;

    // True when a reachable polygon lies under/around p (within the search box).
    bool isReachable(vec3 p, float searchXY = 0.5f, float searchZ = 2.0f) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace meridian
