// A height map over the XY plane: plain data that the baker makes (scene/heightfield.h casts it
// with Embree), the bake file stores (docs/bake-format.md, "WAOM" and "RAIN") and the renderer
// uploads. docs/heightfield.md documents the maps made from it.
#pragma once

#include "core/math.h"

#include <cstdint>
#include <vector>

namespace meridian {

// A regular grid over the XY plane. Texel (x, y) covers
// [origin.x + x*texelSize, origin.x + (x+1)*texelSize) and likewise in y; row 0 is the south edge.
struct HeightField {
    uint32_t width = 0;
    uint32_t height = 0;
    vec2 origin{0.0f};
    float texelSize = 1.0f;
    float minZ = 0.0f;          // value stored where no surface is found (below the whole world)
    std::vector<float> heights; // width*height, highest surface z at the texel centre

    float at(int x, int y) const; // clamped to the grid
    float sample(vec2 xy) const;  // bilinear, clamped
    vec2 texelCenter(int x, int y) const {
        return origin + (vec2(float(x), float(y)) + 0.5f) * texelSize;
    }
};

} // namespace meridian
