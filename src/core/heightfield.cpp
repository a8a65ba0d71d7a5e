#include "core/heightfield.h"

#include <algorithm>
#include <cmath>

namespace meridian {

float HeightField::at(int x, int y) const {
    if (width == 0 || height == 0) return minZ;
    x = std::clamp(x, 0, int(width) - 1);
    y = std::clamp(y, 0, int(height) - 1);
    return heights[size_t(y) * width + size_t(x)];
}

float HeightField::sample(vec2 xy) const {
    // Texel values live at texel centres, so the bilinear weights are taken from the position
    // relative to the centre of texel (0, 0).
    vec2 g = (xy - origin) / texelSize - 0.5f;
    int x0 = int(std::floor(g.x));
    int y0 = int(std::floor(g.y));
    float fx = g.x - float(x0);
    float fy = g.y - float(y0);
    float a = glm::mix(at(x0, y0), at(x0 + 1, y0), fx);
    float b = glm::mix(at(x0, y0 + 1), at(x0 + 1, y0 + 1), fx);
    return glm::mix(a, b, fy);
}

} // namespace meridian
