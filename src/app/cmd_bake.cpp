// `meridian bake`: bakes the probes of a world into a .mbake file (docs/baker.md), or with
// --update rebakes the probes of one region of an existing file in place.
#include "app/cli_checks.h"
#include "app/command.h"
#include "app/walk_seeds.h"
#include "bake/baker.h"
#include "bake/maps.h"
#include "core/error.h"
#include "core/file.h"
#include "core/lock.h"
#include "core/log.h"
#include "core/sun.h"
#include "probes/lights.h"
#include "scene/navmesh.h"
#include "scene/scene.h"
#include "tools/bake_gpu.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <regex>
#include <sstream>
#include <unistd.h>

namespace meridian::app {

using scene::loadScene;
using scene::NavMesh;
using scene::RayScene;
using scene::SceneSpec;
using scene::WalkSeed;

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct BakeOptions {
    SceneSpec spec;
    probes::BakeSettings settings;
    std::string placement = "navmesh";
    std::string basis = bake::kDefaultBasis == 1 ? "sh1" : "seed";
    std::string times;
    double lat = 0.0, lon = 0.0, tz = 0.0;
    std::string date;
    int threads = 0;
    uint32_t bounces = bake::kDefaultBounces;
    std::string out;
    std::string stats;
    std::string update;
    std::string region;
    std::string shard;               // --shard I/N
    std::string shardWorld = "auto"; // --shard-world auto|local|whole
    double lockWait = 600.0;
    std::string memoryLimit;            // "" = half the physical memory
    std::vector<std::string> walkFrom;  // --walk-from X,Y,Z, repeatable
    std::vector<std::string> lightDirs; // --light-dir X,Y,Z, repeatable, one per --times entry
    std::string lightFile;              // --light-from-file F (docs/sun-and-weather.md)
    std::string device = "cpu";         // --device cpu|gpu|auto (docs/baker.md, "GPU bake")
    bool quiet = false;
    // Which options were given (CLI11 fills these after parsing).
    bool haveLat = false, haveLon = false, haveTz = false, haveScene = false, haveSize = false,
         haveSeed = false, haveLayers = false;
};

std::vector<float> parseList(const std::string& text, const char* option) {
    std::vector<float> values;
    std::stringstream ss(text);
    std::string item;
    while (std::getline(ss, item, ',')) {
        try {
            size_t used = 0;
            float v = std::stof(item, &used);
            if (used != item.size()) throw std::invalid_argument(item);
            values.push_back(v);
        } catch (const std::exception&) {
            throw CLI::ValidationError(option, fmt::format("'{}' is not a number", item));
        }
    }
    return values;
}

// ---- art-directed light (docs/sun-and-weather.md, "Art-directed light") -----------------

vec3 parseDirection(const std::string& text, const std::string& what, const char* option) {
    std::vector<float> v;
    try {
        v = parseList(text, option);
    } catch (const CLI::ValidationError&) {
        throw CLI::ValidationError(option, fmt::format("{}: '{}' is not X,Y,Z", what, text));
    }
    if (v.size() != 3)
        throw CLI::ValidationError(option, fmt::format("{}: '{}' is not X,Y,Z", what, text));
    return vec3(v[0], v[1], v[2]);
}

// The light file: one baked time per line, `HOUR X Y Z` (spaces or commas), '#' starts a comment,
// blank lines are skipped. The hours become the baked times.
void readLightFile(const std::string& path, std::vector<float>* hours, std::vector<vec3>* dirs) {
    std::ifstream in(path);
    if (!in)
        throw CLI::ValidationError("--light-from-file", fmt::format("{}: cannot be read", path));
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
        if (const size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
        std::replace(line.begin(), line.end(), ',', ' ');
        std::istringstream ss(line);
        std::vector<std::string> words;
        for (std::string w; ss >> w;) words.push_back(w);
        if (words.empty()) continue;
        const std::string where = fmt::format("{}:{}", path, number);
        if (words.size() != 4)
            throw CLI::ValidationError("--light-from-file",
                                       fmt::format("{}: '{}' is not HOUR X Y Z", where, line));
        std::vector<float> v;
        for (const std::string& w : words) {
            size_t used = 0;
            float x = 0.0f;
            try {
                x = std::stof(w, &used);
            } catch (const std::exception&) {
                used = 0;
            }
            if (used != w.size() || used == 0)
                throw CLI::ValidationError("--light-from-file",
                                           fmt::format("{}: '{}' is not a number", where, w));
            v.push_back(x);
        }
        hours->push_back(v[0]);
        dirs->push_back(vec3(v[1], v[2], v[3]));
    }
    if (hours->empty())
        throw CLI::ValidationError("--light-from-file", fmt::format("{}: holds no light", path));
}

// Fills s.times (sorted) and returns the art-directed lights in their order, or none when the
// light comes from the sky model. Usage errors throw CLI::ValidationError (exit 2).
std::vector<probes::BakedLight> parseTimesAndLights(const BakeOptions& o, probes::BakeSettings& s) {
    std::vector<float> times = o.times.empty() ? s.times : parseList(o.times, "--times");
    std::vector<vec3> dirs;
    const char* option = "--light-dir";
    if (!o.lightFile.empty()) {
        if (!o.lightDirs.empty())
            throw CLI::ValidationError("--light-from-file", "goes without --light-dir");
        if (!o.times.empty())
            throw CLI::ValidationError("--light-from-file",
                                       "gives the hours itself: leave out --times");
        times.clear();
        readLightFile(o.lightFile, &times, &dirs);
        option = "--light-from-file";
    }
    for (size_t i = 0; i < o.lightDirs.size(); ++i)
        dirs.push_back(parseDirection(o.lightDirs[i], fmt::format("light {}", i + 1), option));
    // Pair each direction with its hour before sorting the hours.
    std::vector<size_t> order(times.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return times[a] < times[b]; });
    s.times.clear();
    for (size_t i : order) s.times.push_back(times[i]);
    if (dirs.empty()) return {};
    if (dirs.size() != times.size())
        throw CLI::ValidationError(option, fmt::format("{} light directions for {} baked times "
                                                       "(--times): give one per time, in its order",
                                                       dirs.size(), times.size()));
    std::vector<vec3> sorted;
    for (size_t i : order) sorted.push_back(dirs[i]);
    try {
        return probes::artDirectedLights(sorted, s.times, option);
    } catch (const Error& e) {
        throw CLI::ValidationError(e.what());
    }
}

// ---- memory budget (docs/baker.md "Memory budget") ----------------------------------------

struct MemoryEstimate {
    double world = 0.0;   // geometry, ray scene (BVH), navmesh
    double probes = 0.0;  // per column: placement, irradiance of every probe, sectors, file bytes
    double batches = 0.0; // capture + shade arrays of one batch (kBatchBudgetBytes, baker.cpp)
    double file = 0.0;    // --update: the existing bake in memory and its rewritten bytes
    double gpu = 0.0;     // --device gpu: the host copies of one GPU sub-batch (bake_gpu.h)
    double total() const { return world + probes + batches + file + gpu; }
};

std::string gib(double bytes) {
    if (bytes < 1024.0 * 1024.0 * 1024.0)
        return fmt::format("{:.1f} MiB", bytes / (1024.0 * 1024.0));
    return fmt::format("{:.2f} GiB", bytes / (1024.0 * 1024.0 * 1024.0));
}

// The bytes of a glTF world's files: the file itself and, for a .gltf, the buffers and images
// it names by relative URI (a data: URI is inside the file already). A file that cannot be read
// counts nothing here: the loader names it.
double gltfFileBytes(const std::string& path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    double bytes = double(fs::file_size(path, ec));
    if (ec) return 0.0;
    if (fs::path(path).extension() != ".gltf" || bytes > 64.0 * 1024 * 1024) return bytes;
    try {
        const std::vector<uint8_t> text = readFile(path);
        const nlohmann::json j = nlohmann::json::parse(text.begin(), text.end());
        for (const char* key : {"buffers", "images"}) {
            if (!j.contains(key) || !j[key].is_array()) continue;
            for (const nlohmann::json& item : j[key]) {
                if (!item.is_object() || !item.contains("uri") || !item["uri"].is_string())
                    continue;
                const std::string uri = item["uri"].get<std::string>();
                if (uri.starts_with("data:")) continue;
                const double n = double(fs::file_size(fs::path(path).parent_path() / uri, ec));
                if (!ec) bytes += n;
            }
        }
    } catch (const std::exception&) {
        // Not JSON: the loader reports it with the file's name.
    }
    return bytes;
}

// The world term. Measured on the town generator: peak RSS of `bake --spacing 4
// --face-resolution 4 --times 12` at 100, 200 and 400 m was 23, 46 and 135 MB, i.e. ~0.75 KB
// per square metre over a base; 0.8 KB and 32 MiB keep a margin. A glTF world is estimated from
// the bytes of its files (16 bytes of geometry, BVH and navmesh per byte: a rough factor).
double worldBytes(const SceneSpec& spec) {
    if (spec.scene == "town")
        return 32.0 * 1024 * 1024 + 800.0 * double(spec.size) * double(spec.size);
    return 32.0 * 1024 * 1024 + 16.0 * gltfFileBytes(spec.scene);
}

// Peak memory of baking the probes of an `area` (metres, x by y) of a world of `world` bytes.
// The probe and batch terms count the baker's own arrays (baker.cpp, stages.h) for every column
// of the area (an upper bound: navmesh placement keeps fewer).
MemoryEstimate estimateBake(double world, vec2 area, const probes::BakeSettings& s) {
    MemoryEstimate e;
    e.world = world;
    const double times = double(s.times.size());
    const double columns =
        std::ceil(double(area.x) / s.spacing) * std::ceil(double(area.y) / s.spacing);
    const double perColumn = sizeof(ivec2) + sizeof(vec3) + // the placed probe
                             times * sizeof(probes::ProbeIrradiance) + sizeof(probes::ProbeInfo) +
                             1.0 +
                             2.0 * 3.0 * times * 4.0; // the sector texels, and the file's copy
    e.probes = columns * perColumn;
    const double tpp = 6.0 * double(s.faceResolution) * double(s.faceResolution);
    const double perProbe =
        tpp * (sizeof(uint32_t) + 3 * sizeof(vec3) + times * sizeof(float) + 12 * sizeof(float));
    const double sector = double(s.sectorProbes) * double(s.sectorProbes) * perProbe;
    e.batches = std::min(columns * perProbe, std::max(256.0 * 1024 * 1024, sector));
    return e;
}

// A full bake from the options alone, before the world exists: a town's area is its size; a
// glTF's is known only once loaded (the probe terms are checked again then, before the probes).
MemoryEstimate estimateBake(const SceneSpec& spec, const probes::BakeSettings& s) {
    const float side = spec.scene == "town" ? spec.size : 0.0f;
    return estimateBake(worldBytes(spec), vec2(side), s);
}

// `bake --update`: the region's columns (one more each way: the columns whose centre lies in
// it), the world the file names, and the whole file twice (the bake read into memory and the
// serialized copy written back).
MemoryEstimate estimateUpdate(const SceneSpec& spec, const probes::BakeSettings& s, vec2 region,
                              double fileBytes) {
    MemoryEstimate e = estimateBake(worldBytes(spec), region + vec2(2.0f * s.spacing), s);
    e.file = 2.0 * fileBytes;
    return e;
}

void checkMemory(const MemoryEstimate& e, double limit, const std::string& what) {
    if (e.total() <= limit) {
        logDebug("{}: estimated peak memory {} (limit {})", what, gib(e.total()), gib(limit));
        return;
    }
    fail("{}: refused: the estimated peak memory {} (world {}, probes {}, capture batches {}{}{}) "
         "is over the memory limit {} (--memory-limit; the default is half the physical memory)",
         what, gib(e.total()), gib(e.world), gib(e.probes), gib(e.batches),
         e.file > 0.0 ? fmt::format(", the file {}", gib(e.file)) : "",
         e.gpu > 0.0 ? fmt::format(", GPU sub-batch {}", gib(e.gpu)) : "", gib(limit));
}

// The world the options name, its flattened triangles, ray scene and (when needed) navmesh.
struct LoadedWorld {
    World world;
    std::unique_ptr<FlatScene> flat;
    std::unique_ptr<RayScene> rays;
    std::unique_ptr<NavMesh> navmesh;
    double seconds = 0.0;
};

std::unique_ptr<LoadedWorld> loadWorld(const SceneSpec& spec, bool navmesh,
                                       const std::vector<WalkSeed>& seeds = {}) {
    auto t0 = Clock::now();
    auto w = std::make_unique<LoadedWorld>();
    w->world = loadScene(spec);
    w->flat = std::make_unique<FlatScene>(flatten(w->world));
    if (w->flat->indices.empty()) fail("{}: the world has no triangles to bake", spec.scene);
    w->rays = std::make_unique<RayScene>(*w->flat, &w->world);
    if (navmesh) w->navmesh = buildNavmesh(w->world, w->flat->bounds, spec.scene, seeds, true);
    w->seconds = secondsSince(t0);
    logInfo("world: {} triangles, {:.1f} x {:.1f} m, loaded in {:.2f} s",
            w->flat->indices.size() / 3, w->flat->bounds.extent().x, w->flat->bounds.extent().y,
            w->seconds);
    return w;
}

// `lights` (with `times`): the art-directed light to bake with; none: the world's sky model.
bake::BakeScene sceneOf(const LoadedWorld& w, const std::vector<probes::BakedLight>& lights = {},
                        const std::vector<float>& times = {}) {
    bake::BakeScene scene;
    scene.world = &w.world;
    scene.flat = w.flat.get();
    scene.rays = w.rays.get();
    scene.navmesh = w.navmesh.get();
    scene.lightDirection = bake::lightDirections(lights, times, w.world.location);
    return scene;
}

// --device (docs/baker.md, "GPU bake"): the chosen device, and for the GPU its Vulkan context
// and the shading device the baker runs the per-time stages on.
struct BakeDeviceRun {
    tools::BakeDeviceChoice choice;
    gfx::ContextPtr ctx;
    std::unique_ptr<tools::GpuShading> gpu;
};

tools::BakeDeviceChoice chooseDevice(const BakeOptions& o) {
    const std::optional<tools::BakeDevice> d = tools::parseBakeDevice(o.device);
    if (!d) throw CLI::ValidationError("--device", "must be cpu, gpu or auto");
    tools::BakeDeviceChoice c = tools::chooseBakeDevice(*d);
    // The default (cpu) bakes as before, without a line; gpu and auto say what runs.
    if (*d == tools::BakeDevice::Cpu)
        logDebug("{}", c.line);
    else
        logInfo("{}", c.line);
    return c;
}

void openDevice(BakeDeviceRun& dev, bake::BakeRunOptions& run) {
    if (!dev.choice.gpu) return;
    dev.ctx = gfx::createContext({});
    dev.gpu = std::make_unique<tools::GpuShading>(*dev.ctx);
    logInfo("bake: GPU {}", gfx::describeDevice(dev.ctx->info));
    run.device = dev.gpu.get();
}

void applyLocation(const BakeOptions& o, GeoLocation& where) {
    if (o.haveLat) where.latitudeDeg = o.lat;
    if (o.haveLon) where.longitudeDeg = o.lon;
    if (o.haveTz) where.timezoneHours = o.tz;
    if (!o.date.empty()) {
        static const std::regex kDate(R"((-?\d{4})-(\d{2})-(\d{2}))");
        std::smatch m;
        if (!std::regex_match(o.date, m, kDate))
            throw CLI::ValidationError("--date", fmt::format("'{}' is not YYYY-MM-DD", o.date));
        where.year = std::stoi(m[1]);
        where.month = std::stoi(m[2]);
        where.day = std::stoi(m[3]);
    }
    if (std::string problem = geoLocationProblem(where); !problem.empty())
        throw CLI::ValidationError(problem.starts_with("latitude")    ? "--lat"
                                   : problem.starts_with("longitude") ? "--lon"
                                   : problem.starts_with("time zone") ? "--tz"
                                                                      : "--date",
                                   problem);
}

// ---- a shard's own world (docs/baker.md, "A shard's own world") ----------------------------

// The whole town's meshes and their flattening, per square metre, which a shard of its own world
// holds while it plans: an upper bound from the 1 km town (docs/baker.md, "A shard's own world":
// its local shards peaked at 358-423 MiB in all, against 32 MiB + 400 bytes per m² = 414 MiB for
// the planning alone; the 2 km town's at 1.41-1.55 GiB against 1.52 GiB).
constexpr double kTownMeshBytesPerM2 = 400.0;

double flatBytes(const FlatScene& f) {
    return double(f.positions.capacity() * sizeof(vec3) + f.normals.capacity() * sizeof(vec3) +
                  f.tangents.capacity() * sizeof(vec4) + f.uvs.capacity() * sizeof(vec2) +
                  f.indices.capacity() * 4 + f.triangleMaterial.capacity() * 4);
}

// Before the world exists: what planning a shard holds, the whole world's meshes and their
// flattening (a town from its size; a glTF from its files, as the world term).
MemoryEstimate estimateShardPlanning(const SceneSpec& spec) {
    MemoryEstimate e;
    e.world = spec.scene == "town"
                  ? 32.0 * 1024 * 1024 + kTownMeshBytesPerM2 * double(spec.size) * double(spec.size)
                  : worldBytes(spec);
    return e;
}

// Once planned: the larger of the planning (the whole world's meshes and flattening, freed before
// the ray scene is built) and the world term of the shard's region; the probe and batch terms
// of its sectors.
MemoryEstimate estimateShard(const SceneSpec& spec, double planningBytes, const Aabb& bounds,
                             const bake::ShardPlan& plan, const probes::BakeSettings& s) {
    const vec2 lo = glm::max(plan.world.min, vec2(bounds.min)),
               hi = glm::min(plan.world.max, vec2(bounds.max));
    const vec2 whole = glm::max(vec2(bounds.extent()), vec2(1e-3f));
    const double fraction =
        std::clamp(double(std::max(0.0f, hi.x - lo.x)) * double(std::max(0.0f, hi.y - lo.y)) /
                       (double(whole.x) * double(whole.y)),
                   0.0, 1.0);
    const double base = 32.0 * 1024 * 1024;
    const double region = base + (worldBytes(spec) - base) * fraction;
    MemoryEstimate e =
        estimateBake(std::max(region, planningBytes), plan.sectors.max - plan.sectors.min, s);
    return e;
}

// Loads the world, plans the shard on all of it, and keeps only the shard's region for the ray
// scene and the navmesh. The whole world is needed only to plan: its bounds (the grid, the
// shadow lattice, the navmesh tiles, the map grids are the whole world's) and every sector's
// work estimate; its meshes are dropped before the ray scene is built.
std::unique_ptr<LoadedWorld> loadShardWorld(const BakeOptions& o, bool navmesh,
                                            const std::vector<probes::BakedLight>& lights,
                                            const bake::ShardSpec& shard, double limit,
                                            std::vector<uint32_t>* owner) {
    auto t0 = Clock::now();
    auto w = std::make_unique<LoadedWorld>();
    w->world = loadScene(o.spec);
    applyLocation(o, w->world.location);
    FlatScene whole = flatten(w->world);
    if (whole.indices.empty()) fail("{}: the world has no triangles to bake", o.spec.scene);
    const double planning = 2.0 * flatBytes(whole); // the world's meshes hold about as much
    bake::BakeScene scene;
    scene.world = &w->world;
    scene.flat = &whole;
    scene.lightDirection = bake::lightDirections(lights, o.settings.times, w->world.location);
    const bake::ShardPlan p = bake::planShard(scene, o.settings, o.bounces, shard);
    checkMemory(estimateShard(o.spec, planning, whole.bounds, p, o.settings), limit,
                fmt::format("bake {} --shard {}/{}", o.spec.scene, shard.index, shard.count));
    *owner = p.owner;
    // Spawn nodes are walk seeds: the whole world (bool shardWorldIsLocal says why).
    const bool local = p.cropped && !(navmesh && !w->world.spawns.empty());
    if (!local) {
        if (p.cropped) logInfo("{}: spawn nodes: the shard loads the whole world", o.spec.scene);
        w->flat = std::make_unique<FlatScene>(std::move(whole));
        w->rays = std::make_unique<RayScene>(*w->flat, &w->world);
        if (navmesh) w->navmesh = buildNavmesh(w->world, w->flat->bounds, o.spec.scene, {}, true);
        w->seconds = secondsSince(t0);
        return w;
    }
    w->flat = std::make_unique<FlatScene>(scene::cropFlatScene(whole, p.world.min, p.world.max));
    logInfo("shard {}/{}: its world is ({:.1f}, {:.1f}) to ({:.1f}, {:.1f}) m of the whole "
            "({:.1f}, {:.1f}) to ({:.1f}, {:.1f}): {} of {} triangles",
            shard.index, shard.count, p.world.min.x, p.world.min.y, p.world.max.x, p.world.max.y,
            whole.bounds.min.x, whole.bounds.min.y, whole.bounds.max.x, whole.bounds.max.y,
            w->flat->indices.size() / 3, whole.indices.size() / 3);
    whole = FlatScene{};
    // The meshes are not read again (materials and textures are); the instances go with them.
    w->world.meshes = {};
    w->world.instances = {};
    if (w->flat->indices.empty()) fail("{}: the shard's region has no triangles", o.spec.scene);
    w->rays = std::make_unique<RayScene>(*w->flat, &w->world);
    if (navmesh)
        w->navmesh = buildNavmesh(w->world, w->flat->bounds, o.spec.scene, {}, true, w->flat.get());
    w->seconds = secondsSince(t0);
    logInfo("world: {} triangles (the shard's), loaded in {:.2f} s", w->flat->indices.size() / 3,
            w->seconds);
    return w;
}

// Whether a shard bakes its own region: not with walk seeds or spawn nodes (whether a region
// far away reaches them is a question about the whole navmesh), nor with --shard-world whole.
// The default, auto, is local with grid placement, whose every ray gives the whole world's hit
// in a crop, and whole with navmesh placement, whose default reachability rule (relative to the
// largest region) a crop can change (docs/baker.md, "A shard's own world").
bool shardWorldIsLocal(const BakeOptions& o, const std::vector<WalkSeed>& seeds) {
    if (o.shardWorld == "whole") return false;
    if (o.settings.placement != probes::Placement::Navmesh) return true;
    if (o.shardWorld == "auto") return false;
    if (!seeds.empty()) {
        logInfo("--walk-from: the shard loads the whole world (reachability from the seeds)");
        return false;
    }
    return true;
}

void writeStats(const std::string& path, const bake::BakeStats& stats, double worldSeconds) {
    if (path.empty()) return;
    nlohmann::json j = stats.toJson();
    j["seconds"]["world"] = worldSeconds;
    writeFileAtomic(path, j.dump(2) + "\n");
}

void printSummary(const bake::BakeStats& s, const std::string& out) {
    logInfo("baked {} probes ({} grid, {} navmesh, {} replaced, {} unresolved) in {} sectors: "
            "{:.2f} s (placement {:.2f}, capture {:.2f}, shadows {:.2f}, relight {:.2f}, "
            "projection {:.2f}, pack {:.2f}, write {:.2f}); {} bytes -> {}",
            s.probes, s.gridProbes, s.navmeshProbes, s.replaced, s.unresolved, s.sectors,
            s.total + s.write, s.placement, s.capture, s.shadows, s.relight, s.projection, s.pack,
            s.write, s.bytes, out);
}

// "I/N" with 0 <= I < N <= 65536 (docs/baker.md, "Shards").
bake::ShardSpec parseShard(const std::string& text) {
    static const std::regex kShard(R"((\d{1,5})/(\d{1,5}))");
    std::smatch m;
    if (!std::regex_match(text, m, kShard))
        throw CLI::ValidationError("--shard", fmt::format("'{}' is not I/N (e.g. 0/4)", text));
    const uint32_t i = uint32_t(std::stoul(m[1])), n = uint32_t(std::stoul(m[2]));
    if (!(n >= 1 && n <= 65536 && i < n))
        throw CLI::ValidationError(
            "--shard", fmt::format("'{}': needs 0 <= I < N <= 65536 (shards are 0-based)", text));
    return bake::ShardSpec{i, n};
}

int runUpdate(BakeOptions& o) {
    if (o.region.empty()) throw CLI::ValidationError("--update", "needs --region X0,Y0,X1,Y1");
    std::vector<float> r = parseList(o.region, "--region");
    if (r.size() != 4 || !(r[0] <= r[2]) || !(r[1] <= r[3]))
        throw CLI::ValidationError("--region", fmt::format("'{}' is not X0,Y0,X1,Y1 with X0 <= X1 "
                                                           "and Y0 <= Y1",
                                                           o.region));
    const std::string out = o.out.empty() ? o.update : o.out;
    checkOutputFile(out, o.out.empty() ? "--update" : "--out");
    checkOutputFile(o.stats, "--stats");
    const double limit = memoryLimitBytes(o.memoryLimit);
    // Read, rebake and write under the lock, so that a second update waits for this one and
    // starts from its result: no update is lost. The output gets its own lock when it is
    // another file (it is written, not read).
    WriterLock lock(o.update, o.lockWait);
    std::optional<WriterLock> outLock;
    if (out != o.update) outLock.emplace(out, o.lockWait);
    removeStaleTemporaries(out);
    probes::Bake existing = probes::readBake(o.update);
    if (existing.shard)
        fail("{}: is shard {} of {} of a sharded bake (a partial bake): merge the parts first "
             "(meridian merge)",
             o.update, existing.shard->index, existing.shard->count);
    // The world: as the file names it, unless the command line says otherwise.
    SceneSpec spec;
    if (existing.world.kind == "gltf") spec.scene = existing.world.path;
    spec.size = existing.world.size;
    spec.seed = existing.world.seed;
    if (o.haveScene) spec.scene = o.spec.scene;
    if (o.haveSize) spec.size = o.spec.size;
    if (o.haveSeed) spec.seed = o.spec.seed;
    // Bounded memory: refused before the world is loaded (the region within the file's grid).
    const float sectorSize = existing.sectorSize();
    const vec2 grid(float(existing.grid.sectorsX) * sectorSize,
                    float(existing.grid.sectorsY) * sectorSize);
    const vec2 area = glm::min(vec2(r[2] - r[0], r[3] - r[1]), grid);
    BakeDeviceRun dev{chooseDevice(o)};
    MemoryEstimate estimate =
        estimateUpdate(spec, existing.settings, area, double(std::filesystem::file_size(o.update)));
    if (dev.choice.gpu) estimate.gpu = double(tools::kGpuHostBytes);
    checkMemory(estimate, limit, fmt::format("bake --update {}", o.update));
    auto w = loadWorld(spec, existing.settings.placement == probes::Placement::Navmesh,
                       parseSeeds(o.walkFrom));
    // The sun path stays the file's: the other sectors were relit for it.
    w->world.location = existing.location;
    if (w->world.identity.contentHash != existing.world.contentHash)
        logInfo("{}: the world changed since the bake (content hash {:016x} -> {:016x})", o.update,
                existing.world.contentHash, w->world.identity.contentHash);
    bake::BakeRunOptions run;
    run.threads = o.threads;
    run.quiet = o.quiet;
    run.bounces = o.bounces;
    openDevice(dev, run);
    bake::Region region{vec2(r[0], r[1]), vec2(r[2], r[3])};
    // An art-directed light stays the file's too.
    bake::BakeStats stats = bake::updateBake(
        existing, sceneOf(*w, existing.lights, existing.settings.times), region, run);
    auto t0 = Clock::now();
    std::vector<uint8_t> bytes = probes::serializeBake(existing);
    writeFileAtomic(out, bytes);
    stats.write = secondsSince(t0);
    stats.bytes = bytes.size();
    printSummary(stats, out);
    writeStats(o.stats, stats, w->seconds);
    return 0;
}

int runBake(BakeOptions& o) {
    o.quiet = o.quiet || logLevel() > LogLevel::Info;
    if (!o.update.empty() && !o.shard.empty())
        throw CLI::ValidationError("--shard", "does not go with --update");
    if (!o.update.empty() && o.haveLayers)
        throw CLI::ValidationError("--layers", "does not go with --update (the file's K is kept)");
    if (!o.update.empty()) return runUpdate(o);
    std::optional<bake::ShardSpec> shard;
    if (!o.shard.empty()) shard = parseShard(o.shard);
    if (o.out.empty()) throw CLI::ValidationError("--out", "is required (FILE.mbake)");
    if (!o.region.empty()) throw CLI::ValidationError("--region", "only goes with --update FILE");
    checkOutputFile(o.out, "--out");
    checkOutputFile(o.stats, "--stats");
    probes::BakeSettings& s = o.settings;
    s.placement = o.placement == "grid" ? probes::Placement::Grid : probes::Placement::Navmesh;
    // Height layers stand on the navmesh's levels; grid placement keeps one probe per column.
    if (s.placement == probes::Placement::Grid) {
        if (o.haveLayers && s.layers > 1)
            throw CLI::ValidationError("--layers", "K > 1 only goes with --placement navmesh");
        s.layers = 1;
    }
    s.basis = o.basis == "sh1" ? 1u : 0u;
    const std::vector<probes::BakedLight> lights = parseTimesAndLights(o, s);
    try {
        probes::validateSettings(s, "bake");
    } catch (const Error& e) {
        throw CLI::ValidationError(e.what());
    }
    // Check the place and the seeds before spending time on the world.
    GeoLocation probeLocation;
    applyLocation(o, probeLocation);
    const std::vector<WalkSeed> seeds = parseSeeds(o.walkFrom);
    if (!seeds.empty() && s.placement != probes::Placement::Navmesh)
        throw CLI::ValidationError("--walk-from", "only goes with --placement navmesh");

    // Bounded memory: refused up front when the estimate is over the budget.
    // A shard of its own world is estimated for planning now and for its region once planned.
    const double limit = memoryLimitBytes(o.memoryLimit);
    BakeDeviceRun dev{chooseDevice(o)};
    const bool localShard = shard && shardWorldIsLocal(o, seeds);
    MemoryEstimate estimate = localShard ? estimateShardPlanning(o.spec) : estimateBake(o.spec, s);
    if (dev.choice.gpu) estimate.gpu = double(tools::kGpuHostBytes);
    checkMemory(estimate, limit,
                fmt::format("bake {} {}", o.spec.scene,
                            o.spec.scene == "town" ? fmt::format("{} m", o.spec.size) : ""));
    // One writer at a time (docs/baker.md); a dead writer's temporary file goes.
    WriterLock lock(o.out, o.lockWait);
    removeStaleTemporaries(o.out);
    const bool navmesh = s.placement == probes::Placement::Navmesh;
    std::vector<uint32_t> owner;
    auto w = localShard ? loadShardWorld(o, navmesh, lights, *shard, limit, &owner)
                        : loadWorld(o.spec, navmesh, seeds);
    // A glTF world's area is known now: the probe and batch terms, before any probe work.
    if (o.spec.scene != "town" && !localShard)
        checkMemory(estimateBake(worldBytes(o.spec), vec2(w->flat->bounds.extent()), s), limit,
                    fmt::format("bake {}", o.spec.scene));
    if (!localShard) applyLocation(o, w->world.location);
    bake::BakeRunOptions run;
    run.threads = o.threads;
    run.quiet = o.quiet;
    run.bounces = o.bounces;
    run.shard = shard;
    run.shardOwner = owner;
    openDevice(dev, run);
    bake::BakeResult result = bake::bakeWorld(sceneOf(*w, lights, s.times), s, run);
    auto t0 = Clock::now();
    std::vector<uint8_t> bytes = probes::serializeBake(result.bake);
    writeFileAtomic(o.out, bytes);
    result.stats.write = secondsSince(t0);
    result.stats.bytes = bytes.size();
    printSummary(result.stats, o.out);
    writeStats(o.stats, result.stats, w->seconds);
    return 0;
}

} // namespace

MERIDIAN_COMMAND(
    bake, "Bake the irradiance probes of a world into a .mbake file", [](CLI::App& cmd) {
        auto o = std::make_shared<BakeOptions>();
        probes::BakeSettings& s = o->settings;
        s.layers = bake::kDefaultLayers;
        auto* scene =
            cmd.add_option("--scene", o->spec.scene, "town (built in) or a .gltf/.glb file")
                ->capture_default_str();
        auto* size = cmd.add_option("--size", o->spec.size, "Town: side of the square in metres")
                         ->capture_default_str()
                         ->check(CLI::Range(40.0f, 5000.0f)); // what the town generator takes
        auto* seed =
            cmd.add_option("--seed", o->spec.seed, "Town: generator seed")->capture_default_str();
        cmd.add_option("--spacing", s.spacing, "Metres between probe columns")
            ->capture_default_str()
            ->check(CLI::Range(0.25f, 100.0f));
        cmd.add_option("--placement", o->placement,
                       "navmesh (walkable, reachable) or grid (every column)")
            ->capture_default_str()
            ->check(CLI::IsMember({"navmesh", "grid"}));
        cmd.add_option("--basis", o->basis,
                       "What the 4 values per probe hold: sh1 (SH L1) or seed (irradiance facing "
                       "each direction, squared-cosine blend); docs/probe-basis.md")
            ->capture_default_str()
            ->check(CLI::IsMember({"seed", "sh1"}));
        cmd.add_option("--sector-probes", s.sectorProbes, "Probes per sector side")
            ->capture_default_str()
            ->check(CLI::Range(1, 64));
        auto* layers =
            cmd.add_option("--layers", s.layers,
                           "Height layers: probes per column at most, on different walkable levels "
                           "(navmesh placement; 1 = one per column)")
                ->capture_default_str()
                ->check(CLI::Range(1u, mbake::kMaxLayers));
        cmd.add_option("--times", o->times, "Baked hours, comma separated (default 0,3,...,21)");
        cmd.add_option("--probe-height", s.probeHeight, "Metres above the surface")
            ->capture_default_str()
            ->check(CLI::Range(0.0f, 100.0f));
        cmd.add_option("--face-resolution", s.faceResolution, "Cube capture texels per face side")
            ->capture_default_str()
            ->check(CLI::Range(1, 256));
        cmd.add_option("--capture-distance", s.captureDistance, "Metres a probe sees")
            ->capture_default_str()
            ->check(CLI::Range(0.5f, 100000.0f));
        cmd.add_option("--shadow-texel", s.shadowTexel, "Metres per shadow-map texel")
            ->capture_default_str()
            ->check(CLI::Range(0.01f, 100.0f));
        cmd.add_option("--ambient", s.ambient,
                       "Constant irradiance added on captured surfaces (bounced like the light)")
            ->capture_default_str()
            ->check(CLI::Range(0.0f, 10.0f));
        auto* lat = cmd.add_option("--lat", o->lat, "Latitude in degrees (default: the world's)");
        auto* lon = cmd.add_option("--lon", o->lon, "Longitude in degrees (default: the world's)");
        auto* tz =
            cmd.add_option("--tz", o->tz, "Time zone, hours from UTC (default: the world's)");
        cmd.add_option("--date", o->date, "Date YYYY-MM-DD (default: the world's)");
        cmd.add_option("--bounces", o->bounces,
                       "Surfaces on a light path to the probe (1 = the single bounce)")
            ->capture_default_str()
            ->check(CLI::Range(1u, bake::kMaxBounces));
        cmd.add_option("--threads", o->threads, "Worker threads (0 = all cores)")
            ->capture_default_str()
            ->check(CLI::Range(0, 1024));
        cmd.add_option("--out", o->out, "The .mbake file to write");
        cmd.add_option("--stats", o->stats, "Write statistics (counts, seconds per stage) as JSON");
        cmd.add_option("--update", o->update, "Rebake the --region of this .mbake file in place");
        cmd.add_option("--region", o->region, "X0,Y0,X1,Y1 in metres (with --update)");
        cmd.add_option(
            "--shard", o->shard,
            "I/N: bake only shard I (0-based) of N, a partial bake for `meridian merge`");
        cmd.add_option("--shard-world", o->shardWorld,
                       "local: a shard builds only the geometry its sectors need (bounded "
                       "memory); whole: all of it; auto (default): local with grid placement, "
                       "whole with navmesh placement (its reachability rule is the whole "
                       "navmesh's; docs/baker.md). Parts merge to the single bake's bytes")
            ->check(CLI::IsMember({"auto", "local", "whole"}));
        cmd.add_option("--lock-wait", o->lockWait,
                       "Seconds to wait while another bake writes the same file (0: fail at once)")
            ->capture_default_str()
            ->check(CLI::Range(0.0, 86400.0));
        cmd.add_option("--memory-limit", o->memoryLimit,
                       "Refuse a bake whose estimated peak memory is over this (BYTES or e.g. 8G; "
                       "default: half the physical memory)");
        cmd.add_option("--light-dir", o->lightDirs,
                       "X,Y,Z towards an art-directed main light, once per --times entry in its "
                       "order (instead of the sun and moon of the place and date)")
            ->take_all();
        cmd.add_option("--light-from-file", o->lightFile,
                       "Art-directed light: a file of lines HOUR X Y Z (the hours are the baked "
                       "times; docs/sun-and-weather.md)");
        cmd.add_option("--device", o->device,
                       "Where relight and projection run: cpu, gpu (Vulkan compute) or auto (the "
                       "GPU when a discrete or integrated one is present)")
            ->capture_default_str()
            ->check(CLI::IsMember({"cpu", "gpu", "auto"}));
        cmd.add_option("--walk-from", o->walkFrom,
                       "X,Y,Z where people walk (repeatable): navmesh placement keeps the regions "
                       "that hold these points instead of the glTF's spawn nodes or the default")
            ->take_all();
        return [o, scene, size, seed, lat, lon, tz, layers] {
            o->haveLayers = layers->count() > 0;
            o->haveScene = scene->count() > 0;
            o->haveSize = size->count() > 0;
            o->haveSeed = seed->count() > 0;
            o->haveLat = lat->count() > 0;
            o->haveLon = lon->count() > 0;
            o->haveTz = tz->count() > 0;
            return runBake(*o);
        };
    });

} // namespace meridian::app
