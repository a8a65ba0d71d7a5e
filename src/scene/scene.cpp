// Choosing a world from a scene spec, and the content hash that ties a bake to its world.
#include "scene/scene.h"

#include "scene/raytrace.h"

#include "core/error.h"
#include "core/file.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <set>

namespace meridian::scene {

namespace {

// Feeds FNV-1a 64 (core/file.h) with values in a fixed little-endian byte order, so the hash does
// not depend on the machine's byte order or on struct padding.
class Hasher {
  public:
    void u32(uint32_t v) {
        for (int i = 0; i < 4; ++i) buffer_.push_back(static_cast<uint8_t>(v >> (8 * i)));
        if (buffer_.size() >= 1u << 16) flush();
    }
    void f32(float v) {
        uint32_t bits;
        std::memcpy(&bits, &v, sizeof bits);
        u32(bits);
    }
    void vec(const float* v, int n) {
        for (int i = 0; i < n; ++i) f32(v[i]);
    }
    void bytes(const std::vector<uint8_t>& data) {
        flush();
        hash_ = fnv1a64(data, hash_);
    }
    uint64_t finish() {
        flush();
        return hash_;
    }

  private:
    void flush() {
        hash_ = fnv1a64(buffer_, hash_);
        buffer_.clear();
    }
    std::vector<uint8_t> buffer_;
    uint64_t hash_ = 0xcbf29ce484222325ull;
};

std::string lowercase(std::string s) {
    for (char& c : s)
        if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    return s;
}

} // namespace

uint64_t hashWorld(const World& world) {
    // Order: meshes (material, positions, normals, tangents, uvs, indices), instances, materials,
    // textures, lights, sea, spawn points. Counts precede each array so that moving data between
    // arrays changes the hash. Names and the identity are not hashed.
    Hasher h;
    h.u32(static_cast<uint32_t>(world.meshes.size()));
    for (const Mesh& m : world.meshes) {
        h.u32(m.material);
        h.u32(static_cast<uint32_t>(m.positions.size()));
        for (const vec3& p : m.positions) h.vec(&p.x, 3);
        h.u32(static_cast<uint32_t>(m.normals.size()));
        for (const vec3& n : m.normals) h.vec(&n.x, 3);
        h.u32(static_cast<uint32_t>(m.tangents.size()));
        for (const vec4& t : m.tangents) h.vec(&t.x, 4);
        h.u32(static_cast<uint32_t>(m.uvs.size()));
        for (const vec2& uv : m.uvs) h.vec(&uv.x, 2);
        h.u32(static_cast<uint32_t>(m.indices.size()));
        for (uint32_t i : m.indices) h.u32(i);
    }
    h.u32(static_cast<uint32_t>(world.instances.size()));
    for (const Instance& inst : world.instances) {
        h.u32(inst.mesh);
        h.vec(glm::value_ptr(inst.transform), 16);
    }
    h.u32(static_cast<uint32_t>(world.materials.size()));
    for (const Material& m : world.materials) {
        h.vec(&m.baseColor.x, 4);
        h.u32(static_cast<uint32_t>(m.baseColorTexture));
        h.u32(static_cast<uint32_t>(m.normalTexture));
        h.u32(static_cast<uint32_t>(m.metallicRoughnessTexture));
        h.f32(m.normalScale);
        h.f32(m.roughness);
        h.f32(m.metallic);
        h.vec(&m.emissive.x, 3);
        h.f32(m.emissiveStrength);
        h.u32(static_cast<uint32_t>(m.emissiveTexture));
        h.u32(m.doubleSided ? 1u : 0u);
    }
    h.u32(static_cast<uint32_t>(world.textures.size()));
    for (const Texture& t : world.textures) {
        h.u32(t.width);
        h.u32(t.height);
        h.u32(t.srgb ? 1u : 0u);
        h.u32(static_cast<uint32_t>(t.rgba.size()));
        h.bytes(t.rgba);
    }
    h.u32(static_cast<uint32_t>(world.lights.size()));
    for (const Light& l : world.lights) {
        h.u32(static_cast<uint32_t>(l.type));
        h.vec(&l.position.x, 3);
        h.vec(&l.direction.x, 3);
        h.vec(&l.color.x, 3);
        h.f32(l.intensity);
        h.f32(l.range);
        h.f32(l.innerConeAngle);
        h.f32(l.outerConeAngle);
        h.u32(l.nightOnly ? 1u : 0u);
    }
    h.f32(world.seaLevel);
    h.u32(world.hasSea ? 1u : 0u);
    // Alpha cut-outs, likewise only when a material has one (the town has none).
    uint32_t masked = 0;
    for (const Material& m : world.materials) masked += m.alphaCutoff > 0.0f ? 1u : 0u;
    if (masked > 0) {
        h.u32(masked);
        for (const Material& m : world.materials) h.f32(m.alphaCutoff);
    }
    // Spawn points decide where navmesh placement puts probes. Hashed only when there are some,
    // so the hash of a world without them (the town) is what it was before they existed.
    if (!world.spawns.empty()) {
        h.u32(static_cast<uint32_t>(world.spawns.size()));
        for (const SpawnPoint& s : world.spawns) h.vec(&s.position.x, 3);
    }
    return h.finish();
}

World loadScene(const SceneSpec& spec) {
    if (spec.scene == "town") return generateTown(TownParams{spec.seed, spec.size});
    const std::filesystem::path path(spec.scene);
    const std::string ext = lowercase(path.extension().string());
    if (ext != ".gltf" && ext != ".glb")
        fail("{}: not 'town' and not a .gltf/.glb file", spec.scene);
    World world = loadGltf(path);
    world.identity.kind = "gltf";
    world.identity.path = spec.scene;
    world.identity.contentHash = hashWorld(world);
    return world;
}

FlatScene cropFlatScene(const FlatScene& flat, vec2 lo, vec2 hi) {
    FlatScene out;
    out.bounds = flat.bounds;
    const bool normals = !flat.normals.empty(), tangents = !flat.tangents.empty(),
               uvs = !flat.uvs.empty(), materials = !flat.triangleMaterial.empty();
    // The cells (raytrace.h) that any triangle overlapping the rectangle belongs to: the crop
    // keeps them whole, so its ray scene holds the whole world's BVHs of those cells.
    const size_t triangles = flat.indices.size() / 3;
    std::vector<ivec2> cell(triangles);
    std::set<std::pair<int, int>> kept;
    for (size_t t = 0; t < triangles; ++t) {
        cell[t] = rayCell(flat, t);
        vec2 mn(INFINITY), mx(-INFINITY);
        for (int k = 0; k < 3; ++k) {
            const vec3& p = flat.positions[flat.indices[t * 3 + size_t(k)]];
            mn = glm::min(mn, vec2(p));
            mx = glm::max(mx, vec2(p));
        }
        if (!(mx.x < lo.x || mn.x > hi.x || mx.y < lo.y || mn.y > hi.y))
            kept.insert({cell[t].x, cell[t].y});
    }
    std::vector<uint32_t> remap(flat.positions.size(), UINT32_MAX);
    for (size_t t = 0; t < triangles; ++t) {
        if (!kept.count({cell[t].x, cell[t].y})) continue;
        for (int k = 0; k < 3; ++k) {
            const uint32_t v = flat.indices[t * 3 + size_t(k)];
            if (remap[v] == UINT32_MAX) {
                remap[v] = uint32_t(out.positions.size());
                out.positions.push_back(flat.positions[v]);
                if (normals) out.normals.push_back(flat.normals[v]);
                if (tangents) out.tangents.push_back(flat.tangents[v]);
                if (uvs) out.uvs.push_back(flat.uvs[v]);
            }
            out.indices.push_back(remap[v]);
        }
        if (materials) out.triangleMaterial.push_back(flat.triangleMaterial[t]);
        out.worldTriangle.push_back(flat.worldTriangle.empty() ? uint32_t(t)
                                                               : flat.worldTriangle[t]);
    }
    return out;
}

} // namespace meridian::scene
