#include "render/probe_gi_reference.h"

#include "core/error.h"

#include <cmath>
#include <cstring>

namespace meridian::render {

ProbeAtlasImage::ProbeAtlasImage(uint32_t n, uint32_t timeCount)
    : probesPerSide(n), times(timeCount) {
    irradiance.assign(size_t(irradianceWidth()) * irradianceHeight() * 4, 0);
    info.assign(size_t(infoSide()) * infoSide() * 2, 0.0f);
}

void ProbeAtlasImage::uploadSector(int slot, const probes::Sector& sector) {
    const uint32_t n = probesPerSide;
    if (slot < 0 || slot >= 25) fail("probe atlas: slot {} is outside 0..24", slot);
    if (sector.texture.size() != probes::sectorTextureBytes(n, times) ||
        sector.probes.size() != size_t(n) * n)
        fail("probe atlas: sector ({}, {}) is not sized for {} probes per side and {} times",
             sector.index.x, sector.index.y, n, times);
    const uint32_t rowBytes = probes::sectorTextureWidth(n) * 4;
    for (uint32_t y = 0; y < probes::sectorTextureHeight(n, times); ++y) {
        // Row y of the sector texture is time * N + v: the atlas keeps the same order.
        ivec2 t = shared::probeAtlasTexel(slot, 0, 0, 0, 0, int(n), int(times));
        size_t dst = (size_t(t.y) + y) * irradianceWidth() * 4 + size_t(t.x) * 4;
        std::memcpy(&irradiance[dst], &sector.texture[size_t(y) * rowBytes], rowBytes);
    }
    for (uint32_t v = 0; v < n; ++v)
        for (uint32_t u = 0; u < n; ++u) {
            const probes::ProbeInfo& p = sector.probes[size_t(v) * n + u];
            ivec2 t = shared::probeInfoTexel(slot, int(u), int(v), int(n));
            float* dst = &info[(size_t(t.y) * infoSide() + size_t(t.x)) * 2];
            dst[0] = p.z;
            dst[1] = p.state == probes::ProbeState::Empty ? 0.0f : 1.0f;
        }
}

void ProbeAtlasImage::clearSlot(int slot) {
    const uint32_t n = probesPerSide;
    if (slot < 0 || slot >= 25) fail("probe atlas: slot {} is outside 0..24", slot);
    const uint32_t rowBytes = probes::sectorTextureWidth(n) * 4;
    for (uint32_t y = 0; y < probes::sectorTextureHeight(n, times); ++y) {
        ivec2 t = shared::probeAtlasTexel(slot, 0, 0, 0, 0, int(n), int(times));
        size_t dst = (size_t(t.y) + y) * irradianceWidth() * 4 + size_t(t.x) * 4;
        std::memset(&irradiance[dst], 0, rowBytes);
    }
    for (uint32_t v = 0; v < n; ++v)
        for (uint32_t u = 0; u < n; ++u) {
            ivec2 t = shared::probeInfoTexel(slot, int(u), int(v), int(n));
            float* dst = &info[(size_t(t.y) * infoSide() + size_t(t.x)) * 2];
            dst[0] = 0.0f;
            dst[1] = 0.0f;
        }
}

namespace {

vec4 fetchUnorm(const ProbeAtlasImage& atlas, ivec2 t) {
    const uint8_t* px = &atlas.irradiance[(size_t(t.y) * atlas.irradianceWidth() + t.x) * 4];
    // UNORM8 -> float as the Vulkan spec converts it (section "Conversion from Normalized Fixed-
    // Point to Floating-Point"): c / 255.
    return vec4(px[0], px[1], px[2], px[3]) / 255.0f;
}

} // namespace

// Mirrors probeGi() in shaders/lighting.frag.glsl line for line.
vec3 evaluateProbeIrradiance(const ProbeAtlasImage& atlas, const shared::ProbeGiConstants& c,
                             vec3 p, vec3 n) {
    using namespace shared;
    const vec3 neutral = vec3(c.neutral);
    if (c.fade.w < 0.5f) return neutral;
    const int nProbes = c.sizes.x;
    const int times = c.sizes.y;
    const vec2 g = probeGridCoord(vec2(p), vec2(c.grid), c.grid.z);
    const ivec2 g0 = ivec2(int(std::floor(g.x)), int(std::floor(g.y)));
    const vec2 f = g - vec2(g0);
    vec4 sumR(0.0f), sumG(0.0f), sumB(0.0f);
    float sumW = 0.0f;
    for (int k = 0; k < 4; ++k) {
        const ivec2 col = g0 + ivec2(k & 1, k >> 1);
        const ivec2 sector = ivec2(probeFloorDiv(col.x, nProbes), probeFloorDiv(col.y, nProbes));
        const int slot = probeSlotOfSector(sector);
        const ivec4 tag = c.slotTag[slot];
        if (tag.z != kSlotLoaded || tag.x != sector.x || tag.y != sector.y) continue;
        const int u = col.x - sector.x * nProbes;
        const int v = col.y - sector.y * nProbes;
        const ivec2 it = probeInfoTexel(slot, u, v, nProbes);
        const float* inf = &atlas.info[(size_t(it.y) * atlas.infoSide() + it.x) * 2];
        if (inf[1] < 0.5f) continue;
        const float w = probeBilinearWeight(k, f) *
                        probeHeightWeight(p.z, inf[0], c.blend.y, c.blend.z, c.blend.w);
        if (w <= 0.0f) continue;
        const vec4 r = probeBlendChannel(
            fetchUnorm(atlas, probeAtlasTexel(slot, u, v, 0, c.sizes.z, nProbes, times)),
            fetchUnorm(atlas, probeAtlasTexel(slot, u, v, 0, c.sizes.w, nProbes, times)),
            c.blend.x);
        const vec4 gch = probeBlendChannel(
            fetchUnorm(atlas, probeAtlasTexel(slot, u, v, 1, c.sizes.z, nProbes, times)),
            fetchUnorm(atlas, probeAtlasTexel(slot, u, v, 1, c.sizes.w, nProbes, times)),
            c.blend.x);
        const vec4 b = probeBlendChannel(
            fetchUnorm(atlas, probeAtlasTexel(slot, u, v, 2, c.sizes.z, nProbes, times)),
            fetchUnorm(atlas, probeAtlasTexel(slot, u, v, 2, c.sizes.w, nProbes, times)),
            c.blend.x);
        sumR += w * r;
        sumG += w * gch;
        sumB += w * b;
        sumW += w;
    }
    const vec3 e = probeReconstruct(n, sumR, sumG, sumB, sumW);
    const float fade = probeDistanceFade(vec2(p), vec2(c.camera), c.fade.x, c.fade.y);
    return probeFadeToNeutral(e, sumW, c.fade.z, fade, neutral);
}

vec3 evaluateProbeGi(const ProbeAtlasImage& atlas, const shared::ProbeGiConstants& c, vec3 p,
                     vec3 n, vec3 albedo) {
    return shared::probeIndirectRadiance(evaluateProbeIrradiance(atlas, c, p, n), vec3(c.light),
                                         albedo);
}

} // namespace meridian::render
