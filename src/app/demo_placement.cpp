#include "app/demo_placement.h"

#include "app/demo_images.h"
#include "bake/stages.h"
#include "core/error.h"
#include "scene/heightfield.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace meridian::app {

namespace {

// Okabe & Ito's colour-blind-safe palette ("Color Universal Design", 2008).
constexpr Rgba8 kGridColour{0, 114, 178, 255};      // blue
constexpr Rgba8 kKeptColour{0, 158, 115, 255};      // bluish green
constexpr Rgba8 kTrimmedColour{213, 94, 0, 255};    // vermillion
constexpr Rgba8 kReplacedColour{240, 228, 66, 255}; // yellow
constexpr Rgba8 kOutline{0, 0, 0, 255};

void disc(Image8& img, float cx, float cy, float radius, Rgba8 colour) {
    const int x0 = int(std::floor(cx - radius)), x1 = int(std::ceil(cx + radius));
    const int y0 = int(std::floor(cy - radius)), y1 = int(std::ceil(cy + radius));
    for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
            const float dx = float(x) + 0.5f - cx, dy = float(y) + 0.5f - cy;
            if (dx * dx + dy * dy <= radius * radius) fillRect(img, x, y, 1, 1, colour);
        }
}

// A dot with a thin dark rim, so it stays visible on light and dark ground alike.
void dot(Image8& img, vec2 p, float radius, Rgba8 colour) {
    disc(img, p.x, p.y, radius + 0.6f, kOutline);
    disc(img, p.x, p.y, radius, colour);
}

void line(Image8& img, vec2 a, vec2 b, Rgba8 colour) {
    const int steps = std::max(1, int(std::ceil(glm::length(b - a) * 2.0f)));
    for (int i = 0; i <= steps; ++i) {
        const vec2 p = glm::mix(a, b, float(i) / float(steps));
        fillRect(img, int(std::floor(p.x)), int(std::floor(p.y)), 1, 1, colour);
    }
}

// The height field hill-shaded in grey (light from the north-west, 45° up: the cartographic
// convention), higher ground lighter, the sea blue. Image row 0 is the north edge.
Image8 drawGround(const World& world, const HeightField& field) {
    Image8 img = makeImage8(field.width, field.height);
    float lo = 1e30f, hi = -1e30f;
    for (float z : field.heights)
        if (z > field.minZ) {
            lo = std::min(lo, z);
            hi = std::max(hi, z);
        }
    const float range = hi > lo ? hi - lo : 1.0f;
    const vec3 light = glm::normalize(vec3(-1.0f, 1.0f, std::sqrt(2.0f)));
    for (int y = 0; y < int(field.height); ++y)
        for (int x = 0; x < int(field.width); ++x) {
            uint8_t* px = img.pixel(uint32_t(x), field.height - 1 - uint32_t(y));
            const float z = field.at(x, y);
            if (z <= field.minZ) {
                px[0] = px[1] = px[2] = 20;
                continue;
            }
            const float dzdx = (field.at(x + 1, y) - field.at(x - 1, y)) / (2.0f * field.texelSize);
            const float dzdy = (field.at(x, y + 1) - field.at(x, y - 1)) / (2.0f * field.texelSize);
            const vec3 n = glm::normalize(vec3(-dzdx, -dzdy, 1.0f));
            const float shade = 0.45f + 0.55f * std::max(0.0f, glm::dot(n, light));
            if (world.hasSea && z <= world.seaLevel + 0.05f) {
                px[0] = 28;
                px[1] = 48;
                px[2] = uint8_t(std::lround(80 + 30 * shade));
                continue;
            }
            const float grey = (0.45f + 0.45f * (z - lo) / range) * shade;
            px[0] = px[1] = px[2] = uint8_t(std::lround(std::clamp(grey, 0.0f, 1.0f) * 255.0f));
        }
    return img;
}

struct LegendEntry {
    Rgba8 colour;
    std::string text;
};

// Draws legend rows (a dot and its text) from (x, y) downwards; returns the height used.
int drawLegend(Image8& img, int x, int y, const std::vector<LegendEntry>& entries, int scale) {
    const int row = 10 * scale + 4;
    for (size_t i = 0; i < entries.size(); ++i) {
        const int ry = y + int(i) * row;
        dot(img, vec2(float(x) + 4.0f * scale, float(ry) + 3.5f * scale), 2.5f * scale,
            entries[i].colour);
        drawText(img, x + 10 * scale, ry, entries[i].text, {235, 235, 235, 255}, scale);
    }
    return int(entries.size()) * row;
}

} // namespace

PlacementMap drawPlacementMap(const DemoWorld& world, const probes::Bake& bake, int panelSize) {
    const Aabb bounds = world.flat->bounds;
    if (!bounds.valid()) fail("placement map: the world is empty");
    const vec2 size = glm::max(vec2(bounds.extent()), vec2(1.0f));
    const float ppm = float(panelSize) / std::max(size.x, size.y); // pixels per metre
    const HeightField field =
        scene::buildHeightField(*world.rays, vec2(bounds.min), size, 1.0f / ppm);

    // Grid placement over the same sector grid: every column's candidate probe.
    probes::BakeSettings gridSettings = bake.settings;
    gridSettings.placement = probes::Placement::Grid;
    bake::BakeScene scene;
    scene.world = &world.town.world;
    scene.flat = world.flat.get();
    scene.rays = world.rays.get();
    const bake::detail::PlacementResult grid =
        bake::detail::placeProbes(scene, gridSettings, bake.grid, nullptr);

    PlacementMap out;
    PlacementCounts& c = out.counts;
    c.grid = grid.probes.size();

    const Image8 ground = drawGround(world.town.world, field);
    Image8 left = ground, right = ground;
    auto toPixel = [&](vec3 p) {
        return vec2((p.x - bounds.min.x) * ppm, (bounds.max.y - p.y) * ppm);
    };
    const float spacingPx = bake.settings.spacing * ppm;
    // Dots of a quarter of the spacing (with their rim) leave half the ground visible between them.
    const float radius = std::clamp(0.22f * spacingPx, 0.8f, 4.0f);

    const int n = int(bake.settings.sectorProbes);
    auto stateOf = [&](ivec2 column, const probes::ProbeInfo** info) {
        const ivec2 sector(column.x / n, column.y / n);
        const int s = bake.findSector(sector);
        if (s < 0) return probes::ProbeState::Empty;
        const probes::Sector& sec = bake.sectors[size_t(s)];
        *info = &sec.probes[size_t(column.y % n) * n + size_t(column.x % n)];
        return (*info)->state;
    };

    std::vector<std::pair<vec2, vec2>> links;
    for (const bake::detail::PlacedProbe& p : grid.probes) {
        const vec2 px = toPixel(p.position);
        disc(left, px.x, px.y, radius, kGridColour);
        const probes::ProbeInfo* info = nullptr;
        switch (stateOf(p.column, &info)) {
        case probes::ProbeState::Baked:
            ++c.kept;
            dot(right, px, radius, kKeptColour);
            break;
        case probes::ProbeState::Replaced: {
            ++c.replaced;
            const ivec2 src = p.column + ivec2(info->linkDx, info->linkDy);
            const vec3 to = probes::columnPosition(bake, src, info->z);
            links.emplace_back(px, toPixel(to));
            break;
        }
        case probes::ProbeState::Empty:
            ++c.trimmed;
            disc(right, px.x, px.y, std::max(0.8f, radius * 0.55f), kTrimmedColour);
            break;
        }
    }
    // Replaced probes on top, with a line to the neighbour whose data they copy.
    for (const auto& [from, to] : links) {
        line(right, from, to, kOutline);
        dot(right, from, radius + 0.5f, kReplacedColour);
    }

    // Layout: two panels with a title band above and a legend band below.
    const int scale = panelSize >= 400 ? 2 : 1;
    const int gap = 12;
    const int titleH = 12 * scale + 8;
    const int legendH = 3 * (10 * scale + 4) + 10;
    const uint32_t width = left.width * 2 + uint32_t(gap) * 3;
    const uint32_t height = uint32_t(titleH) + left.height + uint32_t(legendH) + uint32_t(gap);
    Image8 sheet = makeImage8(width, height, {30, 30, 30, 255});
    const int x0 = gap, x1 = gap * 2 + int(left.width);
    drawText(sheet, x0, 6, fmt::format("grid placement: {} probes", c.grid), {255, 255, 255, 255},
             scale);
    drawText(sheet, x1, 6,
             fmt::format("{} placement: {} probes",
                         bake.settings.placement == probes::Placement::Navmesh ? "navmesh" : "grid",
                         c.kept + c.replaced),
             {255, 255, 255, 255}, scale);
    blit(sheet, left, x0, titleH);
    blit(sheet, right, x1, titleH);
    const int ly = titleH + int(left.height) + 8;
    drawLegend(sheet, x0, ly,
               {{kGridColour, fmt::format("grid probe ({})", c.grid)}, {{28, 48, 95, 255}, "sea"}},
               scale);
    drawLegend(sheet, x1, ly,
               {{kKeptColour, fmt::format("kept: over the navmesh ({})", c.kept)},
                {kTrimmedColour, fmt::format("trimmed: off the navmesh ({})", c.trimmed)},
                {kReplacedColour, fmt::format("replaced: collided ({})", c.replaced)}},
               scale);
    out.image = std::move(sheet);
    return out;
}

} // namespace meridian::app
