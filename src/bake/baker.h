// The probe baker (docs/baker.md): placement -> one cube capture per probe -> per baked time a
// shadow map per sector, relight, projection into the 4 basis directions -> pack -> Bake.
// Everything runs on the CPU (Embree + oneTBB); the result does not depend on the thread count.
#pragma once

#include "bake/cube.h"
#include "probes/bakefile.h"
#include "scene/navmesh.h"
#include "scene/raytrace.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

namespace meridian::bake {

// The bake as data (layout, settings, records, the file) is the probes module's; the baker fills
// it. These names are used unqualified throughout src/bake/.
using probes::Bake;
using probes::BakeSettings;
using probes::columnPosition;
using probes::decodeProbe;
using probes::encodeProbe;
using probes::Placement;
using probes::ProbeInfo;
using probes::ProbeIrradiance;
using probes::ProbeState;
using probes::Sector;
using probes::SectorGrid;
using probes::sectorTexelOffset;
using probes::sectorTextureBytes;
using probes::validateSettings;

} // namespace meridian::bake

namespace meridian::bake {

namespace detail {
class ShadingDevice;
}

// Direction towards the main light at an hour (unit, world axes). The bake normalizes the light
// (irradiance 1 on a surface facing it), so only the direction matters. The `meridian bake`
// command passes core/sun.h mainLight(location, hour).direction.
using LightDirectionFn = std::function<vec3(double hour)>;

// What the baker reads: the world (materials), its flattened triangles and their ray scene, and
// for navmesh placement the navmesh.
struct BakeScene {
    const World* world = nullptr;
    const FlatScene* flat = nullptr;
    const scene::RayScene* rays = nullptr;
    const scene::NavMesh* navmesh = nullptr; // required for Placement::Navmesh
    LightDirectionFn lightDirection;
};

// An XY rectangle [x0, x1] x [y0, y1] in metres.
struct Region {
    vec2 min{0.0f};
    vec2 max{0.0f};
};

// `meridian bake`'s default height layers per column (docs/baker.md, "Height layers": chosen by
// measurement on the courtyard and the town). Library callers' settings default to 1 layer.
inline constexpr uint32_t kDefaultLayers = 2;

// Default number of light bounces (docs/baker.md, "Bounces": chosen by measurement).
inline constexpr uint32_t kDefaultBounces = 6;
inline constexpr uint32_t kMaxBounces = 16;

// The basis `meridian bake` stores by default (INFO basis: 0 seed, 1 SH L1; docs/probe-basis.md,
// "Which basis": chosen by measurement).
inline constexpr uint32_t kDefaultBasis = 1;

// One shard of a bake split over N processes or machines (docs/baker.md, "Shards"): shard
// `index` of `count`, 0-based.
struct ShardSpec {
    uint32_t index = 0;
    uint32_t count = 1;
};

// A shard's part of the world (docs/baker.md, "A shard's own world"), planned on the whole
// world's triangles before any ray scene or navmesh exists.
struct ShardPlan {
    std::vector<uint32_t> owner; // the shard of every sector [j * sectorsX + i]
    Region sectors;              // XY box of this shard's sectors
    Region columns;              // the columns it places: its sectors and 2 columns round them
    Region world;                // the geometry it needs (rays, shadow maps, maps, navmesh tiles)
    bool cropped = false;        // `world` leaves out part of the world
};

// `whole` needs only the world (location), its flattened triangles (all of them) and the light
// direction.
ShardPlan planShard(const BakeScene& whole, const BakeSettings& settings, uint32_t bounces,
                    const ShardSpec& shard);

struct BakeRunOptions {
    int threads = 0; // 0 = all cores (oneTBB default)
    // Surfaces on a light path from the main light (or the sky) to the probe; 1 is the single
    // bounce of the seed (its bytes unchanged). Held here until the bake file records it.
    uint32_t bounces = kDefaultBounces;
    bool quiet = false;     // no progress output
    bool keepFloat = false; // BakeResult::irradiance: the unquantized values of every probe
    // bakeWorld only: BakeResult::oneBounce, the bake that `bounces = 1` would give, from the same
    // run: surface 1 of the sun-driven light and the sky sets' direct and one-surface parts are
    // terms of the N-bounce sums (the capture and its continuation rays are the same), so it costs
    // a second packing, no rays (docs/baker.md, "The one-bounce bake of the same run").
    bool keepOneBounce = false;
    // bakeWorld only: place probes only in columns whose centre lies in this region (the grid
    // still spans the whole world). For tests and previews.
    std::optional<Region> onlyRegion;
    // bakeWorld only: bake the sectors of this shard alone (a partial bake, Bake::shard set);
    // `meridian merge` of all N parts gives the bytes of the full bake.
    std::optional<ShardSpec> shard;
    // Where the per-time relight and projection run: null for the CPU, else another device
    // (tools/bake_gpu.h: Vulkan compute). Either gives the same bytes (docs/baker.md, "GPU bake").
    detail::ShadingDevice* device = nullptr;
    // With `shard`: the shard of every sector (ShardPlan::owner), planned on the whole world when
    // the scene is the shard's cropped world; empty: planned here on scene.flat.
    std::vector<uint32_t> shardOwner;
    // bakeProbeAt only: project onto these 4 functionals instead of the settings' basis (the
    // basis comparison of bench_bake --only basis, docs/probe-basis.md).
    std::optional<Projection> projection;
};

// Seconds (wall clock) and work per stage; `toJson` gives the --stats file.
struct BakeStats {
    uint64_t gridProbes = 0;    // columns with a surface: probes of --placement grid
    uint64_t navmeshProbes = 0; // of those, over the reachable navmesh (= grid for grid placement)
    uint64_t probes = 0;        // placed probes (navmesh or grid, as chosen)
    uint64_t collided = 0;      // placed probes found inside geometry
    uint64_t replaced = 0;      // collided probes given a neighbour's data
    uint64_t unresolved = 0;    // collided probes with no neighbour within 2 columns (left Empty)
    uint64_t layerProbes = 0;   // probes of height layers 1.. written (--layers K > 1)
    uint64_t layerCollided = 0; // height-layer probes found inside geometry (left out)
    uint64_t sectors = 0;
    uint64_t bytes = 0; // size of the bake file
    uint64_t raysPlacement = 0, raysCapture = 0, raysShadow = 0;
    uint64_t shadowMaps = 0;
    // Texels of all sector shadow maps (sum), and the most map bytes one batch held at once (its
    // sectors' maps of every time, 4 bytes a texel): the term that grows with the capture distance.
    uint64_t shadowMapTexels = 0, shadowMapPeakBytes = 0;
    double placement = 0, capture = 0, shadows = 0, relight = 0, projection = 0, pack = 0,
           write = 0, total = 0;
    int threads = 0;
    // A shard (shardCount > 0): its sectors and baked probes, the other shards' probes captured
    // only to choose replacements (halo), and replaced probes whose source another shard bakes.
    uint32_t shardIndex = 0, shardCount = 0;
    uint64_t shardSectors = 0, shardProbes = 0, haloProbes = 0, crossLinks = 0;
    uint64_t worldTriangles = 0; // triangles of the world the bake ray-traced (a shard's own)

    nlohmann::json toJson() const;
};

// The float result of one probe column (keepFloat): per time, 4 basis RGB irradiances.
struct ProbeFloat {
    ivec2 column{0};
    vec3 position{0.0f};
    ProbeState state = ProbeState::Empty;
    std::vector<ProbeIrradiance> times;
    ProbeIrradiance sky; // irradiance from a sky of unit radiance / pi (one set, any hour)
};

struct BakeResult {
    Bake bake;
    BakeStats stats;
    std::vector<ProbeFloat> irradiance; // keepFloat only; placed probes in (gy, gx) order
    std::optional<Bake> oneBounce;      // keepOneBounce only; settings.bounces = 1
};

// Bakes the whole world. `world` and `location` fill the bake's identity. Throws Error on bad
// settings or a missing navmesh.
BakeResult bakeWorld(const BakeScene& scene, const BakeSettings& settings,
                     const BakeRunOptions& run = {});

// Rebakes the probes whose column centre lies in `region` with the settings stored in `bake`
// (the world may have changed there); every other probe keeps its bytes, and sectors that hold no
// probe of the region are left untouched. The bake's world identity is replaced by the scene's.
BakeStats updateBake(Bake& bake, const BakeScene& scene, const Region& region,
                     const BakeRunOptions& run = {});

// One probe baked at a given position exactly as bakeWorld bakes each probe (capture, one shadow
// map per time over its own hit points, relight, projection, bounces, sky), without placement,
// collision or packing (state Empty when the probe is inside geometry). For tests and benchmarks
// that compare chosen points with the reference.
ProbeFloat bakeProbeAt(const BakeScene& scene, const BakeSettings& settings, vec3 position,
                       const BakeRunOptions& run = {});

// The light direction the bake uses for an hour (normalized; straight up if the function gives a
// zero vector).
vec3 bakeLightDirection(const BakeScene& scene, double hour);

} // namespace meridian::bake
