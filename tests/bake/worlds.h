// Hand-made worlds for the baker's tests: planes, boxes and streets whose answers are known.
#pragma once

#include "bake/baker.h"
#include "scene/raytrace.h"

#include <memory>

namespace meridian::bake::test {

// Adds a material; returns its index.
inline uint32_t addMaterial(World& w, vec3 albedo, bool doubleSided = false) {
    Material m;
    m.baseColor = vec4(albedo, 1.0f);
    m.doubleSided = doubleSided;
    w.materials.push_back(m);
    return uint32_t(w.materials.size() - 1);
}

// A quad a, b, c, d (counter-clockwise seen from the front) as its own mesh and instance.
inline void addQuad(World& w, vec3 a, vec3 b, vec3 c, vec3 d, uint32_t material) {
    Mesh m;
    m.positions = {a, b, c, d};
    vec3 n = glm::normalize(glm::cross(b - a, c - a));
    m.normals = {n, n, n, n};
    m.uvs = {vec2(0, 0), vec2(1, 0), vec2(1, 1), vec2(0, 1)};
    m.indices = {0, 1, 2, 0, 2, 3};
    m.material = material;
    w.meshes.push_back(m);
    Instance inst;
    inst.mesh = uint32_t(w.meshes.size() - 1);
    w.instances.push_back(inst);
}

// A horizontal square [-half, half]^2 at height z, facing up.
inline void addGround(World& w, float half, float z, uint32_t material) {
    addQuad(w, vec3(-half, -half, z), vec3(half, -half, z), vec3(half, half, z),
            vec3(-half, half, z), material);
}

// A closed box with outward-facing (single-sided) faces.
inline void addBox(World& w, vec3 lo, vec3 hi, uint32_t material) {
    vec3 p[8];
    for (int i = 0; i < 8; ++i)
        p[i] = vec3((i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z);
    addQuad(w, p[0], p[2], p[3], p[1], material); // bottom (-z)
    addQuad(w, p[4], p[5], p[7], p[6], material); // top (+z)
    addQuad(w, p[0], p[1], p[5], p[4], material); // -y
    addQuad(w, p[2], p[6], p[7], p[3], material); // +y
    addQuad(w, p[0], p[4], p[6], p[2], material); // -x
    addQuad(w, p[1], p[3], p[7], p[5], material); // +x
}

// Everything the baker needs, kept alive together.
struct TestScene {
    World world;
    std::unique_ptr<FlatScene> flat;
    std::unique_ptr<scene::RayScene> rays;
    std::unique_ptr<scene::NavMesh> navmesh;
    vec3 light{0, 0, 1};

    void build(bool withNavmesh = false) {
        flat = std::make_unique<FlatScene>(flatten(world));
        rays = std::make_unique<scene::RayScene>(*flat, &world);
        if (withNavmesh) navmesh = std::make_unique<scene::NavMesh>(scene::NavMesh::build(*flat));
    }
    BakeScene scene() const {
        BakeScene s;
        s.world = &world;
        s.flat = flat.get();
        s.rays = rays.get();
        s.navmesh = navmesh.get();
        vec3 l = light;
        s.lightDirection = [l](double) { return l; };
        return s;
    }
};

} // namespace meridian::bake::test
