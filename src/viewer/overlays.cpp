// The viewer's debug overlays over the frame: probes, sectors, the picked probe and the froxel
// slice (viewer_internal.h, docs/viewer.md).
#include "viewer/viewer_internal.h"

#include "core/colour.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

namespace meridian::viewer::detail {

bool project(const View& v, vec3 p, vec2* screen, float* w) {
    const vec4 c = v.viewProj * vec4(p, 1.0f);
    if (c.w < 0.05f) return false;
    *screen = vec2((c.x / c.w * 0.5f + 0.5f) * v.size.x, (c.y / c.w * 0.5f + 0.5f) * v.size.y);
    *w = c.w;
    return true;
}

// A world segment clipped to the near plane (w > 0.05) and drawn.
void drawSegment(ImDrawList* dl, const View& v, vec3 a, vec3 b, ImU32 colour, float thickness) {
    vec4 ca = v.viewProj * vec4(a, 1.0f), cb = v.viewProj * vec4(b, 1.0f);
    const float eps = 0.05f;
    if (ca.w < eps && cb.w < eps) return;
    if (ca.w < eps) ca = glm::mix(ca, cb, (eps - ca.w) / (cb.w - ca.w));
    if (cb.w < eps) cb = glm::mix(cb, ca, (eps - cb.w) / (ca.w - cb.w));
    auto toScreen = [&](vec4 c) {
        return ImVec2((c.x / c.w * 0.5f + 0.5f) * v.size.x, (c.y / c.w * 0.5f + 0.5f) * v.size.y);
    };
    dl->AddLine(toScreen(ca), toScreen(cb), colour, thickness);
}

// A sector's box (XY rectangle, scene height range) against the frustum in clip space: outside
// when all 8 corners lie beyond one clip plane.
bool boxVisible(const View& v, vec3 lo, vec3 hi) {
    std::array<vec4, 8> c;
    for (int i = 0; i < 8; ++i)
        c[size_t(i)] =
            v.viewProj * vec4(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z, 1);
    auto allOut = [&](auto outside) { return std::all_of(c.begin(), c.end(), outside); };
    return !(
        allOut([](vec4 p) { return p.x < -p.w; }) || allOut([](vec4 p) { return p.x > p.w; }) ||
        allOut([](vec4 p) { return p.y < -p.w; }) || allOut([](vec4 p) { return p.y > p.w; }) ||
        allOut([](vec4 p) { return p.z < 0.0f; }) || allOut([](vec4 p) { return p.z > p.w; }));
}

// The froxel slice: one depth slice of the fog's froxel volume (render::readFogSlice, read back
// after the frame finished), drawn over the screen region each froxel covers (the volume is
// camera-aligned: froxel (x, y) spans the screen's uv [x, x + 1) / width, like fog apply reads
// it). Large grids are drawn every `step` froxels so the overlay stays a few thousand quads.
void Viewer::drawFroxelSlice(const View& view) {
    const render::FogPass& fog = gpu_.renderer->frame().fog();
    if (!showFroxels_ || !fog.settings.enabled || !fog.integrated.image) return;
    const render::FogVolume volume =
        froxelQuantity_ == 2 ? render::FogVolume::Density : render::FogVolume::Integrated;
    const ImageF slice = render::readFogSlice(gpu_.renderer->frame().context(), fog, volume,
                                              uint32_t(std::max(froxelSlice_, 0)));
    float densityMax = 1e-6f;
    if (froxelQuantity_ == 2)
        for (size_t i = 0; i < slice.rgba.size(); i += 4)
            densityMax = std::max(densityMax, slice.rgba[i]);
    ImDrawList* dl = ImGui::GetBackgroundDrawList();
    const uint32_t step =
        std::max(1u, uint32_t(std::ceil(std::sqrt(float(slice.width * slice.height) / 6000.0f))));
    const float sx = view.size.x / float(slice.width), sy = view.size.y / float(slice.height);
    const auto byte = [](float v) { return int(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f); };
    const int alpha = byte(froxelOpacity_);
    for (uint32_t y = 0; y < slice.height; y += step)
        for (uint32_t x = 0; x < slice.width; x += step) {
            const float* f = slice.pixel(x, y);
            ImU32 c;
            if (froxelQuantity_ == 0) { // radiance, Reinhard-compressed for display
                const float k = 4.0f;
                c = IM_COL32(byte(k * f[0] / (1.0f + k * f[0])), byte(k * f[1] / (1.0f + k * f[1])),
                             byte(k * f[2] / (1.0f + k * f[2])), alpha);
            } else if (froxelQuantity_ == 1) {
                c = IM_COL32(byte(f[3]), byte(f[3]), byte(f[3]), alpha);
            } else {
                const int d = byte(f[0] / densityMax);
                c = IM_COL32(d, d, 255 - d / 2, alpha);
            }
            dl->AddRectFilled(ImVec2(float(x) * sx, float(y) * sy),
                              ImVec2(float(std::min(x + step, slice.width)) * sx,
                                     float(std::min(y + step, slice.height)) * sy),
                              c);
        }
}

void Viewer::drawOverlays(const View& view) {
    drawFroxelSlice(view);
    ImDrawList* dl = ImGui::GetBackgroundDrawList();
    const probes::Bake& b = *source_->bake();
    const auto& streamer = gpu_.renderer->runtime().streamer();
    const Aabb bounds = gpu_.renderer->frame().sceneBounds();
    const float ground = bounds.min.z;
    const float size = b.sectorSize();
    if (showSectors_ && streamer.hasCenter()) {
        const int half = runtime::kWindowSide / 2;
        for (int dy = -half; dy <= half; ++dy)
            for (int dx = -half; dx <= half; ++dx) {
                const ivec2 s = streamer.centerSector() + ivec2(dx, dy);
                const vec2 lo = b.grid.origin + vec2(s) * size, hi = lo + vec2(size);
                const bool sel = s == selected_;
                const ImU32 c = sel ? IM_COL32(255, 230, 0, 255) : IM_COL32(80, 200, 255, 160);
                const float t = sel ? 2.5f : 1.0f;
                drawSegment(dl, view, vec3(lo.x, lo.y, ground), vec3(hi.x, lo.y, ground), c, t);
                drawSegment(dl, view, vec3(hi.x, lo.y, ground), vec3(hi.x, hi.y, ground), c, t);
                drawSegment(dl, view, vec3(hi.x, hi.y, ground), vec3(lo.x, hi.y, ground), c, t);
                drawSegment(dl, view, vec3(lo.x, hi.y, ground), vec3(lo.x, lo.y, ground), c, t);
            }
    }
    picked_.reset();
    plot_.reset(); // the panel plots the probe picked below, if any
    if (!showProbes_) return;
    const ImVec2 mouse = ImGui::GetIO().MousePos;
    float bestW = 1e30f;
    const uint32_t n = b.settings.sectorProbes;
    // The irradiance overlay: each probe in the false colour of its value at the hour shown,
    // de-normalized by the frame's main light, on the report's scale (light.cpp).
    const LogScale* scale = showIrradiance_ ? &overlayScale() : nullptr;
    const vec3 light =
        scale ? probeLightAt(*gpu_.renderer, b.location, preset_, hour_) : vec3(0.0f);
    for (const runtime::Slot& slot : streamer.slots()) {
        if (slot.state != runtime::SlotState::Loaded) continue;
        const int at = b.findSector(slot.sector);
        if (at < 0) continue;
        const probes::Sector& sector = b.sectors[size_t(at)];
        for (uint32_t v = 0; v < n; ++v)
            for (uint32_t u = 0; u < n; ++u) {
                const probes::ProbeInfo& p = sector.probes[v * n + u];
                const ivec2 column = sector.index * int(n) + ivec2(int(u), int(v));
                // Trimmed columns store no height: drawn at the world's lowest ground level.
                const bool trimmed = p.state == probes::ProbeState::Empty;
                const vec3 pos = probes::columnPosition(
                    b, column, trimmed ? ground + b.settings.probeHeight : p.z);
                vec2 sp;
                float w = 0.0f;
                if (!project(view, pos, &sp, &w)) continue;
                if (sp.x < -20 || sp.y < -20 || sp.x > view.size.x + 20 || sp.y > view.size.y + 20)
                    continue;
                const float radius = std::clamp(0.2f * view.focalPx / w, 1.5f, 12.0f);
                ImU32 c = trimmed                                   ? IM_COL32(230, 60, 60, 150)
                          : p.state == probes::ProbeState::Replaced ? IM_COL32(255, 160, 0, 255)
                                                                    : IM_COL32(60, 220, 90, 255);
                if (trimmed) {
                    dl->AddCircle(ImVec2(sp.x, sp.y), radius * 0.6f, c);
                    continue;
                }
                if (scale) {
                    const probes::ProbeIrradiance e = probes::probeAtHour(b, sector, u, v, hour_);
                    const float value = luminance(e.basis[size_t(irradianceBasis_)] * light);
                    dl->AddCircleFilled(ImVec2(sp.x, sp.y), radius * 1.5f,
                                        falseColour((*scale)(value)));
                } else {
                    // A "sphere": a filled disc with a highlight, sized by distance.
                    dl->AddCircleFilled(ImVec2(sp.x, sp.y), radius, c);
                    dl->AddCircleFilled(ImVec2(sp.x - radius * 0.3f, sp.y - radius * 0.3f),
                                        radius * 0.35f, IM_COL32(255, 255, 255, 120));
                }
                const float dx = mouse.x - sp.x, dy = mouse.y - sp.y;
                if (dx * dx + dy * dy <= (radius + 4) * (radius + 4) && w < bestW) {
                    bestW = w;
                    picked_ = probes::nearestProbe(b, pos);
                }
            }
    }
    if (picked_ && picked_->sector >= 0) {
        vec2 sp;
        float w = 0.0f;
        if (project(view, picked_->position, &sp, &w))
            dl->AddCircle(ImVec2(sp.x, sp.y), std::clamp(0.2f * view.focalPx / w, 1.5f, 12.0f) + 3,
                          IM_COL32(255, 255, 255, 255), 0, 2.0f);
        if (ImGui::IsMouseClicked(ImGuiMouseButton_Left) && !ImGui::GetIO().WantCaptureMouse)
            selected_ = picked_->sectorIndex;
    }
}

} // namespace meridian::viewer::detail
