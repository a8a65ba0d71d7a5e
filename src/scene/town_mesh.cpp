// The town must be byte-for-byte reproducible: forbid fused multiply-add contraction, which clang
// applies by default where the target has FMA (GCC's ISO mode, which we build in, keeps it off).
// The pragma comes before the includes so that it covers glm's inline functions too.
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#endif

#include "scene/town_mesh.h"

#include <cmath>

namespace meridian::scene::town {

namespace {
constexpr float kSqrtHalf = 0.70710678118654752f;

// Twice the triangle area below this (m²) counts as degenerate.
constexpr float kMinDoubleArea = 1e-6f;

// World-scale UVs (1 unit per metre) projected on the plane of the face's dominant axis, oriented
// so that u runs to the right and v upwards as seen from the front (no mirrored textures).
vec2 projectUv(vec3 p, vec3 n) {
    const float ax = std::fabs(n.x), ay = std::fabs(n.y), az = std::fabs(n.z);
    if (az >= ax && az >= ay) return vec2(p.x, n.z >= 0.0f ? p.y : -p.y);
    if (ax >= ay) return vec2(n.x >= 0.0f ? p.y : -p.y, p.z);
    return vec2(n.y >= 0.0f ? -p.x : p.x, p.z);
}
} // namespace

const std::array<vec2, 8> kOctagon = {
    vec2(1.0f, 0.0f),  vec2(kSqrtHalf, kSqrtHalf),   vec2(0.0f, 1.0f),  vec2(-kSqrtHalf, kSqrtHalf),
    vec2(-1.0f, 0.0f), vec2(-kSqrtHalf, -kSqrtHalf), vec2(0.0f, -1.0f), vec2(kSqrtHalf, -kSqrtHalf),
};

MeshBuilder::MeshBuilder(size_t materialCount) : meshes_(materialCount) {
    for (size_t i = 0; i < materialCount; ++i) meshes_[i].material = static_cast<uint32_t>(i);
}

void MeshBuilder::emitFace(Mesh& mesh, const vec3* p, int count, vec3 n) {
    const uint32_t base = static_cast<uint32_t>(mesh.positions.size());
    vec2 uv[4];
    for (int i = 0; i < count; ++i) uv[i] = projectUv(p[i], n);
    // Tangent from the UV gradient of the first triangle (Lengyel, "Computing Tangent Space Basis
    // Vectors for an Arbitrary Mesh", 2001), Gram-Schmidt against the normal; w is the handedness.
    const vec3 e1 = p[1] - p[0], e2 = p[2] - p[0];
    const vec2 d1 = uv[1] - uv[0], d2 = uv[2] - uv[0];
    const float det = d1.x * d2.y - d2.x * d1.y;
    vec3 t = (e1 * d2.y - e2 * d1.y) / det;
    const vec3 b = (e2 * d1.x - e1 * d2.x) / det;
    t = glm::normalize(t - n * glm::dot(n, t));
    const float w = glm::dot(glm::cross(n, t), b) < 0.0f ? -1.0f : 1.0f;
    for (int i = 0; i < count; ++i) {
        mesh.positions.push_back(p[i]);
        mesh.normals.push_back(n);
        mesh.tangents.push_back(vec4(t, w));
        mesh.uvs.push_back(uv[i]);
    }
    mesh.indices.insert(mesh.indices.end(), {base, base + 1, base + 2});
    if (count == 4) mesh.indices.insert(mesh.indices.end(), {base, base + 2, base + 3});
}

void MeshBuilder::tri(uint32_t material, vec3 a, vec3 b, vec3 c) {
    const vec3 cr = glm::cross(b - a, c - a);
    const float len = glm::length(cr);
    if (!(len >= kMinDoubleArea)) return;
    const vec3 p[3] = {a, b, c};
    emitFace(meshes_[material], p, 3, cr / len);
}

void MeshBuilder::quad(uint32_t material, vec3 a, vec3 b, vec3 c, vec3 d) {
    const vec3 c1 = glm::cross(b - a, c - a), c2 = glm::cross(c - a, d - a);
    const float l1 = glm::length(c1), l2 = glm::length(c2);
    if (l1 >= kMinDoubleArea && l2 >= kMinDoubleArea && glm::dot(c1 / l1, c2 / l2) > 0.999999f) {
        const vec3 p[4] = {a, b, c, d};
        emitFace(meshes_[material], p, 4, c1 / l1);
        return;
    }
    tri(material, a, b, c);
    tri(material, a, c, d);
}

void MeshBuilder::box(uint32_t material, vec3 lo, vec3 hi, uint32_t faces) {
    hexahedron(material,
               {vec3(lo.x, lo.y, lo.z), vec3(hi.x, lo.y, lo.z), vec3(hi.x, hi.y, lo.z),
                vec3(lo.x, hi.y, lo.z), vec3(lo.x, lo.y, hi.z), vec3(hi.x, lo.y, hi.z),
                vec3(hi.x, hi.y, hi.z), vec3(lo.x, hi.y, hi.z)},
               faces);
}

void MeshBuilder::hexahedron(uint32_t material, const std::array<vec3, 8>& c, uint32_t faces) {
    if (faces & kBottom) quad(material, c[0], c[3], c[2], c[1]);
    if (faces & kTop) quad(material, c[4], c[5], c[6], c[7]);
    if (faces & kSouth) quad(material, c[0], c[1], c[5], c[4]);
    if (faces & kEast) quad(material, c[1], c[2], c[6], c[5]);
    if (faces & kNorth) quad(material, c[2], c[3], c[7], c[6]);
    if (faces & kWest) quad(material, c[3], c[0], c[4], c[7]);
}

void MeshBuilder::slab(uint32_t material, const std::array<vec3, 4>& top, float thickness) {
    const vec3 down(0.0f, 0.0f, thickness);
    hexahedron(material, {top[0] - down, top[1] - down, top[2] - down, top[3] - down, top[0],
                          top[1], top[2], top[3]});
}

void MeshBuilder::frustum(uint32_t material, vec3 c0, float r0, vec3 c1, float r1, bool bottomCap,
                          bool topCap, uint32_t topMaterial) {
    std::array<vec3, 8> lo, hi;
    for (int k = 0; k < 8; ++k) {
        lo[k] = c0 + vec3(kOctagon[k] * r0, 0.0f);
        hi[k] = c1 + vec3(kOctagon[k] * r1, 0.0f);
    }
    for (int k = 0; k < 8; ++k) {
        const int k1 = (k + 1) & 7;
        quad(material, lo[k], lo[k1], hi[k1], hi[k]);
    }
    for (int k = 1; k + 1 < 8; ++k) {
        if (topCap) tri(topMaterial, hi[0], hi[k], hi[k + 1]);
        if (bottomCap) tri(material, lo[0], lo[k + 1], lo[k]);
    }
}

void MeshBuilder::tiledRectZ(uint32_t material, float x0, float y0, float x1, float y1, float z,
                             bool up, float tile) {
    const int nx = std::max(1, static_cast<int>((x1 - x0) / tile + 0.999f));
    const int ny = std::max(1, static_cast<int>((y1 - y0) / tile + 0.999f));
    for (int j = 0; j < ny; ++j) {
        const float ya = j == 0 ? y0 : y0 + (y1 - y0) * float(j) / float(ny);
        const float yb = j + 1 == ny ? y1 : y0 + (y1 - y0) * float(j + 1) / float(ny);
        for (int i = 0; i < nx; ++i) {
            const float xa = i == 0 ? x0 : x0 + (x1 - x0) * float(i) / float(nx);
            const float xb = i + 1 == nx ? x1 : x0 + (x1 - x0) * float(i + 1) / float(nx);
            if (up)
                quad(material, vec3(xa, ya, z), vec3(xb, ya, z), vec3(xb, yb, z), vec3(xa, yb, z));
            else
                quad(material, vec3(xa, ya, z), vec3(xa, yb, z), vec3(xb, yb, z), vec3(xb, ya, z));
        }
    }
}

size_t MeshBuilder::triangleCount() const {
    size_t n = 0;
    for (const Mesh& m : meshes_) n += m.indices.size() / 3;
    return n;
}

void MeshBuilder::moveInto(World& world) {
    for (Mesh& mesh : meshes_) {
        if (mesh.indices.empty()) continue;
        mesh.name = world.materials[mesh.material].name;
        world.instances.push_back({static_cast<uint32_t>(world.meshes.size()), mat4(1.0f)});
        world.meshes.push_back(std::move(mesh));
    }
    meshes_.clear();
}

} // namespace meridian::scene::town
