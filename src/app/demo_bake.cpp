#include "app/demo_bake.h"

#include "core/error.h"
#include "core/file.h"
#include "core/log.h"
#include "core/sun.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <chrono>

namespace meridian::app {

using scene::generateTownWithInfo;
using scene::NavMesh;
using scene::RayScene;
using scene::TownParams;

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string hex(uint64_t v) {
    return fmt::format("{:016x}", v);
}

std::string timesText(const std::vector<float>& times) {
    return fmt::format("[{}]", fmt::join(times, ", "));
}

const char* placementName(probes::Placement p) {
    return p == probes::Placement::Navmesh ? "navmesh" : "grid";
}

// The sidecar names the file it describes by size and world hash; anything else is stale.
bool sidecarMatches(const nlohmann::json& j, uint64_t fileBytes, uint64_t contentHash) {
    return j.is_object() && j.value("file_bytes", uint64_t(0)) == fileBytes &&
           j.value("content_hash", std::string()) == hex(contentHash) && j.contains("stats") &&
           j["stats"].is_object();
}

} // namespace

DemoWorld makeDemoWorld(const TownParams& params) {
    DemoWorld w;
    w.params = params;
    auto t0 = Clock::now();
    w.town = generateTownWithInfo(params);
    w.generateSeconds = secondsSince(t0);
    t0 = Clock::now();
    w.flat = std::make_unique<FlatScene>(flatten(w.town.world));
    w.rays = std::make_unique<RayScene>(*w.flat, &w.town.world);
    w.flattenSeconds = secondsSince(t0);
    return w;
}

void buildNavmesh(DemoWorld& world) {
    if (world.navmesh) return;
    const auto t0 = Clock::now();
    world.navmesh = std::make_unique<NavMesh>(NavMesh::build(world.town.world));
    world.navmeshSeconds = secondsSince(t0);
}

std::string bakeMismatch(const probes::BakeHeader& header, const World& world,
                         const probes::BakeSettings& settings) {
    const WorldIdentity& a = header.world;
    const WorldIdentity& b = world.identity;
    if (a.kind != b.kind) return fmt::format("world kind '{}' is not '{}'", a.kind, b.kind);
    if (a.kind == "town" && a.seed != b.seed)
        return fmt::format("town seed {} is not {}", a.seed, b.seed);
    if (a.kind == "town" && a.size != b.size)
        return fmt::format("town size {} m is not {} m", a.size, b.size);
    if (a.kind == "gltf" && a.path != b.path)
        return fmt::format("scene file '{}' is not '{}'", a.path, b.path);
    if (a.contentHash != b.contentHash)
        return fmt::format("world content hash {} is not {} (the world changed)",
                           hex(a.contentHash), hex(b.contentHash));

    const GeoLocation& la = header.location;
    const GeoLocation& lb = world.location;
    if (la.latitudeDeg != lb.latitudeDeg || la.longitudeDeg != lb.longitudeDeg ||
        la.timezoneHours != lb.timezoneHours || la.year != lb.year || la.month != lb.month ||
        la.day != lb.day)
        return fmt::format("place and date ({}, {}, {}-{:02}-{:02}) are not ({}, {}, "
                           "{}-{:02}-{:02})",
                           la.latitudeDeg, la.longitudeDeg, la.year, la.month, la.day,
                           lb.latitudeDeg, lb.longitudeDeg, lb.year, lb.month, lb.day);

    const probes::BakeSettings& s = header.settings;
    const probes::BakeSettings& t = settings;
    auto differs = [](const char* name, auto x, auto y) {
        return fmt::format("bake setting {} {} is not {}", name, x, y);
    };
    if (s.placement != t.placement)
        return differs("placement", placementName(s.placement), placementName(t.placement));
    if (s.spacing != t.spacing) return differs("spacing", s.spacing, t.spacing);
    if (s.sectorProbes != t.sectorProbes)
        return differs("sector probes", s.sectorProbes, t.sectorProbes);
    if (s.probeHeight != t.probeHeight)
        return differs("probe height", s.probeHeight, t.probeHeight);
    if (s.faceResolution != t.faceResolution)
        return differs("face resolution", s.faceResolution, t.faceResolution);
    if (s.captureDistance != t.captureDistance)
        return differs("capture distance", s.captureDistance, t.captureDistance);
    if (s.shadowTexel != t.shadowTexel)
        return differs("shadow texel", s.shadowTexel, t.shadowTexel);
    if (s.ambient != t.ambient) return differs("ambient", s.ambient, t.ambient);
    if (s.times != t.times) return differs("times", timesText(s.times), timesText(t.times));
    if (s.layers != t.layers) return differs("height layers", s.layers, t.layers);
    return {};
}

namespace {

// The cached file at `file` when it can be reused for `world` with `settings` (and, when
// `oneBounce`, it holds one bounce); else null, with `reason` saying why.
std::shared_ptr<const probes::Bake> readCached(const std::filesystem::path& file, const World& w,
                                               const probes::BakeSettings& settings, bool oneBounce,
                                               std::string& reason, uint64_t& fileBytes) {
    std::error_code ec;
    if (!std::filesystem::exists(file, ec)) {
        reason = "no cached bake";
        return nullptr;
    }
    try {
        const probes::BakeHeader header = probes::readBakeHeader(file);
        reason = bakeMismatch(header, w, settings);
        if (reason.empty() && oneBounce && header.settings.bounces != 1)
            reason = fmt::format("bounces {} is not 1", header.settings.bounces);
        if (!reason.empty()) return nullptr;
        // Reading the whole file checks every sector's CRC: a damaged cache is rebaked, never
        // rendered.
        auto bake = std::make_shared<const probes::Bake>(probes::readBake(file));
        reason = "reused";
        fileBytes = header.fileBytes;
        return bake;
    } catch (const Error& e) {
        reason = fmt::format("cached bake unreadable ({})", e.what());
        return nullptr;
    }
}

bake::BakeScene bakeSceneOf(const DemoWorld& world) {
    bake::BakeScene scene;
    const World& w = world.town.world;
    scene.world = &w;
    scene.flat = world.flat.get();
    scene.rays = world.rays.get();
    scene.navmesh = world.navmesh.get();
    const GeoLocation location = w.location;
    scene.lightDirection = [location](double hour) { return mainLight(location, hour).direction; };
    return scene;
}

// The one-bounce file beside a reused main bake: reused when it can be, else baked alone (a
// one-bounce bake: no continuation lighting, so cheaper than the main one).
void ensureOneBounce(DemoWorld& world, const probes::BakeSettings& settings, bool quiet,
                     DemoBake& out) {
    const auto t0 = Clock::now();
    uint64_t bytes = 0;
    out.oneBounce =
        readCached(out.oneBounceFile, world.town.world, settings, true, out.oneBounceReason, bytes);
    if (!out.oneBounce) {
        if (!quiet) logInfo("demo: baking the one-bounce probes alone ({})", out.oneBounceReason);
        out.oneBounceReason = "baked alone (" + out.oneBounceReason + ")";
        buildNavmesh(world);
        bake::BakeRunOptions run;
        run.quiet = quiet;
        run.bounces = 1;
        bake::BakeResult result = bake::bakeWorld(bakeSceneOf(world), settings, run);
        probes::writeBake(out.oneBounceFile, result.bake);
        out.oneBounce = std::make_shared<const probes::Bake>(std::move(result.bake));
    }
    out.oneBounceSeconds = secondsSince(t0);
}

} // namespace

DemoBake ensureBake(DemoWorld& world, const probes::BakeSettings& settings,
                    const std::filesystem::path& dir, bool quiet, const std::string& stem,
                    bool oneBounce) {
    DemoBake out;
    out.file = dir / (stem + ".mbake");
    if (oneBounce) out.oneBounceFile = dir / (stem + "-1bounce.mbake");
    const std::filesystem::path sidecar = dir / (stem + ".bake.json");
    const World& w = world.town.world;
    const auto t0 = Clock::now();

    out.bake = readCached(out.file, w, settings, false, out.reason, out.fileBytes);
    out.reused = out.bake != nullptr;

    if (out.reused) {
        out.seconds = secondsSince(t0);
        try {
            const nlohmann::json j = nlohmann::json::parse(readTextFile(sidecar));
            if (sidecarMatches(j, out.fileBytes, w.identity.contentHash)) {
                out.stats = j["stats"];
                out.navmeshSeconds = j.value("navmesh_seconds", 0.0);
                out.statsKnown = true;
            }
        } catch (const std::exception&) {
            // A missing or broken sidecar only costs the report its stage times.
        }
        if (!quiet)
            logInfo("demo: bake reused: {} ({} bytes, read in {:.2f} s)", out.file.string(),
                    out.fileBytes, out.seconds);
        if (oneBounce) ensureOneBounce(world, settings, quiet, out);
        return out;
    }

    if (!quiet) logInfo("demo: baking ({})", out.reason);
    buildNavmesh(world);
    if (!quiet) logInfo("demo: navmesh built in {:.2f} s", world.navmeshSeconds);
    bake::BakeRunOptions run;
    run.quiet = quiet;
    run.keepOneBounce = oneBounce;
    bake::BakeResult result = bake::bakeWorld(bakeSceneOf(world), settings, run);

    const auto tw = Clock::now();
    probes::writeBake(out.file, result.bake);
    result.stats.write = secondsSince(tw);
    if (result.oneBounce) {
        const auto to = Clock::now();
        probes::writeBake(out.oneBounceFile, *result.oneBounce);
        out.oneBounce = std::make_shared<const probes::Bake>(std::move(*result.oneBounce));
        out.oneBounceReason = "from the same run";
        out.oneBounceSeconds = secondsSince(to);
    }
    out.fileBytes = std::filesystem::file_size(out.file);
    result.stats.bytes = out.fileBytes;
    out.stats = result.stats.toJson();
    out.statsKnown = true;
    out.navmeshSeconds = world.navmeshSeconds;
    out.bake = std::make_shared<const probes::Bake>(std::move(result.bake));
    out.seconds = secondsSince(t0);

    nlohmann::ordered_json j;
    j["file"] = out.file.filename().string();
    j["file_bytes"] = out.fileBytes;
    j["content_hash"] = hex(w.identity.contentHash);
    j["navmesh_seconds"] = world.navmeshSeconds;
    j["stats"] = out.stats;
    writeFileAtomic(sidecar, j.dump(2) + "\n");
    if (!quiet)
        logInfo("demo: baked {} probes in {} sectors in {:.1f} s -> {} ({} bytes)",
                out.stats["probes"].value("placed", uint64_t(0)), out.bake->sectors.size(),
                out.seconds, out.file.string(), out.fileBytes);
    return out;
}

} // namespace meridian::app
