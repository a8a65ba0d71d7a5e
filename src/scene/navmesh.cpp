// Tiled Recast build (after RecastDemo's Sample_TileMesh pipeline: rasterize, filter, compact,
// erode, watershed regions, contours, polygons, detail mesh), one Detour tile per Recast tile,
// then reachability as connected components of Detour's polygon links.
#include "scene/navmesh.h"

#include "core/error.h"
#include "core/log.h"
#include "scene/raytrace.h"

#include <DetourNavMesh.h>
#include <DetourNavMeshBuilder.h>
#include <DetourNavMeshQuery.h>
#include <Recast.h>

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numeric>
#include <string>

namespace meridian::scene {

namespace {

// Recast is Y-up; the world is Z-up. Recast (x, y, z) = world (x, z, -y): a rotation about X
// (determinant +1), so counter-clockwise triangles stay counter-clockwise.
inline void toRecast(vec3 p, float* out) {
    out[0] = p.x;
    out[1] = p.z;
    out[2] = -p.y;
}
inline vec3 fromRecast(const float* r) {
    return vec3(r[0], -r[2], r[1]);
}

// Polygon flags (Detour 1.5.1's dtQueryFilter is not virtual, so reachability is a flag and
// queries select it with include flags).
constexpr unsigned short kFlagReachable = 1;
constexpr unsigned short kFlagUnreachable = 2;

// Keeps the first error Recast reports, so a failed tile can say why.
class RecastContext : public rcContext {
  public:
    RecastContext() : rcContext(true) { enableTimer(false); }
    std::string error;

  protected:
    void doLog(const rcLogCategory category, const char* msg, const int len) override {
        if (category == RC_LOG_ERROR && error.empty()) error.assign(msg, size_t(std::max(len, 0)));
    }
};

template <typename T, void (*Free)(T*)>
struct RecastPtr {
    T* p = nullptr;
    explicit RecastPtr(T* ptr) : p(ptr) {}
    ~RecastPtr() {
        if (p) Free(p);
    }
    RecastPtr(const RecastPtr&) = delete;
    RecastPtr& operator=(const RecastPtr&) = delete;
    T* operator->() const { return p; }
    T& operator*() const { return *p; }
};

struct TileResult {
    unsigned char* data = nullptr; // dtAlloc'd; owned by the navmesh once added
    int size = 0;
    std::string error;
};

struct BuildInput {
    std::vector<float> verts;                    // Recast space, 3 per vertex
    std::vector<int> tris;                       // 3 per triangle
    std::vector<unsigned char> areas;            // per triangle
    std::vector<std::vector<int>> tileTriangles; // triangle indices overlapping each tile (+border)
    rcConfig base{};     // shared configuration; per-tile bounds filled in later
    float rbmin[3] = {}; // Recast-space bounds of the whole world
    float rbmax[3] = {};
    int tilesX = 0, tilesZ = 0;
    float tileWorld = 0.0f; // tile side in metres
    float minWalkableY = -1e30f;
    const RayScene* rays = nullptr; // for the closed-interior test; null when it is off
};

// Recast sees surfaces, not volumes: the floor inside a closed box (a building, a crate) is a
// span with headroom under the box's top. Such a floor is inside a closed mesh, which a ray cast
// straight up from it tells: the first surface it meets is seen from behind (its front, the
// counter-clockwise side, faces up and away). Those spans are made unwalkable. A single-sided
// surface seen from below (an awning modelled as one up-facing quad) counts as solid too.
void markInteriorSpans(const RayScene& rays, rcHeightfield& hf) {
    struct Candidate {
        rcSpan* span;
        vec3 origin;
    };
    std::vector<Candidate> candidates;
    for (int z = 0; z < hf.height; ++z) {
        for (int x = 0; x < hf.width; ++x) {
            for (rcSpan* s = hf.spans[x + z * hf.width]; s; s = s->next) {
                if (s->area == RC_NULL_AREA || !s->next) continue; // open sky above the top span
                const float r[3] = {hf.bmin[0] + (float(x) + 0.5f) * hf.cs,
                                    hf.bmin[1] + float(s->smax) * hf.ch + 0.05f,
                                    hf.bmin[2] + (float(z) + 0.5f) * hf.cs};
                candidates.push_back({s, fromRecast(r)});
            }
        }
    }
    std::array<vec3, 16> origins;
    std::array<vec3, 16> dirs;
    std::array<RayHit, 16> hits;
    dirs.fill(vec3(0.0f, 0.0f, 1.0f));
    for (size_t i = 0; i < candidates.size(); i += 16) {
        const int count = int(std::min<size_t>(16, candidates.size() - i));
        for (int k = 0; k < count; ++k) origins[size_t(k)] = candidates[i + size_t(k)].origin;
        rays.intersect16(count, origins.data(), dirs.data(), 0.0f, 1e30f, hits.data());
        for (int k = 0; k < count; ++k)
            if (hits[size_t(k)].hit() && hits[size_t(k)].geometricNormal.z > 0.0f)
                candidates[i + size_t(k)].span->area = RC_NULL_AREA;
    }
}

// The tile's configuration: the shared one with the tile's bounds, grown by the border.
rcConfig tileConfig(const BuildInput& in, int tx, int tz) {
    rcConfig cfg = in.base;
    cfg.bmin[0] = in.rbmin[0] + tx * in.tileWorld;
    cfg.bmin[1] = in.rbmin[1];
    cfg.bmin[2] = in.rbmin[2] + tz * in.tileWorld;
    cfg.bmax[0] = cfg.bmin[0] + in.tileWorld;
    cfg.bmax[1] = in.rbmax[1];
    cfg.bmax[2] = cfg.bmin[2] + in.tileWorld;
    // The border lets each tile see the geometry next to it, so erosion and ledge filtering
    // agree across tile edges (Recast documents borderSize = walkableRadius + 3).
    const float border = cfg.borderSize * cfg.cs;
    cfg.bmin[0] -= border;
    cfg.bmin[2] -= border;
    cfg.bmax[0] += border;
    cfg.bmax[2] += border;
    return cfg;
}

// Rasterizes the tile's triangles and filters the spans (sea, closed interiors, obstacles,
// ledges, low headroom). Returns the Recast step that failed, or nullptr.
const char* rasterizeTile(RecastContext& ctx, const BuildInput& in, const std::vector<int>& triIds,
                          const rcConfig& cfg, rcHeightfield& solid) {
    if (!rcCreateHeightfield(&ctx, solid, cfg.width, cfg.height, cfg.bmin, cfg.bmax, cfg.cs,
                             cfg.ch))
        return "rcCreateHeightfield";

    std::vector<int> tris;
    std::vector<unsigned char> areas;
    tris.reserve(triIds.size() * 3);
    areas.reserve(triIds.size());
    for (int t : triIds) {
        tris.insert(tris.end(), &in.tris[size_t(t) * 3], &in.tris[size_t(t) * 3] + 3);
        areas.push_back(in.areas[size_t(t)]);
    }
    if (!rcRasterizeTriangles(&ctx, in.verts.data(), int(in.verts.size() / 3), tris.data(),
                              areas.data(), int(areas.size()), solid, cfg.walkableClimb))
        return "rcRasterizeTriangles";

    // Under the sea nothing is walkable: drop the area of spans whose surface is below the limit.
    // Rasterization rounds a span's top up to the next voxel (and float error can add one more
    // step at exact multiples), so a surface at z has its top in [z, z + ch]: compare with
    // limit + ch.
    if (in.minWalkableY > -1e29f) {
        const float limit = in.minWalkableY + solid.ch + 1e-3f;
        for (int i = 0; i < solid.width * solid.height; ++i)
            for (rcSpan* s = solid.spans[i]; s; s = s->next)
                if (solid.bmin[1] + float(s->smax) * solid.ch < limit) s->area = RC_NULL_AREA;
    }

    if (in.rays) markInteriorSpans(*in.rays, solid);

    rcFilterLowHangingWalkableObstacles(&ctx, cfg.walkableClimb, solid);
    rcFilterLedgeSpans(&ctx, cfg.walkableHeight, cfg.walkableClimb, solid);
    rcFilterWalkableLowHeightSpans(&ctx, cfg.walkableHeight, solid);
    return nullptr;
}

// The compact heightfield, eroded and split into watershed regions. Returns the failed step.
const char* partitionTile(RecastContext& ctx, const rcConfig& cfg, rcHeightfield& solid,
                          rcCompactHeightfield& chf) {
    if (!rcBuildCompactHeightfield(&ctx, cfg.walkableHeight, cfg.walkableClimb, solid, chf))
        return "rcBuildCompactHeightfield";
    if (chf.spanCount == 0) return nullptr;
    if (!rcErodeWalkableArea(&ctx, cfg.walkableRadius, chf)) return "rcErodeWalkableArea";
    // Watershed partitioning gives the best polygons for open ground (RecastDemo's default).
    if (!rcBuildDistanceField(&ctx, chf)) return "rcBuildDistanceField";
    if (!rcBuildRegions(&ctx, chf, cfg.borderSize, cfg.minRegionArea, cfg.mergeRegionArea))
        return "rcBuildRegions";
    return nullptr;
}

// Detour tile data from the polygon and detail meshes (every polygon starts reachable; flags
// are set after the components are known). Returns the failed step.
const char* createTileData(const rcConfig& cfg, int tx, int tz, rcPolyMesh& pmesh,
                           const rcPolyMeshDetail& dmesh, TileResult& result) {
    if (pmesh.nverts >= 0xffff)
        return "the tile's polygon mesh (more than 65534 vertices; lower tileCells)";
    for (int i = 0; i < pmesh.npolys; ++i) pmesh.flags[i] = kFlagReachable;

    dtNavMeshCreateParams params{};
    params.verts = pmesh.verts;
    params.vertCount = pmesh.nverts;
    params.polys = pmesh.polys;
    params.polyAreas = pmesh.areas;
    params.polyFlags = pmesh.flags;
    params.polyCount = pmesh.npolys;
    params.nvp = pmesh.nvp;
    params.detailMeshes = dmesh.meshes;
    params.detailVerts = dmesh.verts;
    params.detailVertsCount = dmesh.nverts;
    params.detailTris = dmesh.tris;
    params.detailTriCount = dmesh.ntris;
    params.walkableHeight = float(cfg.walkableHeight) * cfg.ch;
    params.walkableRadius = float(cfg.walkableRadius) * cfg.cs;
    params.walkableClimb = float(cfg.walkableClimb) * cfg.ch;
    params.tileX = tx;
    params.tileY = tz;
    params.tileLayer = 0;
    rcVcopy(params.bmin, pmesh.bmin);
    rcVcopy(params.bmax, pmesh.bmax);
    params.cs = cfg.cs;
    params.ch = cfg.ch;
    params.buildBvTree = true;
    if (!dtCreateNavMeshData(&params, &result.data, &result.size)) return "dtCreateNavMeshData";
    return nullptr;
}

TileResult buildTile(const BuildInput& in, int tx, int tz) {
    TileResult result;
    const std::vector<int>& triIds = in.tileTriangles[size_t(tz) * in.tilesX + tx];
    if (triIds.empty()) return result;
    const rcConfig cfg = tileConfig(in, tx, tz);

    RecastContext ctx;
    auto failTile = [&](const char* step) {
        result.error = fmt::format("navmesh: tile ({}, {}): {} failed{}{}", tx, tz, step,
                                   ctx.error.empty() ? "" : ": ", ctx.error);
        return result;
    };

    RecastPtr<rcHeightfield, rcFreeHeightField> solid(rcAllocHeightfield());
    if (!solid.p) return failTile("rcAllocHeightfield");
    if (const char* step = rasterizeTile(ctx, in, triIds, cfg, *solid)) return failTile(step);

    RecastPtr<rcCompactHeightfield, rcFreeCompactHeightfield> chf(rcAllocCompactHeightfield());
    if (!chf.p) return failTile("rcAllocCompactHeightfield");
    if (const char* step = partitionTile(ctx, cfg, *solid, *chf)) return failTile(step);
    if (chf->spanCount == 0) return result;

    RecastPtr<rcContourSet, rcFreeContourSet> cset(rcAllocContourSet());
    if (!cset.p) return failTile("rcAllocContourSet");
    if (!rcBuildContours(&ctx, *chf, cfg.maxSimplificationError, cfg.maxEdgeLen, *cset))
        return failTile("rcBuildContours");
    if (cset->nconts == 0) return result;

    RecastPtr<rcPolyMesh, rcFreePolyMesh> pmesh(rcAllocPolyMesh());
    if (!pmesh.p) return failTile("rcAllocPolyMesh");
    if (!rcBuildPolyMesh(&ctx, *cset, cfg.maxVertsPerPoly, *pmesh))
        return failTile("rcBuildPolyMesh");
    if (pmesh->npolys == 0) return result;

    RecastPtr<rcPolyMeshDetail, rcFreePolyMeshDetail> dmesh(rcAllocPolyMeshDetail());
    if (!dmesh.p) return failTile("rcAllocPolyMeshDetail");
    if (!rcBuildPolyMeshDetail(&ctx, *pmesh, *chf, cfg.detailSampleDist, cfg.detailSampleMaxError,
                               *dmesh))
        return failTile("rcBuildPolyMeshDetail");
    if (const char* step = createTileData(cfg, tx, tz, *pmesh, *dmesh, result))
        return failTile(step);
    return result;
}

float polygonAreaXY(const std::vector<vec3>& v) {
    // Shoelace formula on the XY projection.
    double a = 0.0;
    for (size_t i = 0, n = v.size(); i < n; ++i) {
        const vec3& p = v[i];
        const vec3& q = v[(i + 1) % n];
        a += double(p.x) * q.y - double(q.x) * p.y;
    }
    return float(std::abs(a) * 0.5);
}

int ceilLog2(uint32_t v) {
    int bits = 0;
    while ((1u << bits) < v) ++bits;
    return bits;
}

void checkAgent(const NavAgent& agent) {
    if (!(agent.cellSize > 0.0f) || !(agent.cellHeight > 0.0f))
        fail("navmesh: cell size {} m and cell height {} m must be positive", agent.cellSize,
             agent.cellHeight);
    if (!(agent.height > 0.0f) || !(agent.radius >= 0.0f) || !(agent.climb >= 0.0f))
        fail("navmesh: agent height {} m, radius {} m and climb {} m must not be negative",
             agent.height, agent.radius, agent.climb);
    if (!(agent.slopeDeg > 0.0f && agent.slopeDeg < 90.0f))
        fail("navmesh: slope {} degrees is not in (0, 90)", agent.slopeDeg);
    if (agent.tileCells < 16) fail("navmesh: tile size {} voxels is below 16", agent.tileCells);
}

// The Recast-space bounds, voxel sizes, shared configuration and tile grid of a build. Returns
// the bits of a polygon reference that name the tile.
int configureBuild(const FlatScene& scene, const NavAgent& agent, BuildInput& in) {
    // Vertical extent: everything in the scene plus headroom above the highest surface.
    in.rbmin[0] = scene.bounds.min.x;
    in.rbmin[1] = scene.bounds.min.z - 1.0f;
    in.rbmin[2] = -scene.bounds.max.y;
    in.rbmax[0] = scene.bounds.max.x;
    in.rbmax[1] = scene.bounds.max.z + agent.height + 1.0f;
    in.rbmax[2] = -scene.bounds.min.y;
    in.minWalkableY = agent.minWalkableZ;

    float ch = agent.cellHeight;
    // Span heights are 13-bit voxel counts (RC_SPAN_MAX_HEIGHT); coarsen rather than clip.
    const float yRange = in.rbmax[1] - in.rbmin[1];
    if (yRange / ch > float(RC_SPAN_MAX_HEIGHT - 16)) {
        ch = yRange / float(RC_SPAN_MAX_HEIGHT - 16);
        logWarn("navmesh: the world is {:.0f} m tall; voxel height raised from {} m to {:.3f} m",
                yRange, agent.cellHeight, ch);
    }

    rcConfig& cfg = in.base;
    cfg.cs = agent.cellSize;
    cfg.ch = ch;
    cfg.walkableSlopeAngle = agent.slopeDeg;
    cfg.walkableHeight = int(std::ceil(agent.height / ch - 1e-4f));
    // The small epsilon keeps 0.5 / 0.1 from flooring to 4.
    cfg.walkableClimb = int(std::floor(agent.climb / ch + 1e-4f));
    cfg.walkableRadius = int(std::ceil(agent.radius / cfg.cs - 1e-4f));
    cfg.maxEdgeLen = int(12.0f / cfg.cs);
    cfg.maxSimplificationError = 1.3f;
    cfg.minRegionArea = 8 * 8;     // cells: islands under ~6 m² are dropped (RecastDemo default)
    cfg.mergeRegionArea = 20 * 20; // cells
    cfg.maxVertsPerPoly = DT_VERTS_PER_POLYGON;
    cfg.detailSampleDist = 6.0f * cfg.cs;
    cfg.detailSampleMaxError = 1.0f * cfg.ch;
    cfg.borderSize = cfg.walkableRadius + 3;

    // Tile grid; grow tiles until the tile count leaves >= 10 polygon bits in a 32-bit reference
    // (22 bits for tile + polygon, Detour keeps >= 10 salt bits).
    int tileCells = agent.tileCells;
    const float extentX = in.rbmax[0] - in.rbmin[0];
    const float extentZ = in.rbmax[2] - in.rbmin[2];
    for (;;) {
        in.tileWorld = float(tileCells) * cfg.cs;
        in.tilesX = std::max(1, int(std::ceil(extentX / in.tileWorld)));
        in.tilesZ = std::max(1, int(std::ceil(extentZ / in.tileWorld)));
        if (ceilLog2(uint32_t(in.tilesX * in.tilesZ)) <= 12 || tileCells >= 4096) break;
        tileCells *= 2;
    }
    const int tileBits = ceilLog2(uint32_t(in.tilesX * in.tilesZ));
    if (22 - tileBits < 8)
        fail("navmesh: the world ({:.0f} x {:.0f} m) needs {} tiles, too many for 32-bit polygon "
             "references; use a larger cell size",
             extentX, extentZ, in.tilesX * in.tilesZ);
    cfg.tileSize = tileCells;
    cfg.width = tileCells + 2 * cfg.borderSize;
    cfg.height = tileCells + 2 * cfg.borderSize;
    return tileBits;
}

// Vertices to Recast space; triangles classified once by slope.
void classifyTriangles(const FlatScene& scene, float slopeDeg, BuildInput& in) {
    const size_t triangleCount = scene.indices.size() / 3;
    // |n.z| is used so that a surface modelled with the other winding (single-sided ground seen
    // from below) still counts.
    in.verts.resize(scene.positions.size() * 3);
    for (size_t i = 0; i < scene.positions.size(); ++i)
        toRecast(scene.positions[i], &in.verts[i * 3]);
    in.tris.resize(triangleCount * 3);
    in.areas.resize(triangleCount);
    const float cosSlope = std::cos(glm::radians(slopeDeg));
    for (size_t t = 0; t < triangleCount; ++t) {
        for (int k = 0; k < 3; ++k) {
            uint32_t idx = scene.indices[t * 3 + k];
            if (idx >= scene.positions.size())
                fail("navmesh: triangle {} refers to vertex {} of {}", t, idx,
                     scene.positions.size());
            in.tris[t * 3 + k] = int(idx);
        }
        const vec3& a = scene.positions[scene.indices[t * 3]];
        const vec3& b = scene.positions[scene.indices[t * 3 + 1]];
        const vec3& c = scene.positions[scene.indices[t * 3 + 2]];
        vec3 n = glm::cross(b - a, c - a);
        float len = glm::length(n);
        in.areas[t] =
            (len > 0.0f && std::abs(n.z) / len >= cosSlope) ? RC_WALKABLE_AREA : RC_NULL_AREA;
    }
}

// Bins triangles into the tiles their XY bounds (grown by the border) overlap.
void binTriangles(BuildInput& in) {
    const size_t triangleCount = in.areas.size();
    in.tileTriangles.resize(size_t(in.tilesX) * in.tilesZ);
    const float border = float(in.base.borderSize) * in.base.cs;
    for (size_t t = 0; t < triangleCount; ++t) {
        float mnx = 1e30f, mxx = -1e30f, mnz = 1e30f, mxz = -1e30f;
        for (int k = 0; k < 3; ++k) {
            const float* v = &in.verts[size_t(in.tris[t * 3 + k]) * 3];
            mnx = std::min(mnx, v[0]);
            mxx = std::max(mxx, v[0]);
            mnz = std::min(mnz, v[2]);
            mxz = std::max(mxz, v[2]);
        }
        auto tileRange = [&](float lo, float hi, float origin, int count, int* t0, int* t1) {
            *t0 = std::clamp(int(std::floor((lo - border - origin) / in.tileWorld)), 0, count - 1);
            *t1 = std::clamp(int(std::floor((hi + border - origin) / in.tileWorld)), 0, count - 1);
        };
        int x0, x1, z0, z1;
        tileRange(mnx, mxx, in.rbmin[0], in.tilesX, &x0, &x1);
        tileRange(mnz, mxz, in.rbmin[2], in.tilesZ, &z0, &z1);
        for (int z = z0; z <= z1; ++z)
            for (int x = x0; x <= x1; ++x)
                in.tileTriangles[size_t(z) * in.tilesX + x].push_back(int(t));
    }
}

// Each tile has its own context and heightfields, so tiles build independently. Throws the first
// tile's error (freeing every tile's data).
std::vector<TileResult> buildTiles(const BuildInput& in) {
    std::vector<TileResult> results(size_t(in.tilesX) * in.tilesZ);
    tbb::parallel_for(0, int(results.size()), [&](int i) {
        results[size_t(i)] = buildTile(in, i % in.tilesX, i / in.tilesX);
    });
    auto freeResults = [&] {
        for (TileResult& r : results)
            if (r.data) dtFree(r.data);
    };
    for (const TileResult& r : results) {
        if (!r.error.empty()) {
            std::string message = r.error;
            freeResults();
            throw Error(message);
        }
    }

    return results;
}

// The Detour navmesh over the built tiles (which it then owns). Counts the tiles added.
dtNavMesh* assembleNavMesh(std::vector<TileResult>& results, const BuildInput& in, int tileBits,
                           int* tiles) {
    auto freeResults = [&] {
        for (TileResult& r : results)
            if (r.data) dtFree(r.data);
    };
    dtNavMesh* nav = dtAllocNavMesh();
    if (!nav) {
        freeResults();
        fail("navmesh: dtAllocNavMesh: out of memory");
    }
    auto failWith = [&](const std::string& message) {
        dtFreeNavMesh(nav);
        freeResults();
        throw Error(message);
    };
    const int polyBits = 22 - tileBits;
    dtNavMeshParams navParams{};
    rcVcopy(navParams.orig, in.rbmin);
    navParams.tileWidth = in.tileWorld;
    navParams.tileHeight = in.tileWorld;
    navParams.maxTiles = 1 << tileBits;
    navParams.maxPolys = 1 << polyBits;
    if (dtStatusFailed(nav->init(&navParams)))
        failWith(fmt::format("navmesh: dtNavMesh::init failed ({} tiles, {} polygons per tile)",
                             navParams.maxTiles, navParams.maxPolys));
    for (size_t i = 0; i < results.size(); ++i) {
        TileResult& r = results[i];
        if (!r.data) continue;
        const dtMeshHeader* header = reinterpret_cast<const dtMeshHeader*>(r.data);
        if (header->polyCount > navParams.maxPolys)
            failWith(fmt::format(
                "navmesh: tile ({}, {}) has {} polygons, more than the {} that 32-bit polygon "
                "references allow with {} tiles; lower NavAgent::tileCells",
                i % in.tilesX, i / in.tilesX, header->polyCount, navParams.maxPolys,
                in.tilesX * in.tilesZ));
        // From here the navmesh owns the data (DT_TILE_FREE_DATA), also on failure below.
        unsigned char* data = r.data;
        r.data = nullptr;
        if (dtStatusFailed(nav->addTile(data, r.size, DT_TILE_FREE_DATA, 0, nullptr))) {
            dtFree(data);
            failWith(fmt::format("navmesh: dtNavMesh::addTile failed for tile ({}, {})",
                                 i % in.tilesX, i / in.tilesX));
        }
        ++*tiles;
    }
    return nav;
}

// The polygons, remembering where each tile's polygons start in the flat list.
void gatherPolygons(const dtNavMesh& nav, std::vector<NavPolygon>& polygons,
                    std::vector<dtPolyRef>& refs, std::vector<int>& tileStart) {
    tileStart.assign(size_t(nav.getMaxTiles()), -1);
    for (int ti = 0; ti < nav.getMaxTiles(); ++ti) {
        const dtMeshTile* tile = nav.getTile(ti);
        if (!tile || !tile->header) continue;
        tileStart[size_t(ti)] = int(polygons.size());
        const dtPolyRef base = nav.getPolyRefBase(tile);
        for (int pi = 0; pi < tile->header->polyCount; ++pi) {
            const dtPoly& poly = tile->polys[pi];
            NavPolygon out;
            if (poly.getType() == DT_POLYTYPE_GROUND) {
                for (int k = 0; k < poly.vertCount; ++k)
                    out.vertices.push_back(fromRecast(&tile->verts[size_t(poly.verts[k]) * 3]));
                out.area = polygonAreaXY(out.vertices);
            }
            polygons.push_back(std::move(out));
            refs.push_back(base | dtPolyRef(pi));
        }
    }
}

// Connected components over polygon links (internal and across tiles), by union-find, numbered
// by decreasing area into each polygon's `component`. Returns the number of components.
int labelComponents(const dtNavMesh& nav, const std::vector<dtPolyRef>& refs,
                    const std::vector<int>& tileStart, std::vector<NavPolygon>& polygons) {
    const size_t count = polygons.size();
    std::vector<int> parent(count);
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int i) {
        while (parent[size_t(i)] != i) {
            parent[size_t(i)] = parent[size_t(parent[size_t(i)])];
            i = parent[size_t(i)];
        }
        return i;
    };
    auto indexOf = [&](dtPolyRef ref) {
        unsigned int salt, it, ip;
        nav.decodePolyId(ref, salt, it, ip);
        return tileStart[it] + int(ip);
    };
    for (size_t i = 0; i < count; ++i) {
        const dtMeshTile* tile = nullptr;
        const dtPoly* poly = nullptr;
        nav.getTileAndPolyByRefUnsafe(refs[i], &tile, &poly);
        for (unsigned int l = poly->firstLink; l != DT_NULL_LINK; l = tile->links[l].next) {
            const dtPolyRef other = tile->links[l].ref;
            if (!other) continue;
            int a = find(int(i)), b = find(indexOf(other));
            if (a != b) parent[size_t(std::max(a, b))] = std::min(a, b);
        }
    }
    std::vector<int> rootComponent(count, -1);
    std::vector<double> componentArea;
    std::vector<int> rawComponent(count);
    for (size_t i = 0; i < count; ++i) {
        int r = find(int(i));
        if (rootComponent[size_t(r)] < 0) {
            rootComponent[size_t(r)] = int(componentArea.size());
            componentArea.push_back(0.0);
        }
        rawComponent[i] = rootComponent[size_t(r)];
        componentArea[size_t(rawComponent[i])] += polygons[i].area;
    }
    // Number components by decreasing area (ties by first polygon, so the order is stable).
    std::vector<int> order(componentArea.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
        return componentArea[size_t(a)] > componentArea[size_t(b)];
    });
    std::vector<int> rank(order.size());
    for (size_t r = 0; r < order.size(); ++r) rank[size_t(order[r])] = int(r);

    for (size_t i = 0; i < count; ++i) polygons[i].component = rank[size_t(rawComponent[i])];
    return int(componentArea.size());
}

} // namespace

struct NavMesh::Impl {
    dtNavMesh* nav = nullptr;
    dtNavMeshQuery* query = nullptr;
    std::vector<NavPolygon> polygons;
    std::vector<dtPolyRef> refs; // per polygon
    std::vector<int> tileStart;  // per Detour tile index: its first polygon in `polygons`
    std::vector<NavRegion> regions;
    float climb = 0.5f; // the agent's, for the default rule's levels
    float walkable = 0.0f;
    float reachable = 0.0f;
    int components = 0;
    int tiles = 0;
    double seconds = 0.0;

    ~Impl() {
        if (query) dtFreeNavMeshQuery(query);
        if (nav) dtFreeNavMesh(nav);
    }
};

NavMesh::NavMesh() : impl_(std::make_unique<Impl>()) {}
NavMesh::~NavMesh() = default;
NavMesh::NavMesh(NavMesh&&) noexcept = default;
NavMesh& NavMesh::operator=(NavMesh&&) noexcept = default;

const std::vector<NavPolygon>& NavMesh::polygons() const {
    return impl_->polygons;
}
float NavMesh::walkableArea() const {
    return impl_->walkable;
}
float NavMesh::reachableArea() const {
    return impl_->reachable;
}
int NavMesh::componentCount() const {
    return impl_->components;
}
const std::vector<NavRegion>& NavMesh::regions() const {
    return impl_->regions;
}
int NavMesh::tileCount() const {
    return impl_->tiles;
}
double NavMesh::buildSeconds() const {
    return impl_->seconds;
}

NavMesh NavMesh::build(const World& world, const NavAgent& agent, const ReachRule& rule) {
    return build(world, flatten(world), agent, rule);
}

NavMesh NavMesh::build(const World& world, const FlatScene& flat, const NavAgent& agent,
                       const ReachRule& rule) {
    NavAgent a = agent;
    // A centimetre above the sea: the sea surface itself and anything under it is water.
    if (world.hasSea) a.minWalkableZ = std::max(a.minWalkableZ, world.seaLevel + 0.01f);
    ReachRule r = rule;
    if (r.seeds.empty() && r.useWorldSpawns)
        for (const SpawnPoint& sp : world.spawns)
            r.seeds.push_back({sp.position, fmt::format("spawn node '{}'", sp.name)});
    return build(flat, a, r);
}

void navmeshFootprint(const Aabb& bounds, const NavAgent& agent, vec2 lo, vec2 hi, vec2* outLo,
                      vec2* outHi) {
    checkAgent(agent);
    FlatScene box;
    box.bounds = bounds;
    BuildInput in;
    configureBuild(box, agent, in);
    // Recast x is world x; Recast z is -world y (docs/navmesh.md, "Axes").
    auto tiles = [&](float a, float b, float origin, int count, int* t0, int* t1) {
        *t0 = std::clamp(int(std::floor((a - origin) / in.tileWorld)), 0, count - 1);
        *t1 = std::clamp(int(std::floor((b - origin) / in.tileWorld)), 0, count - 1);
    };
    int x0, x1, z0, z1;
    tiles(lo.x, hi.x, in.rbmin[0], in.tilesX, &x0, &x1);
    tiles(-hi.y, -lo.y, in.rbmin[2], in.tilesZ, &z0, &z1);
    // One voxel more than the border: the binning's rounding.
    const float border = float(in.base.borderSize + 1) * in.base.cs;
    *outLo = vec2(in.rbmin[0] + float(x0) * in.tileWorld - border,
                  -(in.rbmin[2] + float(z1 + 1) * in.tileWorld) - border);
    *outHi = vec2(in.rbmin[0] + float(x1 + 1) * in.tileWorld + border,
                  -(in.rbmin[2] + float(z0) * in.tileWorld) + border);
}

NavMesh NavMesh::build(const FlatScene& scene, const NavAgent& agent, const ReachRule& rule) {
    const auto start = std::chrono::steady_clock::now();
    checkAgent(agent);
    NavMesh mesh;
    if (scene.indices.size() / 3 == 0 || !scene.bounds.valid()) {
        mesh.chooseRegions(rule); // no regions: a seed is an error
        return mesh;
    }

    BuildInput in;
    const int tileBits = configureBuild(scene, agent, in);
    classifyTriangles(scene, agent.slopeDeg, in);
    binTriangles(in);
    std::unique_ptr<RayScene> rays;
    if (agent.solidInteriors) {
        rays = std::make_unique<RayScene>(scene);
        in.rays = rays.get();
    }
    std::vector<TileResult> results = buildTiles(in);

    Impl& impl = *mesh.impl_;
    impl.nav = assembleNavMesh(results, in, tileBits, &impl.tiles);
    std::vector<int> tileStart;
    std::vector<dtPolyRef> refs;
    gatherPolygons(*impl.nav, impl.polygons, refs, tileStart);
    const size_t count = impl.polygons.size();
    impl.components = labelComponents(*impl.nav, refs, tileStart, impl.polygons);
    impl.refs = std::move(refs);
    impl.tileStart = std::move(tileStart);
    impl.climb = float(in.base.walkableClimb) * in.base.ch;

    impl.query = dtAllocNavMeshQuery();
    if (!impl.query || dtStatusFailed(impl.query->init(impl.nav, 256)))
        fail("navmesh: dtNavMeshQuery::init failed");

    mesh.chooseRegions(rule);
    impl.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    logDebug("navmesh: {} tiles of {:.1f} m, {} polygons, {} components, {:.0f} m² walkable, "
             "{:.0f} m² reachable, {:.2f} s",
             impl.tiles, in.tileWorld, count, impl.components, impl.walkable, impl.reachable,
             impl.seconds);
    return mesh;
}

void NavMesh::chooseRegions(const ReachRule& rule) {
    Impl& impl = *impl_;
    std::vector<NavRegion>& regions = impl.regions;
    regions.assign(size_t(impl.components), NavRegion{});
    std::vector<bool> seen(regions.size(), false);
    double walkable = 0.0;
    for (const NavPolygon& p : impl.polygons) {
        NavRegion& r = regions[size_t(p.component)];
        r.area += p.area;
        ++r.polygons;
        walkable += p.area;
        for (const vec3& v : p.vertices) {
            if (!seen[size_t(p.component)]) r.minZ = r.maxZ = v.z;
            seen[size_t(p.component)] = true;
            r.minZ = std::min(r.minZ, v.z);
            r.maxZ = std::max(r.maxZ, v.z);
        }
    }
    const float largest = regions.empty() ? 0.0f : regions[0].area; // numbered by area
    for (NavRegion& r : regions) r.large = r.area > 0.0f && r.area >= rule.largeFraction * largest;

    if (!rule.seeds.empty()) {
        // The user says where people walk: exactly the regions that hold a seed.
        std::vector<std::string> seededBy(regions.size());
        for (const WalkSeed& seed : rule.seeds) {
            const int c = regionNear(seed.point, rule.seedSearchXY, rule.seedSearchZ);
            if (c < 0)
                fail("{} ({:.2f}, {:.2f}, {:.2f}): no walkable ground within {} m horizontally and "
                     "{} m vertically",
                     seed.name, seed.point.x, seed.point.y, seed.point.z, rule.seedSearchXY,
                     rule.seedSearchZ);
            std::string& by = seededBy[size_t(c)];
            by += by.empty() ? "seed: " + seed.name : ", " + seed.name;
        }
        for (size_t c = 0; c < regions.size(); ++c) {
            regions[c].kept = !seededBy[c].empty();
            regions[c].why = regions[c].kept ? seededBy[c] : "no seed";
        }
    } else {
        // The default: the large regions that touch the lowest large level. The lowest large
        // region is the large one whose lowest point is lowest; a large region touches its level
        // when its own lowest point is no more than one climb above that region's highest point
        // (their height bands overlap). Roofs are walkable but lie above the streets' band; the
        // single largest region is not the answer when a scene's roof is larger than its floor.
        int lowest = -1;
        for (size_t c = 0; c < regions.size(); ++c)
            if (regions[c].large && (lowest < 0 || regions[c].minZ < regions[size_t(lowest)].minZ))
                lowest = int(c);
        for (NavRegion& r : regions) {
            if (!r.large) {
                r.why = "small";
                continue;
            }
            const NavRegion& low = regions[size_t(lowest)];
            r.kept = r.minZ <= low.maxZ + impl.climb;
            r.why = r.kept ? "large, at the lowest large level" : "large, above the lowest level";
        }
    }

    double reachable = 0.0;
    for (size_t i = 0; i < impl.polygons.size(); ++i) {
        NavPolygon& p = impl.polygons[i];
        p.reachable = regions[size_t(p.component)].kept;
        impl.nav->setPolyFlags(impl.refs[i], p.reachable ? kFlagReachable : kFlagUnreachable);
        if (p.reachable) reachable += p.area;
    }
    impl.walkable = float(walkable);
    impl.reachable = float(reachable);
}

namespace {

// The nearest point over the polygons whose bounds touch the search box, keeping only points
// inside the box. (findNearestPoly would return the nearest point of any polygon whose bounds
// overlap the box, which for a large polygon can lie far outside it.) All state is local and
// closestPointOnPoly is const, so concurrent queries on one dtNavMeshQuery are safe.
class NearestInBox : public dtPolyQuery {
  public:
    NearestInBox(const dtNavMeshQuery& query, const float* center, const float* half)
        : query_(query), center_(center), half_(half) {}

    void process(const dtMeshTile*, dtPoly**, dtPolyRef* refs, int count) override {
        for (int i = 0; i < count; ++i) {
            float closest[3];
            bool over = false;
            if (dtStatusFailed(query_.closestPointOnPoly(refs[i], center_, closest, &over)))
                continue;
            float d[3] = {closest[0] - center_[0], closest[1] - center_[1],
                          closest[2] - center_[2]};
            if (std::abs(d[0]) > half_[0] || std::abs(d[1]) > half_[1] || std::abs(d[2]) > half_[2])
                continue;
            const float dist = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            if (!found || dist < bestDist) {
                found = true;
                bestDist = dist;
                bestRef = refs[i];
                rcVcopy(best, closest);
            }
        }
    }

    bool found = false;
    float bestDist = 0.0f;
    float best[3] = {};
    dtPolyRef bestRef = 0;

  private:
    const dtNavMeshQuery& query_;
    const float* center_;
    const float* half_;
};

} // namespace

bool NavMesh::nearestPoint(vec3 p, float searchXY, float searchZ, bool reachableOnly,
                           vec3* nearest) const {
    if (!impl_->query) return false;
    if (!(searchXY >= 0.0f) || !(searchZ >= 0.0f)) return false;
    float center[3], half[3] = {searchXY, searchZ, searchXY};
    toRecast(p, center);
    dtQueryFilter filter;
    filter.setIncludeFlags(reachableOnly ? kFlagReachable : (kFlagReachable | kFlagUnreachable));
    filter.setExcludeFlags(0);
    NearestInBox search(*impl_->query, center, half);
    if (dtStatusFailed(impl_->query->queryPolygons(center, half, &filter, &search)) ||
        !search.found)
        return false;
    if (nearest) *nearest = fromRecast(search.best);
    return true;
}

int NavMesh::regionNear(vec3 p, float searchXY, float searchZ) const {
    if (!impl_->query) return -1;
    if (!(searchXY >= 0.0f) || !(searchZ >= 0.0f)) return -1;
    float center[3], half[3] = {searchXY, searchZ, searchXY};
    toRecast(p, center);
    dtQueryFilter filter;
    filter.setIncludeFlags(kFlagReachable | kFlagUnreachable);
    filter.setExcludeFlags(0);
    NearestInBox search(*impl_->query, center, half);
    if (dtStatusFailed(impl_->query->queryPolygons(center, half, &filter, &search)) ||
        !search.found)
        return -1;
    unsigned int salt, tile, poly;
    impl_->nav->decodePolyId(search.bestRef, salt, tile, poly);
    const int index = impl_->tileStart[tile] + int(poly);
    return impl_->polygons[size_t(index)].component;
}

bool NavMesh::isReachable(vec3 p, float searchXY, float searchZ) const {
    return nearestPoint(p, searchXY, searchZ, true, nullptr);
}

} // namespace meridian::scene
