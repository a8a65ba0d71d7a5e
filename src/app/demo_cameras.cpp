#include "app/demo_cameras.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>

namespace meridian::app {

using scene::RayHit;
using scene::RayScene;
using scene::TownInfo;

namespace {

constexpr float kEyeHeight = 1.7f; // metres above the ground: a standing person's eye

float xyArea(const Aabb& b) {
    return (b.max.x - b.min.x) * (b.max.y - b.min.y);
}
vec2 xyCenter(const Aabb& b) {
    return 0.5f * (vec2(b.min) + vec2(b.max));
}
bool insideXY(const Aabb& b, vec2 p, float margin = 0.0f) {
    return p.x >= b.min.x - margin && p.x <= b.max.x + margin && p.y >= b.min.y - margin &&
           p.y <= b.max.y + margin;
}

// Free distance from `p` along the horizontal direction `d`, capped.
float freeRun(const RayScene& rays, vec3 p, vec3 d, float cap) {
    const RayHit hit = rays.intersect(p, d, 0.0f, cap);
    return hit.hit() ? hit.t : cap;
}

// The ground under (x, y): the highest surface, when it faces up.
std::optional<float> groundAt(const RayScene& rays, const Aabb& bounds, vec2 xy) {
    const vec3 from(xy.x, xy.y, bounds.max.z + 5.0f);
    const RayHit hit = rays.intersect(from, vec3(0.0f, 0.0f, -1.0f));
    if (!hit.hit() || hit.geometricNormal.z < 0.9f) return std::nullopt;
    return from.z - hit.t;
}

struct StreetView {
    vec3 eye{0.0f};
    vec3 dir{0.0f};
    float score = -1.0f;
};

// The longest straight run along a street: standing on open ground at street level, with walls
// close on both sides all along the first stretch of the view (a street, not a square or the quay).
StreetView findStreet(const DemoWorld& world) {
    const TownInfo& info = world.town.info;
    const RayScene& rays = *world.rays;
    const Aabb& bounds = world.flat->bounds;
    const float h = info.halfSize;
    const vec3 dirs[4] = {{0, 1, 0}, {0, -1, 0}, {1, 0, 0}, {-1, 0, 0}};
    StreetView best;
    for (float y = info.quayNorthY + 6.0f; y <= h - 6.0f; y += 1.0f) {
        for (float x = -h + 6.0f; x <= h - 6.0f; x += 1.0f) {
            const vec2 xy(x, y);
            bool blocked = false;
            for (const Aabb& b : info.buildings) blocked |= insideXY(b, xy, 0.5f);
            for (const Aabb& b : info.plazas) blocked |= insideXY(b, xy, 2.0f);
            for (const Aabb& b : info.closedCourtyards) blocked |= insideXY(b, xy);
            for (const Aabb& b : info.overhangs) blocked |= insideXY(b, xy, 0.5f);
            if (blocked) continue;
            const std::optional<float> ground = groundAt(rays, bounds, xy);
            if (!ground || std::abs(*ground - info.groundHeight(y)) > 0.6f) continue;
            const vec3 eye(x, y, *ground + kEyeHeight);
            for (const vec3& d : dirs) {
                const float run = freeRun(rays, eye, d, 120.0f);
                if (run < 30.0f) continue;
                const vec3 side(-d.y, d.x, 0.0f);
                bool street = true;
                float asymmetry = 0.0f;
                for (float along : {0.0f, 8.0f, 16.0f, 24.0f}) {
                    const vec3 p = eye + d * along;
                    const float l = freeRun(rays, p, side, 30.0f);
                    const float r = freeRun(rays, p, -side, 30.0f);
                    street &= l >= 1.5f && r >= 1.5f && l + r <= 14.0f;
                    asymmetry += std::abs(l - r);
                }
                if (!street) continue;
                // Long views score; standing in the middle of the street breaks ties; looking
                // down towards the harbour (-Y) is preferred, since the sea closes the view.
                const float score =
                    std::min(run, 100.0f) - 0.25f * asymmetry + (d.y < 0 ? 5.0f : 0);
                if (score > best.score) best = {eye, d, score};
            }
        }
    }
    return best;
}

} // namespace

std::vector<DemoCamera> chooseCameras(const DemoWorld& world) {
    const TownInfo& info = world.town.info;
    const Aabb& bounds = world.flat->bounds;
    const float h = info.halfSize;
    std::vector<DemoCamera> cams;

    // Street level.
    const StreetView street = findStreet(world);
    {
        DemoCamera c;
        c.name = "street";
        if (street.score >= 0.0f) {
            c.camera.position = street.eye;
            c.camera.target = street.eye + street.dir * 30.0f + vec3(0.0f, 0.0f, 1.5f);
            c.description = fmt::format("street level, at ({:.0f}, {:.0f}) looking {}",
                                        street.eye.x, street.eye.y,
                                        street.dir.y > 0.5f    ? "north"
                                        : street.dir.y < -0.5f ? "south"
                                        : street.dir.x > 0.5f  ? "east"
                                                               : "west");
        } else {
            // No street found (a very small town): eye height on the quay, looking along it.
            const float y = 0.5f * (info.shoreY + info.quayNorthY);
            c.camera.position = vec3(-0.8f * h, y, info.quayHeight + kEyeHeight);
            c.camera.target = vec3(0.0f, y + 2.0f, info.quayHeight + kEyeHeight + 1.0f);
            c.description = "street level on the quay, looking east";
        }
        c.camera.fovYDegrees = 60.0f;
        cams.push_back(c);
    }

    // Plaza: from one end, 3 m up, along its longer axis and across it, so the open square, the
    // fountain and the facades around it all show.
    if (!info.plazas.empty()) {
        const Aabb plaza =
            *std::max_element(info.plazas.begin(), info.plazas.end(),
                              [](const Aabb& a, const Aabb& b) { return xyArea(a) < xyArea(b); });
        const vec2 lo(plaza.min), size = vec2(plaza.max) - vec2(plaza.min);
        // In plaza coordinates (u along the longer side, v across): stand at u = 4%, v = 75%,
        // look at u = 70%, v = 40%.
        const bool alongX = size.x >= size.y;
        auto at = [&](float u, float v) {
            return alongX ? lo + size * vec2(u, v) : lo + size * vec2(v, u);
        };
        DemoCamera c;
        c.name = "plaza";
        c.camera.position = vec3(at(0.04f, 0.75f), plaza.max.z + 3.0f);
        c.camera.target = vec3(at(0.7f, 0.4f), plaza.max.z + 1.5f);
        c.camera.fovYDegrees = 60.0f;
        c.description = fmt::format("plaza, {:.0f} x {:.0f} m, from its {} end", size.x, size.y,
                                    alongX ? "west" : "south");
        cams.push_back(c);
    }

    // Harbour: from the end of the pier nearest the middle, back at the quay and the town.
    {
        DemoCamera c;
        c.name = "harbour";
        if (!info.piers.empty()) {
            const Aabb pier = *std::min_element(
                info.piers.begin(), info.piers.end(), [](const Aabb& a, const Aabb& b) {
                    return std::abs(xyCenter(a).x) < std::abs(xyCenter(b).x);
                });
            const vec2 end(xyCenter(pier).x, pier.min.y + 1.0f);
            c.camera.position = vec3(end, pier.max.z + kEyeHeight + 0.5f);
            c.camera.target =
                vec3(end.x - 0.25f * h, info.quayNorthY + 0.15f * h, info.quayHeight + 4.0f);
            c.description = "harbour, from the end of a pier back at the quay";
        } else {
            c.camera.position = vec3(0.0f, info.shoreY - 10.0f, info.quayHeight + 3.0f);
            c.camera.target = vec3(-0.3f * h, info.quayNorthY + 10.0f, info.quayHeight + 3.0f);
            c.description = "harbour, from the water back at the quay";
        }
        c.camera.fovYDegrees = 60.0f;
        cams.push_back(c);
    }

    // High view: above the sea front, down over the roofs. Kept close enough that the probes
    // streamed around the camera light most of the picture.
    {
        DemoCamera c;
        c.name = "high";
        const float top = bounds.max.z;
        c.camera.position = vec3(-0.25f * h, info.quayNorthY - 0.05f * h, top + 0.22f * h);
        c.camera.target = vec3(0.1f * h, info.quayNorthY + 0.55f * h, info.groundHeight(0.0f));
        c.camera.fovYDegrees = 55.0f;
        c.description = "high view over the roofs from above the sea front";
        cams.push_back(c);
    }
    return cams;
}

} // namespace meridian::app
