// The demo's world and its cached bake (docs/demo.md, "The bake cache").
//
// The bake lives in DIR/town.mbake. It is reused when its header says it belongs to the same world
// (kind, generator arguments and content hash), the same place and date (the sun path the probes
// were relit for) and the same bake settings, and the whole file still reads back (every sector CRC
// checked). Otherwise it is rebaked and rewritten atomically. Beside it, DIR/town.bake.json keeps
// the statistics of the run that made the file (stage times, probe counts), so that a report made
// from a reused bake still shows how long the bake took; it is tied to the file by size and
// content hash and ignored when they do not match.
#pragma once

#include "bake/baker.h"
#include "scene/navmesh.h"
#include "scene/raytrace.h"
#include "scene/town.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <memory>
#include <string>

namespace meridian::app {

// The town and everything derived from it that the bake and the cameras need.
struct DemoWorld {
    scene::TownParams params;
    scene::Town town;
    // On the heap: the ray scene keeps a pointer to the flat scene, and DemoWorld moves.
    std::unique_ptr<FlatScene> flat;
    std::unique_ptr<scene::RayScene> rays;
    std::unique_ptr<scene::NavMesh>
        navmesh;                  // built only when a bake is made (it is not needed otherwise)
    double generateSeconds = 0.0; // generateTownWithInfo
    double flattenSeconds = 0.0;  // flatten + BVH build
    double navmeshSeconds = 0.0;
};

DemoWorld makeDemoWorld(const scene::TownParams& params);
void buildNavmesh(DemoWorld& world);

// Why the bake described by `header` cannot be reused for `world` with `settings`, or "" when it
// can. The reason names the first field that differs and both values.
std::string bakeMismatch(const probes::BakeHeader& header, const World& world,
                         const probes::BakeSettings& settings);

struct DemoBake {
    std::shared_ptr<const probes::Bake> bake;
    bool reused = false;
    std::string reason;         // "reused" or why it was (re)baked
    std::filesystem::path file; // DIR/town.mbake
    uint64_t fileBytes = 0;
    double seconds = 0.0;        // this run: reading the cached file, or baking and writing
    nlohmann::json stats;        // BakeStats::toJson of the bake that made the file (+ "write")
    bool statsKnown = false;     // false when the file was reused without its sidecar
    double navmeshSeconds = 0.0; // of the run that made the file
    // With `oneBounce` (ensureBake): the one-bounce bake of the same world and settings
    // (BakeRunOptions::keepOneBounce: handed back by the same run, no second bake), cached as
    // DIR/STEM-1bounce.mbake beside the main file; how it was got, and the seconds that took.
    std::shared_ptr<const probes::Bake> oneBounce;
    std::filesystem::path oneBounceFile;
    std::string oneBounceReason; // "reused", "from the same run", or why it was baked alone
    double oneBounceSeconds = 0.0;
};

// Reuses DIR/town.mbake when bakeMismatch says it can and it reads back; bakes otherwise (building
// the navmesh first). Prints one progress line per step.
// `stem` names the files: DIR/STEM.mbake and DIR/STEM.bake.json. With `oneBounce` also
// DIR/STEM-1bounce.mbake (DemoBake::oneBounce), reused under the same rules (and its header must
// say one bounce); when the main bake is reused and that file is not, only it is baked.
DemoBake ensureBake(DemoWorld& world, const probes::BakeSettings& settings,
                    const std::filesystem::path& dir, bool quiet, const std::string& stem = "town",
                    bool oneBounce = false);

} // namespace meridian::app
