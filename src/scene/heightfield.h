// The top-down view of a world: highest surface per texel, and the textures derived from it —
// world AO (the top-down depth blurred by a 7x7 Gaussian) and the rain-occlusion map.
// docs/heightfield.md documents both. Implemented in scene/heightfield.cpp.
#pragma once

#include "scene/raytrace.h"

#include <vector>

namespace meridian {

// A regular grid over the XY plane. Texel (x, y) covers
// [origin.x + x*texelSize, origin.x + (x+1)*texelSize) and likewise in y; row 0 is the south edge.
struct HeightField {
    uint32_t width = 0;
    uint32_t height = 0;
    vec2 origin{0.0f};
    float texelSize = 1.0f;
    float minZ = 0.0f;           // value stored where no surface is found (below the whole world)
    std::vector<float> heights;  // width*height, highest surface z at the texel centre

    float at(int x, int y) const; // clamped to the grid
    float sample(vec2 xy) const;  // bilinear, clamped
    vec2 texelCenter(int x, int y) const {
        return origin + (vec2(float(x), float(y)) + 0.5f) * texelSize;
    }
};

// Casts one ray straight down per texel centre from above the world (Embree).
HeightField buildHeightField(const RayScene& rays, vec2 origin, vec2 size, float texelSize);

// Standard deviation of the world-AO blur in texels (7 taps = radius 3 = 2 sigma), see
// docs/heightfield.md.
inline constexpr float kHeightBlurSigmaTexels = 1.5f;

// The world-AO source: the height field blurred with a normalized 7x7 Gaussian (sigma documented),
// the "blurred top-down depth" from which the renderer estimates occluder height.
HeightField blurHeightField7x7(const HeightField& field);

// Rain occlusion: for each texel, the height of the highest surface. Rain falls straight down (wind
// tilt is handled by the sampler), so a drop at (x, y, z) is occluded when z < occluder height - eps.
// It is the unblurred height field; kept as its own function so the policy lives in one place.
HeightField buildRainOcclusion(const RayScene& rays, vec2 origin, vec2 size, float texelSize);

} // namespace meridian
