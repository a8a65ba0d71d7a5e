// Geometry primitives for the procedural town (scene/town.cpp): flat-shaded faces with world-scale
// UVs and tangents, collected into one mesh per material. Everything here is plain IEEE arithmetic
// (+ - * / sqrt), no libm trigonometry, so the same inputs give the same bytes on any machine.
#pragma once

#include "core/world.h"

#include <array>
#include <cstdint>
#include <vector>

namespace meridian::scene::town {

// Faces of an axis-aligned box or a hexahedron, for masks: bit i set = face i emitted.
enum BoxFace : uint32_t {
    kWest = 1u << 0,   // -X
    kEast = 1u << 1,   // +X
    kSouth = 1u << 2,  // -Y
    kNorth = 1u << 3,  // +Y
    kBottom = 1u << 4, // -Z
    kTop = 1u << 5,    // +Z
    kAllFaces = 63u,
};

// Unit directions at multiples of 45 degrees, counter-clockwise from +X (exact constants instead of
// std::cos/std::sin, whose last bit differs between math libraries).
extern const std::array<vec2, 8> kOctagon;

class MeshBuilder {
  public:
    explicit MeshBuilder(size_t materialCount);

    // One triangle, counter-clockwise seen from the front. Degenerate triangles (twice the area
    // below 1e-6 m²) are dropped, so callers may pass collapsed corners (a hip roof on a square).
    void tri(uint32_t material, vec3 a, vec3 b, vec3 c);
    // A quad a-b-c-d, counter-clockwise seen from the front. Planar quads share four vertices;
    // a warped quad is emitted as two triangles with their own normals.
    void quad(uint32_t material, vec3 a, vec3 b, vec3 c, vec3 d);
    // An axis-aligned box [lo, hi] with outward faces; `faces` selects which are emitted.
    void box(uint32_t material, vec3 lo, vec3 hi, uint32_t faces = kAllFaces);
    // A convex hexahedron: c[0..3] the bottom corners counter-clockwise seen from above, c[4..7]
    // the top corners in the same order (c[4] above c[0], ...). Face bits as for box().
    void hexahedron(uint32_t material, const std::array<vec3, 8>& c, uint32_t faces = kAllFaces);
    // A slab under the quad top[0..3] (counter-clockwise from above), `thickness` thick downwards.
    void slab(uint32_t material, const std::array<vec3, 4>& top, float thickness);
    // An octagonal frustum between the discs (c0, r0) and (c1, r1), both horizontal; caps optional,
    // the top cap in its own material (water in a fountain basin).
    void frustum(uint32_t material, vec3 c0, float r0, vec3 c1, float r1, bool bottomCap,
                 bool topCap, uint32_t topMaterial);
    // A horizontal rectangle [x0,x1]x[y0,y1] at height z facing up (or down), tiled into squares
    // of at most `tile` metres so no triangle is huge.
    void tiledRectZ(uint32_t material, float x0, float y0, float x1, float y1, float z, bool up,
                    float tile);

    size_t triangleCount() const;
    // Moves the meshes into the world: one Mesh per material that has triangles, one Instance
    // with the identity transform per mesh, in material order.
    void moveInto(World& world);

  private:
    void emitFace(Mesh& mesh, const vec3* p, int count, vec3 normal);
    std::vector<Mesh> meshes_;
};

} // namespace meridian::scene::town
