// `meridian info FILE`: the summary of a .mbake file (every sector CRC-checked on the way).
#include "app/command.h"
#include "core/error.h"
#include "probes/bakefile.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <memory>

namespace meridian::app {

namespace {

struct InfoOptions {
    std::string file;
    bool json = false;
};

int runInfo(const InfoOptions& o) {
    const probes::BakeHeader header = probes::readBakeHeader(o.file);
    const probes::Bake b = probes::readBake(o.file);
    const probes::BakeSettings& s = b.settings;
    uint64_t baked = 0, replaced = 0, empty = 0, layered = 0, layerSectors = 0;
    for (const probes::Sector& sec : b.sectors) {
        for (const probes::ProbeInfo& p : sec.probes) {
            baked += p.state == probes::ProbeState::Baked;
            replaced += p.state == probes::ProbeState::Replaced;
            empty += p.state == probes::ProbeState::Empty;
        }
        layerSectors += !sec.layers.empty();
        for (const probes::Sector& l : sec.layers)
            for (const probes::ProbeInfo& p : l.probes)
                layered += p.state != probes::ProbeState::Empty;
    }
    const uint32_t n = s.sectorProbes;
    const std::string placement = s.placement == probes::Placement::Navmesh ? "navmesh" : "grid";
    const std::string date =
        fmt::format("{:04}-{:02}-{:02}", b.location.year, b.location.month, b.location.day);
    if (o.json) {
        nlohmann::ordered_json j;
        j["file"] = o.file;
        j["bytes"] = header.fileBytes;
        j["version"] = probes::kBakeVersion;
        j["world"] = {{"kind", b.world.kind},
                      {"seed", b.world.seed},
                      {"size", b.world.size},
                      {"path", b.world.path},
                      {"content_hash", fmt::format("{:016x}", b.world.contentHash)}};
        j["location"] = {{"latitude_deg", b.location.latitudeDeg},
                         {"longitude_deg", b.location.longitudeDeg},
                         {"date", date},
                         {"timezone_hours", b.location.timezoneHours}};
        j["settings"] = {{"placement", placement},
                         {"spacing", s.spacing},
                         {"sector_probes", n},
                         {"probe_height", s.probeHeight},
                         {"face_resolution", s.faceResolution},
                         {"capture_distance", s.captureDistance},
                         {"shadow_texel", s.shadowTexel},
                         {"ambient", s.ambient}};
        j["times"] = s.times;
        j["grid"] = {{"origin", {b.grid.origin.x, b.grid.origin.y}},
                     {"sectors", {b.grid.sectorsX, b.grid.sectorsY}}};
        j["sectors"] = b.sectors.size();
        j["probes"] = {{"baked", baked}, {"replaced", replaced}, {"empty", empty}};
        j["layers"] = {{"k", s.layers}, {"probes", layered}, {"sectors", layerSectors}};
        j["texture"] = {{"width", probes::sectorTextureWidth(n)},
                        {"height", probes::sectorTextureHeight(n, b.timeCount())}};
        fmt::print("{}\n", j.dump(2));
        return 0;
    }
    fmt::print("{}: Meridian bake, version {}, {} bytes\n", o.file, probes::kBakeVersion,
               header.fileBytes);
    if (b.world.kind == "town")
        fmt::print("world: town, seed {}, size {} m, content hash {:016x}\n", b.world.seed,
                   b.world.size, b.world.contentHash);
    else
        fmt::print("world: {} {}, content hash {:016x}\n", b.world.kind, b.world.path,
                   b.world.contentHash);
    fmt::print("location: {:.4f}° {}, {:.4f}° {}, {} (UTC{:+g})\n",
               std::abs(b.location.latitudeDeg), b.location.latitudeDeg >= 0 ? "N" : "S",
               std::abs(b.location.longitudeDeg), b.location.longitudeDeg >= 0 ? "E" : "W", date,
               b.location.timezoneHours);
    fmt::print("times: {} ({} h)\n", s.times.size(), fmt::join(s.times, ", "));
    fmt::print("settings: placement {}, spacing {} m, {}x{} probes per sector, probe height {} m, "
               "cube faces {}x{}, capture distance {} m, shadow texel {} m, ambient {}\n",
               placement, s.spacing, n, n, s.probeHeight, s.faceResolution, s.faceResolution,
               s.captureDistance, s.shadowTexel, s.ambient);
    fmt::print("grid: origin ({}, {}), {} x {} sectors of {} m\n", b.grid.origin.x, b.grid.origin.y,
               b.grid.sectorsX, b.grid.sectorsY, b.sectorSize());
    fmt::print("sectors: {} stored, textures {}x{} RGBA8 ({} bytes each)\n", b.sectors.size(),
               probes::sectorTextureWidth(n), probes::sectorTextureHeight(n, b.timeCount()),
               probes::sectorTextureBytes(n, b.timeCount()));
    fmt::print("probes: {} ({} baked, {} replaced by a neighbour), {} empty columns\n",
               baked + replaced, baked, replaced, empty);
    fmt::print("height layers: {} per column at most, {} probes in layers 1.. over {} sectors\n",
               s.layers, layered, layerSectors);
    return 0;
}

} // namespace

MERIDIAN_COMMAND(info, "Summary of a .mbake bake file", [](CLI::App& cmd) {
    auto o = std::make_shared<InfoOptions>();
    cmd.add_option("file", o->file, "The .mbake file")->required();
    cmd.add_flag("--json", o->json, "Print the summary as JSON");
    return [o] { return runInfo(*o); };
});

} // namespace meridian::app
