// Rebuilding the world a bake belongs to. A bake file names its world (generator arguments, or
// the glTF file and its content hash: bake/bakefile.h WorldIdentity), so `--bake` alone is enough
// to render; a --scene that is not that world is refused.
#pragma once

#include "probes/bakefile.h"
#include "scene/scene.h"

#include <optional>
#include <string>

namespace meridian::tools {

// "town (size 200 m, seed 1)" or "glTF harbour.glb (hash 0123456789abcdef)".
std::string describeIdentity(const WorldIdentity& identity);

// The world of the bake. With `requested` (the command line's --scene/--size/--seed), that world
// is loaded and must be the bake's: same generator arguments, or a glTF whose content hash equals
// the bake's. Throws Error naming `bakeName` and both worlds otherwise, and when the rebuilt world
// no longer hashes to what the bake recorded (the generator or the file changed since).
World loadBakeWorld(const WorldIdentity& identity, const std::string& bakeName,
                    const std::optional<scene::SceneSpec>& requested = std::nullopt);

} // namespace meridian::tools
