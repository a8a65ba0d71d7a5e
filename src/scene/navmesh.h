// The walkable navmesh of a world (Recast) and reachability queries on it (Detour).
// Implemented in scene/navmesh.cpp.
#pragma once

#include "core/world.h"

#include <memory>
#include <vector>

namespace meridian {

struct NavAgent {
    float height = 1.8f;    // metres of headroom needed
    float radius = 0.4f;    // metres kept clear of walls
    float climb = 0.5f;     // highest step climbed, metres
    float slopeDeg = 45.0f; // steepest walkable slope
    float cellSize = 0.3f;  // Recast voxel size in XY, metres
    // Recast voxel size in Z, metres. 0.1 rather than 0.2 so that the 0.5 m climb is a whole
    // number of voxels (Recast floors climb/cellHeight; at 0.2 a 0.5 m climb becomes 0.4 m).
    float cellHeight = 0.1f;
    // Surfaces below this height (within one voxel) are not walkable: the sea surface and the
    // sea floor. build(const World&) sets it from World::seaLevel when the world has a sea.
    float minWalkableZ = -1e30f;
    // Side of one navmesh tile in voxels (128 * 0.3 m = 38.4 m). Tiles are built in parallel;
    // the build grows them (doubling) when a world needs more tiles than 32-bit polygon
    // references can address.
    int tileCells = 128;
    // Floors inside closed meshes (the inside of a building box, under a crate) are not walkable:
    // a ray cast up from them meets the back of a surface first (scene/navmesh.cpp).
    bool solidInteriors = true;
};

// One navmesh polygon, in world axes (+Z up), for drawing and statistics.
struct NavPolygon {
    std::vector<vec3> vertices;
    float area = 0.0f;      // m², projected on XY
    bool reachable = false; // connected to the main walkable region
    // Connected component (over polygon links, across tiles); components are numbered by
    // decreasing area, so 0 is the main region.
    int component = -1;
};

class NavMesh {
public:
    // Builds the navmesh over the flat scene. The main walkable region is the connected component
    // of polygons with the largest area; a polygon is reachable when it belongs to it.
    // Throws Error when Recast or Detour fails (out of memory, too many polygons in a tile).
    static NavMesh build(const FlatScene& scene, const NavAgent& agent = {});
    // The same over flatten(world); when the world has a sea, surfaces at sea level and below are
    // not walkable (agent.minWalkableZ is raised to 1 cm above sea level; one voxel tolerance).
    static NavMesh build(const World& world, const NavAgent& agent = {});
    NavMesh();
    ~NavMesh();
    NavMesh(NavMesh&&) noexcept;
    NavMesh& operator=(NavMesh&&) noexcept;

    const std::vector<NavPolygon>& polygons() const;
    float walkableArea() const;  // m², all polygons
    float reachableArea() const; // m², reachable polygons
    int componentCount() const;  // connected components of the polygon graph
    int tileCount() const;       // tiles that hold polygons
    double buildSeconds() const; // wall-clock time of build()

    // Nearest point of the navmesh to p within `searchXY` metres horizontally and `searchZ`
    // vertically (the point returned lies inside that axis-aligned box); false when none.
    // `reachableOnly` restricts to the main region. Thread-safe (the search keeps its state on
    // the stack; the Detour query object is only read).
    bool nearestPoint(vec3 p, float searchXY, float searchZ, bool reachableOnly,
                      vec3* nearest) const;

    // True when a reachable polygon lies under/around p (within the search box).
    bool isReachable(vec3 p, float searchXY = 0.5f, float searchZ = 2.0f) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace meridian
