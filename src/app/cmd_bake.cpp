// `meridian bake`: bakes the probes of a world into a .mbake file (docs/baker.md), or with
// --update rebakes the probes of one region of an existing file in place.
#include "app/command.h"
#include "app/walk_seeds.h"
#include "bake/baker.h"
#include "core/error.h"
#include "core/file.h"
#include "core/log.h"
#include "core/sun.h"
#include "scene/navmesh.h"
#include "scene/scene.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <chrono>
#include <memory>
#include <regex>
#include <sstream>

namespace meridian::app {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct BakeOptions {
    SceneSpec spec;
    bake::BakeSettings settings;
    std::string placement = "navmesh";
    std::string times;
    double lat = 0.0, lon = 0.0, tz = 0.0;
    std::string date;
    int threads = 0;
    std::string out;
    std::string stats;
    std::string update;
    std::string region;
    std::vector<std::string> walkFrom; // --walk-from X,Y,Z, repeatable
    bool quiet = false;
    // Which options were given (CLI11 fills these after parsing).
    bool haveLat = false, haveLon = false, haveTz = false, haveScene = false, haveSize = false,
         haveSeed = false;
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

bake::BakeScene sceneOf(const LoadedWorld& w) {
    bake::BakeScene scene;
    scene.world = &w.world;
    scene.flat = w.flat.get();
    scene.rays = w.rays.get();
    scene.navmesh = w.navmesh.get();
    const GeoLocation location = w.world.location;
    scene.lightDirection = [location](double hour) { return mainLight(location, hour).direction; };
    return scene;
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

int runUpdate(BakeOptions& o) {
    if (o.region.empty()) throw CLI::ValidationError("--update", "needs --region X0,Y0,X1,Y1");
    std::vector<float> r = parseList(o.region, "--region");
    if (r.size() != 4 || !(r[0] <= r[2]) || !(r[1] <= r[3]))
        throw CLI::ValidationError("--region", fmt::format("'{}' is not X0,Y0,X1,Y1 with X0 <= X1 "
                                                           "and Y0 <= Y1",
                                                           o.region));
    bake::Bake existing = bake::readBake(o.update);
    // The world: as the file names it, unless the command line says otherwise.
    SceneSpec spec;
    if (existing.world.kind == "gltf") spec.scene = existing.world.path;
    spec.size = existing.world.size;
    spec.seed = existing.world.seed;
    if (o.haveScene) spec.scene = o.spec.scene;
    if (o.haveSize) spec.size = o.spec.size;
    if (o.haveSeed) spec.seed = o.spec.seed;
    auto w = loadWorld(spec, existing.settings.placement == bake::Placement::Navmesh,
                       parseSeeds(o.walkFrom));
    // The sun path stays the file's: the other sectors were relit for it.
    w->world.location = existing.location;
    if (w->world.identity.contentHash != existing.world.contentHash)
        logInfo("{}: the world changed since the bake (content hash {:016x} -> {:016x})", o.update,
                existing.world.contentHash, w->world.identity.contentHash);
    bake::BakeRunOptions run;
    run.threads = o.threads;
    run.quiet = o.quiet;
    bake::Region region{vec2(r[0], r[1]), vec2(r[2], r[3])};
    bake::BakeStats stats = bake::updateBake(existing, sceneOf(*w), region, run);
    const std::string out = o.out.empty() ? o.update : o.out;
    auto t0 = Clock::now();
    std::vector<uint8_t> bytes = bake::serializeBake(existing);
    writeFileAtomic(out, bytes);
    stats.write = secondsSince(t0);
    stats.bytes = bytes.size();
    printSummary(stats, out);
    writeStats(o.stats, stats, w->seconds);
    return 0;
}

int runBake(BakeOptions& o) {
    o.quiet = o.quiet || logLevel() > LogLevel::Info;
    if (!o.update.empty()) return runUpdate(o);
    if (o.out.empty()) throw CLI::ValidationError("--out", "is required (FILE.mbake)");
    if (!o.region.empty()) throw CLI::ValidationError("--region", "only goes with --update FILE");
    bake::BakeSettings& s = o.settings;
    s.placement = o.placement == "grid" ? bake::Placement::Grid : bake::Placement::Navmesh;
    if (!o.times.empty()) {
        s.times = parseList(o.times, "--times");
        std::sort(s.times.begin(), s.times.end());
    }
    try {
        bake::validateSettings(s, "bake");
    } catch (const Error& e) {
        throw CLI::ValidationError(e.what());
    }
    // Check the place and the seeds before spending time on the world.
    GeoLocation probeLocation;
    applyLocation(o, probeLocation);
    const std::vector<WalkSeed> seeds = parseSeeds(o.walkFrom);
    if (!seeds.empty() && s.placement != bake::Placement::Navmesh)
        throw CLI::ValidationError("--walk-from", "only goes with --placement navmesh");

    auto w = loadWorld(o.spec, s.placement == bake::Placement::Navmesh, seeds);
    applyLocation(o, w->world.location);
    bake::BakeRunOptions run;
    run.threads = o.threads;
    run.quiet = o.quiet;
    bake::BakeResult result = bake::bakeWorld(sceneOf(*w), s, run);
    auto t0 = Clock::now();
    std::vector<uint8_t> bytes = bake::serializeBake(result.bake);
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
        bake::BakeSettings& s = o->settings;
        auto* scene =
            cmd.add_option("--scene", o->spec.scene, "town (built in) or a .gltf/.glb file")
                ->capture_default_str();
        auto* size = cmd.add_option("--size", o->spec.size, "Town: side of the square in metres")
                         ->capture_default_str()
                         ->check(CLI::Range(20.0f, 10000.0f));
        auto* seed =
            cmd.add_option("--seed", o->spec.seed, "Town: generator seed")->capture_default_str();
        cmd.add_option("--spacing", s.spacing, "Metres between probe columns")
            ->capture_default_str()
            ->check(CLI::Range(0.25f, 100.0f));
        cmd.add_option("--placement", o->placement,
                       "navmesh (walkable, reachable) or grid (every column)")
            ->capture_default_str()
            ->check(CLI::IsMember({"navmesh", "grid"}));
        cmd.add_option("--sector-probes", s.sectorProbes, "Probes per sector side")
            ->capture_default_str()
            ->check(CLI::Range(1, 64));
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
                       "Constant irradiance added on captured surfaces (fakes further bounces)")
            ->capture_default_str()
            ->check(CLI::Range(0.0f, 10.0f));
        auto* lat = cmd.add_option("--lat", o->lat, "Latitude in degrees (default: the world's)");
        auto* lon = cmd.add_option("--lon", o->lon, "Longitude in degrees (default: the world's)");
        auto* tz =
            cmd.add_option("--tz", o->tz, "Time zone, hours from UTC (default: the world's)");
        cmd.add_option("--date", o->date, "Date YYYY-MM-DD (default: the world's)");
        cmd.add_option("--threads", o->threads, "Worker threads (0 = all cores)")
            ->capture_default_str()
            ->check(CLI::Range(0, 1024));
        cmd.add_option("--out", o->out, "The .mbake file to write");
        cmd.add_option("--stats", o->stats, "Write statistics (counts, seconds per stage) as JSON");
        cmd.add_option("--update", o->update, "Rebake the --region of this .mbake file in place");
        cmd.add_option("--region", o->region, "X0,Y0,X1,Y1 in metres (with --update)");
        cmd.add_option("--walk-from", o->walkFrom,
                       "X,Y,Z where people walk (repeatable): navmesh placement keeps the regions "
                       "that hold these points instead of the glTF's spawn nodes or the default")
            ->take_all();
        return [o, scene, size, seed, lat, lon, tz] {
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
