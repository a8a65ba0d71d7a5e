// Cascaded shadow maps for the sun (or moon): split distances (shaders/shared/shadow.h, the
// practical split scheme) and one orthographic light matrix per cascade, fitted so that the map
// does not shimmer as the camera moves or turns:
//   - each cascade covers the bounding sphere of its slice of the view frustum, whose radius does
//     not depend on the camera's orientation (so turning does not rescale the map);
//   - the light view has a fixed orientation for a given light direction, and the sphere's centre
//     is snapped to whole shadow-map texels in light space (so moving shifts the map by whole
//     texels and every texel keeps covering the same world footprint).
// Valient, "Stable Rendering of Cascaded Shadow Maps", ShaderX6 (2008), describes both steps.
#pragma once

#include "core/math.h"
#include "render/camera.h"

#include <array>

namespace meridian::render {

struct CascadeSettings {
    float shadowDistance = 220.0f; // metres from the camera covered by the last cascade
    float splitLambda = 0.8f;      // practical split scheme: 1 logarithmic, 0 uniform
    uint32_t mapSize = 1024;       // texels per side of each cascade's map
};

struct Cascade {
    float splitNear = 0.0f; // view distance where this cascade starts (metres)
    float splitFar = 0.0f;  // and where it ends
    vec3 sphereCenter{0.0f};
    float sphereRadius = 0.0f;
    float texelWorldSize = 0.0f; // metres covered by one shadow-map texel
    mat4 viewProj{1.0f};         // world -> light clip space (depth [0, 1])
    mat4 worldToShadow{1.0f};    // world -> (u, v, depth) in [0, 1]^3
};

using Cascades = std::array<Cascade, 4>;

// The 4 cascades for a camera (aspect = width / height), a unit direction towards the light, and
// the bounds of everything that casts shadows (the depth range reaches back to include casters
// outside the view).
Cascades fitCascades(const Camera& camera, float aspect, vec3 toLight, const Aabb& casterBounds,
                     const CascadeSettings& settings);

} // namespace meridian::render
