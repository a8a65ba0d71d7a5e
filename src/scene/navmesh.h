// The walkable navmesh of a world (Recast) and reachability queries on it (Detour).
// Implemented in scene/navmesh.cpp.
#pragma once

#include "core/world.h"

#include <memory>
#include <string>
#include <vector>

namespace meridian::scene {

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
    bool reachable = false; // in a kept region (see ReachRule)
    // Connected component (over polygon links, across tiles); components are numbered by
    // decreasing area, so 0 is the largest. NavMesh::regions() is indexed by it.
    int component = -1;
};

// A point where people start walking (docs/navmesh.md, "Reachability"): a glTF spawn node, or
// `--walk-from X,Y,Z`. `name` is what messages call it.
struct WalkSeed {
    vec3 point{0.0f};
    std::string name;
};

// Which connected regions of the navmesh count as reachable.
struct ReachRule {
    // When not empty: exactly the regions that hold a seed (each seed must lie within
    // seedSearchXY horizontally and seedSearchZ vertically of walkable ground, else Error).
    std::vector<WalkSeed> seeds;
    float seedSearchXY = 1.0f;
    float seedSearchZ = 2.0f;
    // Without seeds: a region is large when its area is at least this fraction of the largest
    // region's; every large region that touches the lowest large level is kept (docs/navmesh.md).
    float largeFraction = 0.2f;
    // NavMesh::build(const World&, ...) takes World::spawns as the seeds when `seeds` is empty
    // and this is true.
    bool useWorldSpawns = true;
};

// One connected region (component) of the navmesh.
struct NavRegion {
    float area = 0.0f; // m², projected on XY
    float minZ = 0.0f, maxZ = 0.0f;
    int polygons = 0;
    bool large = false;
    bool kept = false;
    std::string why; // one phrase: why it is kept or not
};

// The XY rectangle of geometry that the navmesh tiles over [lo, hi] read: the tiles (of the grid
// a build over `bounds` uses) that the rectangle touches, grown by Recast's border. A world
// cropped to hold this rectangle builds those tiles exactly as the whole world does
// (docs/baker.md, "A shard's own world").
void navmeshFootprint(const Aabb& bounds, const NavAgent& agent, vec2 lo, vec2 hi, vec2* outLo,
                      vec2* outHi);

class NavMesh {
  public:
    // Builds the navmesh over the flat scene and keeps regions by `rule` (chooseRegions).
    // Throws Error when Recast or Detour fails (out of memory, too many polygons in a tile), or
    // when a seed lies on no walkable ground.
    static NavMesh build(const FlatScene& scene, const NavAgent& agent = {},
                         const ReachRule& rule = {});
    // The same over flatten(world); when the world has a sea, surfaces at sea level and below are
    // not walkable (agent.minWalkableZ is raised to 1 cm above sea level; one voxel tolerance).
    // Without seeds in `rule`, the world's spawn points (World::spawns) are the seeds (unless
    // rule.useWorldSpawns is false).
    static NavMesh build(const World& world, const NavAgent& agent = {},
                         const ReachRule& rule = {});
    // The same over a given flattening of the world (a shard's cropped one: scene/scene.h
    // cropFlatScene), with the world's sea and spawn points.
    static NavMesh build(const World& world, const FlatScene& flat, const NavAgent& agent = {},
                         const ReachRule& rule = {});
    NavMesh();
    ~NavMesh();
    NavMesh(NavMesh&&) noexcept;
    NavMesh& operator=(NavMesh&&) noexcept;

    const std::vector<NavPolygon>& polygons() const;
    float walkableArea() const;  // m², all polygons
    float reachableArea() const; // m², reachable polygons
    int componentCount() const;  // connected components of the polygon graph
    // The components, by decreasing area (index = NavPolygon::component).
    const std::vector<NavRegion>& regions() const;
    // Chooses again which regions are reachable (polygon flags, reachable area, regions()).
    void chooseRegions(const ReachRule& rule);
    int tileCount() const;       // tiles that hold polygons
    double buildSeconds() const; // wall-clock time of build()

    // Nearest point of the navmesh to p within `searchXY` metres horizontally and `searchZ`
    // vertically (the point returned lies inside that axis-aligned box); false when none.
    // `reachableOnly` restricts to the kept regions. Thread-safe (the search keeps its state on
    // the stack; the Detour query object is only read).
    bool nearestPoint(vec3 p, float searchXY, float searchZ, bool reachableOnly,
                      vec3* nearest) const;

    // The component of the nearest polygon within the box (as nearestPoint), or -1.
    int regionNear(vec3 p, float searchXY, float searchZ) const;

    // True when a reachable polygon lies under/around p (within the search box).
    bool isReachable(vec3 p, float searchXY = 0.5f, float searchZ = 2.0f) const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace meridian::scene
