// Small worlds and synthetic bakes whose answers are known, for the render tests.
#pragma once

#include "bake/maps.h"
#include "core/world.h"
#include "probes/bakefile.h"
#include "render/frame.h"
#include "render/probe_atlas.h"
#include "render/probe_gi.h"
#include "scene/raytrace.h"
#include "scene/town.h"
#include "shaders/shared/basis.h"

#include <cmath>

namespace meridian::test {

// An axis-aligned box as 6 quads with outward normals, tangents and UVs.
inline Mesh boxMesh(vec3 lo, vec3 hi, uint32_t material) {
    Mesh m;
    m.material = material;
    auto quad = [&](vec3 o, vec3 u, vec3 v, vec3 n) {
        uint32_t base = uint32_t(m.positions.size());
        vec3 p[4] = {o, o + u, o + u + v, o + v};
        vec2 uv[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
        for (int i = 0; i < 4; ++i) {
            m.positions.push_back(p[i]);
            m.normals.push_back(n);
            m.tangents.push_back(vec4(glm::normalize(u), 1.0f));
            m.uvs.push_back(uv[i]);
        }
        // Counter-clockwise seen from the side the normal points to.
        if (glm::dot(glm::cross(u, v), n) > 0) {
            m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
        } else {
            m.indices.insert(m.indices.end(), {base, base + 2, base + 1, base, base + 3, base + 2});
        }
    };
    vec3 d = hi - lo;
    quad(lo, vec3(d.x, 0, 0), vec3(0, d.y, 0), vec3(0, 0, -1));
    quad(vec3(lo.x, lo.y, hi.z), vec3(d.x, 0, 0), vec3(0, d.y, 0), vec3(0, 0, 1));
    quad(lo, vec3(d.x, 0, 0), vec3(0, 0, d.z), vec3(0, -1, 0));
    quad(vec3(lo.x, hi.y, lo.z), vec3(d.x, 0, 0), vec3(0, 0, d.z), vec3(0, 1, 0));
    quad(lo, vec3(0, d.y, 0), vec3(0, 0, d.z), vec3(-1, 0, 0));
    quad(vec3(hi.x, lo.y, lo.z), vec3(0, d.y, 0), vec3(0, 0, d.z), vec3(1, 0, 0));
    return m;
}

// A flat square at z = 0, facing up.
inline Mesh planeMesh(float half, uint32_t material) {
    Mesh m;
    m.material = material;
    vec3 p[4] = {{-half, -half, 0}, {half, -half, 0}, {half, half, 0}, {-half, half, 0}};
    vec2 uv[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    for (int i = 0; i < 4; ++i) {
        m.positions.push_back(p[i]);
        m.normals.push_back(vec3(0, 0, 1));
        m.tangents.push_back(vec4(1, 0, 0, 1));
        m.uvs.push_back(uv[i]);
    }
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
}

inline Material greyMaterial(float albedo, const char* name) {
    Material m;
    m.name = name;
    m.baseColor = vec4(albedo, albedo, albedo, 1.0f);
    return m;
}

// The plane-and-wall scene of the radiometry test: a 400 m ground of albedo `ground` and a wall
// 0.5 m thick, 40 m long (along y) and 6 m high at x in [0, 0.5], of albedo `wall`.
inline World planeAndWall(float ground, float wall) {
    World w;
    w.materials = {greyMaterial(ground, "ground"), greyMaterial(wall, "wall")};
    w.meshes = {planeMesh(200.0f, 0),
                boxMesh(vec3(0.0f, -20.0f, 0.0f), vec3(0.5f, 20.0f, 6.0f), 1)};
    w.instances = {{0, mat4(1.0f)}, {1, mat4(1.0f)}};
    return w;
}

// A bake skeleton covering [origin, origin + sectors * N * spacing) with every probe baked at
// height z; `value(column, time)` gives each probe's 4 basis irradiances.
template <typename ValueFn, typename StateFn>
probes::Bake syntheticBake(vec2 origin, ivec2 sectors, uint32_t n, float spacing, ValueFn value,
                           StateFn state) {
    probes::Bake b;
    b.settings.sectorProbes = n;
    b.settings.spacing = spacing;
    b.grid.origin = origin;
    b.grid.sectorsX = uint32_t(sectors.x);
    b.grid.sectorsY = uint32_t(sectors.y);
    const uint32_t times = b.timeCount();
    for (int j = 0; j < sectors.y; ++j)
        for (int i = 0; i < sectors.x; ++i) {
            probes::Sector s;
            s.index = ivec2(i, j);
            s.texture.assign(probes::sectorTextureBytes(n, times), 0);
            s.probes.resize(size_t(n) * n);
            s.scales.assign(size_t(n) * n, 0.0f);
            for (uint32_t v = 0; v < n; ++v)
                for (uint32_t u = 0; u < n; ++u) {
                    ivec2 col(i * int(n) + int(u), j * int(n) + int(v));
                    probes::ProbeInfo& info = s.probes[size_t(v) * n + u];
                    info = state(col);
                    if (info.state == probes::ProbeState::Empty) continue;
                    std::vector<probes::ProbeIrradiance> values(times);
                    for (uint32_t t = 0; t < times; ++t) values[t] = value(col, t);
                    probes::encodeProbe(s, n, u, v, values.data(), times);
                }
            b.sectors.push_back(std::move(s));
        }
    return b;
}

// Gives every sector of a bake its sky sets (SKYS): `sky(column)` the 4 basis values of each
// non-empty probe.
template <typename SkyFn>
void addSkySets(probes::Bake& b, SkyFn sky) {
    const uint32_t n = b.settings.sectorProbes;
    for (probes::Sector& s : b.sectors) {
        s.skyScales.assign(size_t(n) * n, 0.0f);
        s.skyTexture.assign(probes::skyTextureBytes(n), 0);
        for (uint32_t v = 0; v < n; ++v)
            for (uint32_t u = 0; u < n; ++u) {
                if (s.probes[size_t(v) * n + u].state == probes::ProbeState::Empty) continue;
                const ivec2 col(s.index.x * int(n) + int(u), s.index.y * int(n) + int(v));
                probes::encodeProbeSky(s, n, u, v, sky(col));
            }
    }
}

// A synthetic bake over a town (16 x 16 probes of 2 m per sector): probes 1.5 m above the
// street, holding the irradiance of a ground of albedo 0.35 lit by each baked hour's main light
// (view factor (1 - b.z) / 2, as in the radiometry test), slightly warm. The images it gives test
// the renderer alone and do not move when the baker changes. The world identity is filled in.
inline probes::Bake townSyntheticBake(const scene::Town& town) {
    const scene::TownInfo& info = town.info;
    const uint32_t n = 16;
    const float spacing = 2.0f;
    const int sectors = int(std::ceil(2.0f * info.halfSize / (float(n) * spacing)));
    probes::BakeSettings defaults;
    std::vector<vec3> lightDirs;
    for (float h : defaults.times) lightDirs.push_back(mainLight(town.world.location, h).direction);
    const vec2 origin(-info.halfSize, -info.halfSize);
    probes::Bake b = syntheticBake(
        origin, ivec2(sectors), n, spacing,
        [&](ivec2, uint32_t t) {
            probes::ProbeIrradiance p;
            const float lz = std::max(lightDirs[t].z, 0.0f);
            for (int k = 0; k < 4; ++k)
                p.basis[size_t(k)] = vec3(1.0f, 0.93f, 0.82f) *
                                     (0.35f * lz * (1.0f - shared::basisDirection(k).z) * 0.5f);
            return p;
        },
        [&](ivec2 col) {
            probes::ProbeInfo pi;
            pi.state = probes::ProbeState::Baked;
            const float y = origin.y + (float(col.y) + 0.5f) * spacing;
            pi.z = info.groundHeight(y) + 1.5f;
            return pi;
        });
    b.world = town.world.identity;
    b.location = town.world.location;
    return b;
}

// Puts the 5 x 5 sectors around `camera` into the atlas the way the streamer does
// (runtime/streamer.h), and returns the slot tags.
inline render::SlotTags residentWindow(render::ProbeAtlas& atlas, const probes::Bake& b,
                                       vec3 camera) {
    render::SlotTags tags;
    const float size = b.sectorSize();
    const ivec2 c(int(std::floor((camera.x - b.grid.origin.x) / size)),
                  int(std::floor((camera.y - b.grid.origin.y) / size)));
    for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
            const ivec2 s = c + ivec2(dx, dy);
            const int slot = shared::probeSlotOfSector(s);
            const int entry = b.findSector(s);
            tags[size_t(slot)].sector = s;
            if (entry < 0) {
                render::clearSlot(atlas, slot);
                tags[size_t(slot)].state = shared::kSlotEmpty;
            } else {
                render::uploadSector(atlas, slot, b.sectors[size_t(entry)]);
                tags[size_t(slot)].state = shared::kSlotLoaded;
            }
        }
    return tags;
}

// A FrameRenderer over `world` (flattened into `flat`) with the world maps as the baker makes
// them (bake::buildWorldMaps over the world's rays, alpha-masked surfaces cut out, as
// `meridian bake` builds its RayScene), its probe atlas sized for a bake of `probesPerSide`
// probes a sector side and `times` baked hours.
inline render::FrameRenderer frameRenderer(gfx::Context& ctx, const World& world,
                                           const FlatScene& flat, uint32_t probesPerSide,
                                           uint32_t times,
                                           const render::FrameSettings& settings = {},
                                           uint32_t probeLayers = 1) {
    const scene::RayScene rays(flat, &world);
    return render::FrameRenderer(ctx, world, flat, bake::buildWorldMaps(rays, flat.bounds),
                                 probesPerSide, times, settings, probeLayers);
}

// Renders `frames` frames of one view in a row with nothing read back between them (a
// read-back's barriers would order what it reads), so that what a test reads afterwards comes
// from a frame that followed others: a hazard between one frame and the next (a target, history
// or buffer that a frame writes and the next reads or rewrites) is reported by synchronization
// validation, which fails the test (gfx/testing.h). Every frame test renders at least 3 frames.
inline void renderFrames(render::FrameRenderer& renderer, const render::Camera& camera,
                         VkExtent2D extent, const render::FrameLighting& lighting,
                         const shared::ProbeGiConstants& probes, int frames = 3) {
    for (int f = 0; f < frames; ++f) renderer.render(camera, extent, lighting, probes);
}

} // namespace meridian::test
