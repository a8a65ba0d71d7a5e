#include "tools/bake_world.h"

#include "core/error.h"

#include <fmt/format.h>

namespace meridian::tools {

using scene::hashWorld;
using scene::loadScene;
using scene::SceneSpec;

std::string describeIdentity(const WorldIdentity& id) {
    if (id.kind == "town") return fmt::format("town (size {} m, seed {})", id.size, id.seed);
    return fmt::format("glTF {} (hash {:016x})", id.path, id.contentHash);
}

World loadBakeWorld(const WorldIdentity& id, const std::string& bakeName,
                    const std::optional<SceneSpec>& requested) {
    if (id.kind != "town" && id.kind != "gltf")
        fail("{}: the bake names a world of unknown kind '{}'", bakeName, id.kind);
    World world;
    if (requested) {
        const SceneSpec& r = *requested;
        if (r.scene == "town") {
            if (id.kind != "town" || r.size != id.size || r.seed != id.seed)
                fail("{}: --scene town --size {} --seed {} is not the world of this bake, which "
                     "was baked for {}",
                     bakeName, r.size, r.seed, describeIdentity(id));
            world = loadScene(r);
        } else {
            if (id.kind != "gltf")
                fail("{}: --scene {} is not the world of this bake, which was baked for {}",
                     bakeName, r.scene, describeIdentity(id));
            world = loadScene(r);
            const uint64_t hash = hashWorld(world);
            if (id.contentHash != 0 && hash != id.contentHash)
                fail("{}: --scene {} (hash {:016x}) is not the world of this bake, which was "
                     "baked for {}",
                     bakeName, r.scene, hash, describeIdentity(id));
        }
    } else {
        SceneSpec spec;
        if (id.kind == "town") {
            spec.scene = "town";
            spec.size = id.size;
            spec.seed = id.seed;
        } else {
            spec.scene = id.path;
        }
        world = loadScene(spec);
    }
    const uint64_t hash = hashWorld(world);
    if (id.contentHash != 0 && hash != id.contentHash)
        fail("{}: the world rebuilt from the bake's description ({}) hashes to {:016x}, not "
             "{:016x}: it changed since the bake; bake it again",
             bakeName, describeIdentity(id), hash, id.contentHash);
    return world;
}

} // namespace meridian::tools
