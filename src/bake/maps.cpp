#include "bake/maps.h"

#include "bake/baker.h"
#include "core/error.h"
#include "probes/lights.h"
#include "probes/merge.h"
#include "scene/heightfield.h"

#include <algorithm>

namespace meridian::bake {

using scene::blurHeightField7x7;
using scene::buildHeightField;
using scene::buildRainOcclusion;
using scene::RayScene;

namespace {

// Grid over the bounds plus 4 texels each side; the texel grows to keep 4096 texels a side.
void mapGrid(const Aabb& bounds, float texelSize, vec2* origin, vec2* size, float* texel) {
    Aabb b = bounds;
    if (!b.valid()) b.extend(vec3(0.0f));
    float t = texelSize;
    const float side = std::max(b.extent().x, b.extent().y) + 8.0f * t;
    if (side / t > 4096.0f) t = side / 4096.0f;
    *origin = vec2(b.min) - vec2(4.0f * t);
    *size = vec2(b.extent()) + vec2(8.0f * t);
    *texel = t;
}

} // namespace

probes::WorldMaps buildWorldMaps(const RayScene& rays, const Aabb& bounds,
                                 const MapSettings& settings) {
    if (!(settings.worldAoTexel >= 0.05f && settings.worldAoTexel <= 64.0f))
        fail("bake: world-AO texel {} m is outside 0.05..64", settings.worldAoTexel);
    if (!(settings.rainTexel >= 0.05f && settings.rainTexel <= 64.0f))
        fail("bake: rain-map texel {} m is outside 0.05..64", settings.rainTexel);
    probes::WorldMaps maps;
    vec2 origin, size;
    float texel;
    mapGrid(bounds, settings.worldAoTexel, &origin, &size, &texel);
    maps.aoTop = buildHeightField(rays, origin, size, texel);
    maps.aoBlurred = blurHeightField7x7(maps.aoTop);
    mapGrid(bounds, settings.rainTexel, &origin, &size, &texel);
    maps.rain = buildRainOcclusion(rays, origin, size, texel);
    return maps;
}

float largestMapTexel(const Aabb& bounds, const MapSettings& settings) {
    vec2 origin, size;
    float ao, rain;
    mapGrid(bounds, settings.worldAoTexel, &origin, &size, &ao);
    mapGrid(bounds, settings.rainTexel, &origin, &size, &rain);
    return std::max(ao, rain);
}

probes::WorldMaps buildShardMaps(const RayScene& rays, const Aabb& bounds,
                                 const probes::SectorGrid& grid, float sectorSize,
                                 const std::vector<uint32_t>& owner, uint32_t index,
                                 const MapSettings& settings) {
    HeightField frame; // the texel lattice of a map (origin, texel) for mapTexelSector
    auto mine = [&](int x, int y) {
        return owner[probes::mapTexelSector(frame, x, y, grid, sectorSize)] == index;
    };
    // Texels within the blur's radius (3) of one of the shard's: the 7x7 window's corners and
    // centre when a sector is at least 7 texels wide (the window then meets at most 2 x 2
    // sectors), else every texel of it.
    auto near = [&](int x, int y) {
        if (sectorSize >= 7.0f * frame.texelSize)
            return mine(x, y) || mine(x - 3, y - 3) || mine(x + 3, y - 3) || mine(x - 3, y + 3) ||
                   mine(x + 3, y + 3);
        for (int dy = -3; dy <= 3; ++dy)
            for (int dx = -3; dx <= 3; ++dx)
                if (mine(x + dx, y + dy)) return true;
        return false;
    };
    probes::WorldMaps maps;
    vec2 origin, size;
    float texel;
    mapGrid(bounds, settings.worldAoTexel, &origin, &size, &texel);
    frame.origin = origin;
    frame.texelSize = texel;
    maps.aoTop = buildHeightField(rays, origin, size, texel, near);
    maps.aoBlurred = blurHeightField7x7(maps.aoTop);
    for (uint32_t y = 0; y < maps.aoTop.height; ++y)
        for (uint32_t x = 0; x < maps.aoTop.width; ++x)
            if (!mine(int(x), int(y))) {
                const size_t k = size_t(y) * maps.aoTop.width + x;
                maps.aoTop.heights[k] = maps.aoTop.minZ;
                maps.aoBlurred.heights[k] = maps.aoBlurred.minZ;
            }
    mapGrid(bounds, settings.rainTexel, &origin, &size, &texel);
    frame.origin = origin;
    frame.texelSize = texel;
    maps.rain = buildRainOcclusion(rays, origin, size, texel, mine);
    return maps;
}

std::vector<probes::BakedLight> bakedLights(const BakeScene& scene,
                                            const probes::BakeSettings& settings) {
    const GeoLocation location = scene.world ? scene.world->location : GeoLocation{};
    std::vector<probes::BakedLight> lights = probes::lightsFor(location, settings.times);
    for (size_t t = 0; t < lights.size(); ++t) {
        const vec3 used = bakeLightDirection(scene, settings.times[t]);
        if (glm::length(used - lights[t].direction) > 1e-4f) {
            lights[t].direction = used;
            lights[t].kind = probes::LightKind::Other;
            lights[t].intensityScale = 1.0f;
            lights[t].sunWeight = 1.0f;
        }
    }
    return lights;
}

std::function<vec3(double)> lightDirections(std::vector<probes::BakedLight> lights,
                                            std::vector<float> times, const GeoLocation& location) {
    return [lights = std::move(lights), times = std::move(times), location](double hour) {
        return probes::lightAtHour(lights, times, location, hour).direction;
    };
}

} // namespace meridian::bake
