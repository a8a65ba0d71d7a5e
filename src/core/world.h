// The world model that the baker and the renderer read (docs/design.md): plain data, made by
// src/scene/. Units metres, axes +X east, +Y north, +Z up. glTF's Y-up is converted on load.
#pragma once

#include "core/math.h"
#include "core/sun.h"

#include <cstdint>
#include <string>
#include <vector>

namespace meridian {

// An 8-bit RGBA texture. Base-colour and emissive textures hold sRGB values, normal and
// metallic-roughness textures linear values (glTF 2.0 convention).
struct Texture {
    std::string name;
    uint32_t width = 0;
    uint32_t height = 0;
    bool srgb = true;
    std::vector<uint8_t> rgba; // width * height * 4, rows top to bottom
};

// Metallic-roughness material (glTF 2.0). Texture indices are into World::textures, -1 for none.
struct Material {
    std::string name;
    vec4 baseColor{0.8f, 0.8f, 0.8f, 1.0f}; // linear RGB + alpha
    int baseColorTexture = -1;
    int normalTexture = -1;
    int metallicRoughnessTexture = -1;
    float normalScale = 1.0f;
    float roughness = 0.8f;
    float metallic = 0.0f;
    vec3 emissive{0.0f};           // linear RGB factor
    float emissiveStrength = 1.0f; // KHR_materials_emissive_strength
    int emissiveTexture = -1;
    bool doubleSided = false;
    // Alpha cut-out (glTF alphaMode MASK): a surface point is there only where baseColor.a times
    // the base-colour texture's alpha is at least this (shaders/shared/alpha.h). 0 = opaque.
    // BLEND loads as MASK at 0.5 (docs/gltf.md).
    float alphaCutoff = 0.0f;
};

// Indexed triangles in the mesh's local frame; one material per mesh.
struct Mesh {
    std::string name;
    std::vector<vec3> positions;
    std::vector<vec3> normals;     // unit length, one per position
    std::vector<vec4> tangents;    // xyz tangent, w bitangent sign (glTF); one per position
    std::vector<vec2> uvs;         // one per position
    std::vector<uint32_t> indices; // 3 per triangle, counter-clockwise seen from the front
    uint32_t material = 0;
};

struct Instance {
    uint32_t mesh = 0;
    mat4 transform{1.0f}; // local to world
};

// Punctual lights (KHR_lights_punctual). Intensity in candela; colour linear RGB.
struct Light {
    enum class Type : uint32_t { Point = 0, Spot = 1 };
    Type type = Type::Point;
    vec3 position{0.0f};
    vec3 direction{0.0f, 0.0f, -1.0f}; // spot: the direction the light shines in
    vec3 color{1.0f};
    float intensity = 10.0f;
    float range = 0.0f;               // 0 = infinite
    float innerConeAngle = 0.0f;      // radians
    float outerConeAngle = 0.785398f; // radians
    bool nightOnly = true;            // lanterns and windows: lit from dusk to dawn
};

// A place where people start walking (glTF nodes named `meridian_spawn...` or with extras
// {"meridian": "spawn"}, docs/gltf.md): navmesh placement keeps the regions that hold one.
struct SpawnPoint {
    std::string name;
    vec3 position{0.0f}; // world space
};

// What a world is, so a bake file can name it and the renderer can rebuild it.
struct WorldIdentity {
    std::string kind = "town"; // "town" (generated) or "gltf"
    uint32_t seed = 1;         // town
    float size = 200.0f;       // town: side of the square in metres
    std::string path;          // gltf: the file as given
    uint64_t contentHash = 0;  // FNV-1a 64 of the geometry and materials (scene/hash.h)
};

struct World {
    std::vector<Mesh> meshes;
    std::vector<Material> materials;
    std::vector<Texture> textures;
    std::vector<Instance> instances;
    std::vector<Light> lights;
    float seaLevel = 0.0f; // height of the sea surface (z), if the world has a sea
    bool hasSea = false;
    std::vector<SpawnPoint> spawns; // seeds of the walkable regions (docs/navmesh.md)
    GeoLocation location;           // where and when on Earth the world is (sun and moon path)
    WorldIdentity identity;

    // World-space bounds of all instances.
    Aabb bounds() const;
    size_t triangleCount() const;
};

// All instances flattened into world-space triangles, for ray tracing and rasterization.
struct FlatScene {
    std::vector<vec3> positions; // world space
    std::vector<vec3> normals;   // world space, unit
    std::vector<vec4> tangents;  // world space
    std::vector<vec2> uvs;
    std::vector<uint32_t> indices;          // 3 per triangle
    std::vector<uint32_t> triangleMaterial; // one per triangle, into World::materials
    // Empty for a whole world; in a crop (scene::cropFlatScene), each triangle's index in the
    // whole world's flattening, so that a ray query breaks ties the way the whole world does.
    std::vector<uint32_t> worldTriangle;
    Aabb bounds;
};

FlatScene flatten(const World& world);

// Base colour (linear RGB) of a material at a UV, texture included (sRGB decoded, bilinear, wrap).
vec3 sampleBaseColor(const World& world, uint32_t material, vec2 uv);

// Whether an alpha-masked material's surface is there at a UV: baseColor.a times the base-colour
// texture's alpha (bilinear, wrap) against Material::alphaCutoff (shaders/shared/alpha.h). Always
// true for opaque materials and for materials out of range.
bool alphaCovers(const World& world, uint32_t material, vec2 uv);

} // namespace meridian
