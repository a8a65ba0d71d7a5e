// `meridian inspect`: what a world holds (triangles, materials, lights, bounds) and where an agent
// can walk in it (navmesh walkable, reachable and unreachable area), printed, optionally written as
// JSON, and optionally drawn from above: the height field hill-shaded in grey, the sea in blue,
// the navmesh's regions in shades of green where kept (reachable) and of red where not.
#include "app/cli_checks.h"
#include "app/command.h"
#include "app/walk_seeds.h"
#include "core/error.h"
#include "core/file.h"
#include "core/image.h"
#include "core/log.h"
#include "scene/heightfield.h"
#include "scene/navmesh.h"
#include "scene/raytrace.h"
#include "scene/scene.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

namespace meridian::app {

using scene::buildHeightField;
using scene::loadScene;
using scene::NavMesh;
using scene::NavPolygon;
using scene::NavRegion;
using scene::RayScene;
using scene::SceneSpec;

namespace {

struct InspectOptions {
    SceneSpec spec;
    std::string statsPath;
    std::string topdownPath;
    float resolution = 0.0f; // metres per texel; 0 = chosen from the world's size
    std::vector<std::string> walkFrom;
};

// Alpha-blends an sRGB colour over a pixel (in sRGB, which is what a viewer sees).
void blend(uint8_t* px, const uint8_t rgb[3], float alpha) {
    for (int c = 0; c < 3; ++c)
        px[c] = uint8_t(std::lround(px[c] * (1.0f - alpha) + rgb[c] * alpha));
}

// The top-down picture. Image row 0 is the north edge (the height field's row 0 is the south).
Image8 drawTopdown(const World& world, const HeightField& field, const NavMesh& nav) {
    Image8 img = makeImage8(field.width, field.height, {0, 0, 0, 255});
    const int w = int(field.width), h = int(field.height);
    float lo = 1e30f, hi = -1e30f;
    for (float z : field.heights)
        if (z > field.minZ) {
            lo = std::min(lo, z);
            hi = std::max(hi, z);
        }
    const float range = hi > lo ? hi - lo : 1.0f;
    // Hill shading: light from the north-west, 45 degrees up (the cartographic convention).
    const vec3 light = glm::normalize(vec3(-1.0f, 1.0f, std::sqrt(2.0f)));
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            uint8_t* px = img.pixel(uint32_t(x), uint32_t(h - 1 - y));
            const float z = field.at(x, y);
            if (z <= field.minZ) { // nothing below: leave black
                px[0] = px[1] = px[2] = 16;
                continue;
            }
            const float dzdx = (field.at(x + 1, y) - field.at(x - 1, y)) / (2.0f * field.texelSize);
            const float dzdy = (field.at(x, y + 1) - field.at(x, y - 1)) / (2.0f * field.texelSize);
            const vec3 n = glm::normalize(vec3(-dzdx, -dzdy, 1.0f));
            const float shade = 0.35f + 0.65f * std::max(0.0f, glm::dot(n, light));
            if (world.hasSea && z <= world.seaLevel + 0.05f) {
                px[0] = 25;
                px[1] = 80;
                px[2] = uint8_t(std::lround(120 + 90 * shade));
                continue;
            }
            const float grey = (0.25f + 0.65f * (z - lo) / range) * shade;
            px[0] = px[1] = px[2] = uint8_t(std::lround(std::clamp(grey, 0.0f, 1.0f) * 255.0f));
        }
    }

    // The highest polygon over each pixel decides its colour, as seen from above.
    std::vector<float> topZ(size_t(w) * h, -1e30f);
    std::vector<int> state(size_t(w) * h, -1); // the region of the top polygon, -1 none
    auto toPixel = [&](vec3 p) { return (vec2(p) - field.origin) / field.texelSize; };
    for (const NavPolygon& poly : nav.polygons()) {
        const size_t n = poly.vertices.size();
        if (n < 3) continue;
        vec2 mn(1e30f), mx(-1e30f);
        float meanZ = 0.0f;
        std::vector<vec2> v(n);
        for (size_t i = 0; i < n; ++i) {
            v[i] = toPixel(poly.vertices[i]);
            mn = glm::min(mn, v[i]);
            mx = glm::max(mx, v[i]);
            meanZ += poly.vertices[i].z / float(n);
        }
        const int x0 = std::max(0, int(std::floor(mn.x))), x1 = std::min(w - 1, int(mx.x));
        const int y0 = std::max(0, int(std::floor(mn.y))), y1 = std::min(h - 1, int(mx.y));
        for (int y = y0; y <= y1; ++y) {
            for (int x = x0; x <= x1; ++x) {
                // Detour polygons are convex: inside when the centre is on one side of every edge.
                const vec2 c(float(x) + 0.5f, float(y) + 0.5f);
                bool pos = false, neg = false;
                for (size_t i = 0; i < n; ++i) {
                    const vec2 a = v[i], b = v[(i + 1) % n];
                    const float cross = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
                    pos |= cross > 0.0f;
                    neg |= cross < 0.0f;
                }
                if (pos && neg) continue;
                const size_t k = size_t(y) * w + x;
                if (meanZ > topZ[k]) {
                    topZ[k] = meanZ;
                    state[k] = poly.component;
                }
            }
        }
    }
    // Neighbouring regions get different shades (by region number), kept ones green, the others
    // red; every shade stays clearly green or red.
    static const uint8_t kGreens[4][3] = {
        {40, 210, 70}, {110, 230, 40}, {20, 170, 110}, {70, 150, 30}};
    static const uint8_t kReds[4][3] = {
        {235, 45, 45}, {230, 110, 40}, {200, 30, 120}, {160, 40, 40}};
    const std::vector<NavRegion>& regions = nav.regions();
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int s = state[size_t(y) * w + x];
            if (s < 0) continue;
            const bool kept = regions[size_t(s)].kept;
            blend(img.pixel(uint32_t(x), uint32_t(h - 1 - y)), kept ? kGreens[s % 4] : kReds[s % 4],
                  0.5f);
        }
    return img;
}

// CLI11's PositiveNumber prints the whole double range; this says what is wanted.
std::string positiveMetres(const std::string& text) {
    try {
        size_t used = 0;
        const double v = std::stod(text, &used);
        if (used == text.size() && std::isfinite(v) && v > 0.0) return {};
    } catch (const std::exception&) {
    }
    return fmt::format("'{}' is not a positive number of metres", text);
}

int runInspect(const InspectOptions& o) {
    checkOutputFile(o.statsPath, "--stats");
    checkOutputFile(o.topdownPath, "--topdown");
    World world = loadScene(o.spec);
    const FlatScene flat = flatten(world);
    const Aabb bounds = flat.bounds;

    std::unique_ptr<NavMesh> navmesh =
        buildNavmesh(world, bounds, o.spec.scene, parseSeeds(o.walkFrom), false);
    const NavMesh& nav = *navmesh;
    const float walkable = nav.walkableArea();
    const float reachable = nav.reachableArea();

    fmt::print("scene: {}\n", o.spec.scene == "town"
                                  ? fmt::format("town, {} m, seed {}", o.spec.size, o.spec.seed)
                                  : o.spec.scene);
    fmt::print("triangles: {}\nmaterials: {}\ntextures: {}\nlights: {}\n", world.triangleCount(),
               world.materials.size(), world.textures.size(), world.lights.size());
    if (bounds.valid())
        fmt::print("bounds: ({:.2f}, {:.2f}, {:.2f}) to ({:.2f}, {:.2f}, {:.2f}) m\n", bounds.min.x,
                   bounds.min.y, bounds.min.z, bounds.max.x, bounds.max.y, bounds.max.z);
    else
        fmt::print("bounds: empty\n");
    fmt::print("navmesh: {} polygons in {} tiles, {} components, built in {:.2f} s\n",
               nav.polygons().size(), nav.tileCount(), nav.componentCount(), nav.buildSeconds());
    fmt::print("walkable area: {:.1f} m²\nreachable area: {:.1f} m²\nunreachable area: {:.1f} m²\n",
               walkable, reachable, walkable - reachable);
    // The regions, largest first, and which were kept (docs/navmesh.md, "Reachability").
    const std::vector<NavRegion>& regions = nav.regions();
    const size_t shown = std::min<size_t>(regions.size(), 20);
    fmt::print(
        "regions: {} ({} kept)\n", regions.size(),
        std::count_if(regions.begin(), regions.end(), [](const NavRegion& r) { return r.kept; }));
    for (size_t i = 0; i < shown; ++i) {
        const NavRegion& r = regions[i];
        fmt::print("  region {:3}: {:9.1f} m², z {:7.2f} to {:7.2f} m, {:4} polygons, {}: {}\n", i,
                   r.area, r.minZ, r.maxZ, r.polygons, r.kept ? "kept" : "not kept", r.why);
    }
    if (shown < regions.size()) fmt::print("  ... {} smaller regions\n", regions.size() - shown);

    if (!o.statsPath.empty()) {
        nlohmann::ordered_json j;
        j["scene"] = o.spec.scene;
        if (o.spec.scene == "town") {
            j["size"] = o.spec.size;
            j["seed"] = o.spec.seed;
        }
        j["content_hash"] = fmt::format("{:016x}", world.identity.contentHash);
        j["triangles"] = world.triangleCount();
        j["materials"] = world.materials.size();
        j["textures"] = world.textures.size();
        j["lights"] = world.lights.size();
        if (bounds.valid())
            j["bounds"] = {{"min", {bounds.min.x, bounds.min.y, bounds.min.z}},
                           {"max", {bounds.max.x, bounds.max.y, bounds.max.z}}};
        else
            j["bounds"] = nullptr;
        j["has_sea"] = world.hasSea;
        j["sea_level"] = world.seaLevel;
        j["navmesh_polygons"] = nav.polygons().size();
        j["navmesh_tiles"] = nav.tileCount();
        j["navmesh_components"] = nav.componentCount();
        j["navmesh_build_s"] = nav.buildSeconds();
        j["walkable_area_m2"] = walkable;
        j["reachable_area_m2"] = reachable;
        j["unreachable_area_m2"] = walkable - reachable;
        nlohmann::ordered_json list = nlohmann::ordered_json::array();
        for (const NavRegion& r : regions)
            list.push_back({{"area_m2", r.area},
                            {"min_z", r.minZ},
                            {"max_z", r.maxZ},
                            {"polygons", r.polygons},
                            {"large", r.large},
                            {"kept", r.kept},
                            {"why", r.why}});
        j["regions"] = std::move(list);
        writeFileAtomic(o.statsPath, j.dump(2) + "\n");
        fmt::print("stats: {}\n", o.statsPath);
    }

    if (!o.topdownPath.empty()) {
        if (!bounds.valid()) fail("{}: the scene is empty, there is nothing to draw", o.spec.scene);
        const vec2 size = glm::max(vec2(bounds.extent()), vec2(1.0f));
        // About 1024 texels along the longer side unless asked, but never finer than 0.25 m.
        const float res = o.resolution > 0.0f ? o.resolution
                                              : std::max(0.25f, std::max(size.x, size.y) / 1024.0f);
        RayScene rays(flat, &world);
        HeightField field = buildHeightField(rays, vec2(bounds.min), size, res);
        writePng(o.topdownPath, drawTopdown(world, field, nav));
        fmt::print("topdown: {} ({} x {} at {:.3g} m per texel)\n", o.topdownPath, field.width,
                   field.height, res);
    }
    return 0;
}

} // namespace

MERIDIAN_COMMAND(inspect, "Statistics and a top-down picture of a world and its navmesh",
                 [](CLI::App& cmd) {
                     auto o = std::make_shared<InspectOptions>();
                     cmd.add_option("--scene", o->spec.scene,
                                    "'town' or a .gltf/.glb file (default town)");
                     cmd.add_option("--size", o->spec.size, "Town side in metres (default 200)")
                         ->check(positiveMetres);
                     cmd.add_option("--seed", o->spec.seed, "Town seed (default 1)");
                     cmd.add_option("--stats", o->statsPath, "Write the statistics as JSON here");
                     cmd.add_option("--topdown", o->topdownPath,
                                    "Draw the height field and navmesh from above into this PNG");
                     cmd.add_option("--resolution", o->resolution,
                                    "Metres per texel of the top-down picture (default: about "
                                    "1024 texels along the longer side)")
                         ->check(positiveMetres);
                     cmd.add_option("--walk-from", o->walkFrom,
                                    "X,Y,Z where people walk (repeatable): the regions holding "
                                    "these points are kept instead of the default")
                         ->take_all();
                     return [o] { return runInspect(*o); };
                 });

} // namespace meridian::app
