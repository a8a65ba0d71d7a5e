// Making a world: the built-in harbour town or a glTF 2.0 file, chosen by a scene spec as the
// command line gives it (`--scene town|FILE --size M --seed N`).
#pragma once

#include "core/world.h"

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

namespace meridian::scene {

struct TownParams {
    uint32_t seed = 1;
    float size = 200.0f; // side of the square town in metres (sea included)
};

// The procedural Caribbean harbour town (scene/town.cpp). Byte-for-byte the same world for the
// same parameters on any machine.
World generateTown(const TownParams& params);

// Loads a .gltf or .glb (scene/gltf.cpp). Throws Error naming the file and what is wrong.
// Unsupported features are reported once each with logWarn.
World loadGltf(const std::filesystem::path& path);

// Loads a .gltf (JSON) or .glb (told apart by the "glTF" magic) held in memory; `nameForErrors`
// is what error messages name. Buffers and images must be embedded (data URIs or the GLB BIN
// chunk): external URIs are refused, so this never touches the file system (the fuzzer uses it).
World loadGltfFromMemory(std::span<const uint8_t> bytes, const std::string& nameForErrors);

// Writes the world as glTF 2.0 (.glb binary or .gltf with embedded buffers, by extension).
void saveGltf(const World& world, const std::filesystem::path& path);

struct SceneSpec {
    std::string scene = "town"; // "town" or a path to a .gltf/.glb file
    float size = 200.0f;        // town only
    uint32_t seed = 1;          // town only
};

// The world a spec names; identity and content hash filled in.
World loadScene(const SceneSpec& spec);

// The triangles of the ray cells (raytrace.h, kRayCellSize) that hold a triangle whose XY bounds
// overlap the rectangle [lo, hi] (closed): whole cells, so that the crop's ray scene is made of
// the whole world's cells. In their order, with their vertices compacted and their whole-world
// indices in `worldTriangle`; `bounds` stays the uncropped world's, so that the sector
// grid, the shadow lattice, the navmesh tiles and the map grids of a cropped world are the whole
// world's (docs/baker.md, "A shard's own world").
FlatScene cropFlatScene(const FlatScene& flat, vec2 lo, vec2 hi);

// FNV-1a 64 over the geometry, materials and lights (not over names), so a bake can tell whether
// it belongs to a world.
uint64_t hashWorld(const World& world);

} // namespace meridian::scene
