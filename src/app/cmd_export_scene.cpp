// `meridian export-scene`: writes a world (the town, or a glTF file read back in Meridian's axes)
// as glTF 2.0, .glb or .gltf by the output's extension, so it can be opened in any viewer or DCC
// tool. Y-up on disk, as glTF requires (docs/gltf.md).
#include "app/cli_checks.h"
#include "app/command.h"
#include "core/error.h"
#include "core/log.h"
#include "scene/courtyard.h"
#include "scene/scene.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>

namespace meridian::app {

using scene::generateCourtyard;
using scene::loadScene;
using scene::saveGltf;
using scene::SceneSpec;

namespace {

struct ExportOptions {
    SceneSpec spec;
    std::string out;
};

int runExportScene(const ExportOptions& o) {
    std::string ext = std::filesystem::path(o.out).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    if (ext != ".glb" && ext != ".gltf")
        throw CLI::ValidationError("--out", fmt::format("'{}' must end in .glb or .gltf", o.out));
    // "courtyard" is the generated two-level test world (scene/courtyard.h); it is only exported
    // (scripts/make-test-courtyard.sh), and read back as the glTF it becomes.
    const World world = o.spec.scene == "courtyard" ? generateCourtyard().world : loadScene(o.spec);
    checkOutputFile(o.out, "--out");
    saveGltf(world, o.out);
    const Aabb box = world.bounds();
    logInfo("export-scene: {} ({} triangles, {} meshes, {} instances, {} materials, {} textures, "
            "{} lights; bounds ({:.2f}, {:.2f}, {:.2f}) to ({:.2f}, {:.2f}, {:.2f}) east/north/up)",
            o.out, world.triangleCount(), world.meshes.size(), world.instances.size(),
            world.materials.size(), world.textures.size(), world.lights.size(), box.min.x,
            box.min.y, box.min.z, box.max.x, box.max.y, box.max.z);
    return 0;
}

const CommandRegistrar registrar(
    "export-scene", "Write a world (the town or a glTF file) as .glb or .gltf", [](CLI::App& cmd) {
        auto o = std::make_shared<ExportOptions>();
        cmd.add_option("--scene", o->spec.scene,
                       "'town', 'courtyard' (the two-level test world) or a .gltf/.glb file "
                       "(default town)");
        cmd.add_option("--size", o->spec.size, "Town side in metres (default 200)")
            ->check(CLI::Range(1.0f, 100000.0f));
        cmd.add_option("--seed", o->spec.seed, "Town seed (default 1)");
        cmd.add_option("--out", o->out, "Output file: .glb (binary) or .gltf (JSON)")->required();
        return [o] { return runExportScene(*o); };
    });

} // namespace

} // namespace meridian::app
