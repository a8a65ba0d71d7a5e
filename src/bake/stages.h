// Internal to the baker: the stages that bakeWorld / updateBake chain together (docs/baker.md).
// Each stage works on a batch of whole sectors, is parallel over independent items (probes, or
// sector x time shadow maps) and sums only in a fixed order, so the result is the same for any
// thread count.
#pragma once

#include "bake/baker.h"
#include "bake/cube.h"

#include <array>
#include <vector>

namespace meridian::bake::detail {

// A probe chosen by placement.
struct PlacedProbe {
    ivec2 column{0}; // grid column (gx, gy)
    vec3 position{0.0f};
};

struct PlacementResult {
    std::vector<PlacedProbe> probes; // sorted by (gy, gx)
    uint64_t gridProbes = 0;
    uint64_t navmeshProbes = 0;
    uint64_t rays = 0;
};

// The columns considered: all columns of the grid, or only those whose centre lies in `region`.
PlacementResult placeProbes(const BakeScene& scene, const BakeSettings& settings,
                            const SectorGrid& grid, const Region* region);

// The grid over a world: origin on a multiple of the spacing at or below the bounds' minimum.
SectorGrid makeSectorGrid(const Aabb& bounds, const BakeSettings& settings);

// What one batch of probes sees: for each probe, its hit texels (compact, in cube texel order).
struct CaptureBatch {
    uint32_t texelsPerProbe = 0;
    std::vector<uint32_t> hitCount;        // per probe
    std::vector<uint32_t> texel;           // [probe * texelsPerProbe + k]: cube texel index
    std::vector<vec3> position;            // hit point
    std::vector<vec3> normal;              // shading normal, turned to face the probe
    std::vector<vec3> albedo;              // linear base colour
    std::vector<float> backfaceSolidAngle; // per probe: steradians of single-sided back faces
    uint64_t rays = 0;

    void resize(size_t probes, uint32_t texelsPerProbe);
};

// Traces the cube of every probe in `probes` into `batch` (resized to them).
void captureProbes(const BakeScene& scene, const BakeSettings& settings, const CubeLayout& cube,
                   const std::vector<PlacedProbe>& probes, CaptureBatch& batch);

// A probe is inside geometry when single-sided back faces cover more than this fraction of the
// sphere around it (docs/baker.md).
constexpr float kCollisionBackfaceFraction = 0.25f;

// One orthographic depth map along the light direction, covering a set of points.
struct ShadowMap {
    vec3 light{0.0f, 0.0f, 1.0f}; // towards the light
    vec3 axisU{1.0f, 0.0f, 0.0f}, axisV{0.0f, 1.0f, 0.0f};
    int64_t x0 = 0, y0 = 0; // lattice index of texel (0, 0): its centre is at
                            // u = (x0 + 0.5) * texel along axisU (likewise v)
    float texel = 0.25f;    // metres per texel
    float top = 0.0f;       // depth origin: depth(p) = top - dot(p, light)
    uint32_t width = 0, height = 0;
    std::vector<float> depth; // first-hit depth per texel; +inf where nothing is hit

    // Fraction of light reaching p (normal n facing the probe's side), 2x2 percentage-closer
    // filtered, with a slope-scaled normal offset (docs/baker.md).
    float visibility(vec3 p, vec3 n, float ndotl) const;
};

// Builds the map for light direction `light` covering `points` (the hit points and probe
// positions of one sector). `worldBounds` gives where rays start. Returns rays traced.
uint64_t buildShadowMap(const RayScene& rays, const Aabb& worldBounds, vec3 light, float texel,
                        const std::vector<vec3>& points, ShadowMap& map);

// Largest shadow map in texels (2048^2, 16 MiB of depth); beyond it the texel doubles until the
// map fits (docs/baker.md).
constexpr uint64_t kMaxShadowMapTexels = uint64_t(2048) * 2048;

// Per probe, per time: the irradiance each hit texel receives from the normalized light
// (max(0, n.l) * visibility + ambient), written to shade[(probe * T + t) * texelsPerProbe + k].
void relightProbes(const BakeSettings& settings, const CaptureBatch& batch,
                   const std::vector<uint32_t>& probeSector,        // index into maps (per probe)
                   const std::vector<std::vector<ShadowMap>>& maps, // [sector][time]
                   const std::vector<vec3>& lights, std::vector<float>& shade);

// Per probe, per time: the 4 basis irradiances E_b = sum_k (albedo_k / pi) * shade_k *
// max(0, b . w_k) * dOmega_k (exact texel solid angles).
void projectProbes(const BakeSettings& settings, const CubeLayout& cube, const CaptureBatch& batch,
                   const std::vector<float>& shade, std::vector<ProbeIrradiance>& out);

// Chooses, for each collided probe, the nearest usable neighbour within 2 columns; returns the
// offset (0, 0) when there is none. `usable(column)` says whether a column holds a baked probe,
// `position(column)` its position.
ivec2 chooseReplacement(ivec2 column, vec3 position, const std::function<bool(ivec2)>& usable,
                        const std::function<vec3(ivec2)>& positionOf);

} // namespace meridian::bake::detail
