// The two-level test courtyard (scene/courtyard.h). Plan, in metres (+X east, +Y north):
//
//   y 44 +--------------------------------------------+--------+--------+
//        |  building A (roof at 8 m)                  | street |        |
//   y 34 +--------------------------------------------+        |   B    |
//        |  arcade at 0 m, gallery at 4 m, roof at 8 m|=bridge=| terrace|
//   y 28 +-----------------------------------+ramp+---+  (4 m) | at 4 m |
//        |                                   |    |   |        +--------+ y 20
//        |   court   +--room--+              |    |   |        |
//        |           |  door  |              +----+   |        |
//   y  0 +-----------+--------+-----------------------+--------+--------+
//       x 0                                          44       52       60
//
// Solids go 0.5 m below the ground, so the ground inside them is inside a closed mesh.
#include "scene/courtyard.h"

#include <array>

namespace meridian::scene {

namespace {

constexpr float kBelow = -0.5f;  // where solids start, under the ground
constexpr float kGallery = 4.0f; // the upper level's floor
constexpr float kSlab = 0.3f;    // floor and roof slab thickness
constexpr float kRoof = 8.0f;

class Builder {
  public:
    explicit Builder(World& w) : w_(w) {}

    uint32_t material(const char* name, vec3 albedo) {
        Material m;
        m.name = name;
        m.baseColor = vec4(albedo, 1.0f);
        m.roughness = 0.9f;
        w_.materials.push_back(m);
        Mesh mesh;
        mesh.name = name;
        mesh.material = uint32_t(w_.materials.size() - 1);
        w_.meshes.push_back(mesh);
        return uint32_t(w_.meshes.size() - 1);
    }

    // The planar convex quad a, b, c, d, counter-clockwise seen from its front.
    void quad(uint32_t mesh, vec3 a, vec3 b, vec3 c, vec3 d) {
        Mesh& m = w_.meshes[mesh];
        const uint32_t base = uint32_t(m.positions.size());
        const vec3 n = glm::normalize(glm::cross(b - a, c - a));
        const vec3 t = glm::normalize(b - a);
        // UVs in metres along the quad's edges, so a texture would tile at 1 m.
        const vec3 bt = glm::cross(n, t);
        for (vec3 p : {a, b, c, d}) {
            m.positions.push_back(p);
            m.normals.push_back(n);
            m.tangents.push_back(vec4(t, 1.0f));
            m.uvs.push_back(vec2(glm::dot(p - a, t), glm::dot(p - a, bt)));
        }
        for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(base + i);
    }

    // A closed box with outward faces.
    void box(uint32_t mesh, vec3 lo, vec3 hi) {
        std::array<vec3, 8> p;
        for (int i = 0; i < 8; ++i)
            p[size_t(i)] =
                vec3((i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z);
        quad(mesh, p[0], p[2], p[3], p[1]); // bottom (-z)
        quad(mesh, p[4], p[5], p[7], p[6]); // top (+z)
        quad(mesh, p[0], p[1], p[5], p[4]); // -y
        quad(mesh, p[2], p[6], p[7], p[3]); // +y
        quad(mesh, p[0], p[4], p[6], p[2]); // -x
        quad(mesh, p[1], p[3], p[7], p[5]); // +x
        solids.push_back(Aabb{lo, hi});
    }

    // A closed wedge over [x0, x1] x [y0, y1]: its top rises from the ground at y0 to `rise` at
    // y1; the sides go down to kBelow.
    void ramp(uint32_t mesh, float x0, float x1, float y0, float y1, float rise) {
        const vec3 a(x0, y0, 0), b(x1, y0, 0), c(x1, y1, rise), d(x0, y1, rise);
        const vec3 a0(x0, y0, kBelow), b0(x1, y0, kBelow), c0(x1, y1, kBelow), d0(x0, y1, kBelow);
        quad(mesh, a, b, c, d);     // the slope, facing up and south
        quad(mesh, a0, d0, c0, b0); // bottom
        quad(mesh, a0, b0, b, a);   // south end
        quad(mesh, c0, d0, d, c);   // north end
        quad(mesh, a0, a, d, d0);   // west side
        quad(mesh, b0, c0, c, b);   // east side
    }

    std::vector<Aabb> solids;

  private:
    World& w_;
};

} // namespace

Courtyard generateCourtyard(const CourtyardParams& params) {
    Courtyard out;
    World& w = out.world;
    CourtyardInfo& info = out.info;
    Builder b(w);
    const uint32_t ground = b.material("ground", vec3(0.45f, 0.44f, 0.42f));
    const uint32_t stone = b.material("stone", vec3(0.70f, 0.60f, 0.45f));
    const uint32_t roof = b.material("roof", vec3(0.60f, 0.30f, 0.20f));
    const uint32_t wood = b.material("wood", vec3(0.50f, 0.35f, 0.20f));

    // The ground: one plane over the whole world.
    b.quad(ground, vec3(0, 0, 0), vec3(60, 0, 0), vec3(60, 44, 0), vec3(0, 44, 0));

    // Building A, the gallery's floor slab and its roof slab (flush with A's roof).
    b.box(stone, vec3(0, 34, kBelow), vec3(44, 44, kRoof));
    b.box(stone, vec3(0, 28, kGallery - kSlab), vec3(44, 34, kGallery));
    b.box(roof, vec3(0, 28, kRoof - kSlab), vec3(44, 34, kRoof));
    // Pillars 0.6 m square every 6 m, on the ground and on the gallery; each reaches 0.1 m into
    // the slab above it (no coincident faces). Their centres sit on probe columns of a 2 m grid
    // from the origin on purpose: those probes are inside geometry and must be replaced.
    for (int i = 0; i < 7; ++i) {
        const float x = 3.0f + 6.0f * float(i);
        b.box(stone, vec3(x - 0.3f, 28.7f, kBelow), vec3(x + 0.3f, 29.3f, kGallery - kSlab + 0.1f));
        b.box(stone, vec3(x - 0.3f, 28.7f, kGallery - 0.1f),
              vec3(x + 0.3f, 29.3f, kRoof - kSlab + 0.1f));
    }
    // The ramp up to the gallery (4 m over 10 m: 21.8 degrees, under the 45 degree limit).
    if (params.ramp) {
        b.ramp(stone, 40.0f, 43.0f, 18.0f, 28.0f, kGallery);
        info.rampFootprint = Aabb{vec3(40, 18, 0), vec3(43, 28, kGallery)};
    }
    // Building B, whose flat top is a terrace, and the bridge from the gallery to it over the
    // street.
    b.box(stone, vec3(52, 20, kBelow), vec3(60, 44, kGallery));
    b.box(wood, vec3(44, 28.5f, kGallery - kSlab), vec3(52, 32.5f, kGallery));
    // The room: 0.3 m walls round [4, 14] x [4, 12], 3 m high, a roof slab, and a door 2.4 m wide
    // and 2.4 m high in the north wall.
    const float wallTop = 3.0f;
    b.box(stone, vec3(3.7f, 3.7f, kBelow), vec3(14.3f, 4.0f, wallTop));
    b.box(stone, vec3(3.7f, 12.0f, kBelow), vec3(8.0f, 12.3f, wallTop));
    b.box(stone, vec3(10.4f, 12.0f, kBelow), vec3(14.3f, 12.3f, wallTop));
    b.box(stone, vec3(8.0f, 12.0f, 2.4f), vec3(10.4f, 12.3f, wallTop));
    b.box(stone, vec3(3.7f, 4.0f, kBelow), vec3(4.0f, 12.0f, wallTop));
    b.box(stone, vec3(14.0f, 4.0f, kBelow), vec3(14.3f, 12.0f, wallTop));
    b.box(roof, vec3(3.7f, 3.7f, wallTop), vec3(14.3f, 12.3f, wallTop + kSlab));

    // Every mesh is already in world space: one instance each.
    for (uint32_t m = 0; m < w.meshes.size(); ++m) w.instances.push_back({m, mat4(1.0f)});
    info.spawn = vec3(20.0f, 14.0f, 0.0f);
    w.spawns.push_back({"meridian_spawn_court", info.spawn});

    info.solids = b.solids;
    info.bounds = w.bounds();
    info.court = {"court", vec2(0, 0), vec2(44, 28), 0.0f, 1e30f};
    info.arcade = {"arcade", vec2(0, 28), vec2(44, 34), 0.0f, kGallery - kSlab};
    info.gallery = {"gallery", vec2(0, 28), vec2(44, 34), kGallery, kRoof - kSlab};
    info.bridge = {"bridge", vec2(44, 28.5f), vec2(52, 32.5f), kGallery, 1e30f};
    info.street = {"street", vec2(44, 28.5f), vec2(52, 32.5f), 0.0f, kGallery - kSlab};
    info.terrace = {"terrace", vec2(52, 20), vec2(60, 44), kGallery, 1e30f};
    info.room = {"room", vec2(4, 4), vec2(14, 12), 0.0f, wallTop};
    info.roof = {"roof", vec2(0, 28), vec2(44, 44), kRoof, 1e30f};
    info.roomRoof = {"room roof", vec2(3.7f, 3.7f), vec2(14.3f, 12.3f), wallTop + kSlab, 1e30f};
    info.door = Aabb{vec3(8.0f, 12.0f, 0.0f), vec3(10.4f, 12.3f, 2.4f)};
    return out;
}

} // namespace meridian::scene
