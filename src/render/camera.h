// The frame's camera: a pinhole looking from `position` at `target`, Vulkan clip conventions
// (depth 0 at the near plane, 1 at the far plane; +Y of the image is down, so the projection's Y is
// flipped and the world's +Z up appears up on screen).
#pragma once

#include "core/math.h"

#include <string>

namespace meridian::render {

struct Camera {
    vec3 position{0.0f, -60.0f, 40.0f};
    vec3 target{0.0f, 0.0f, 0.0f};
    vec3 up{0.0f, 0.0f, 1.0f};
    float fovYDegrees = 55.0f;
    float nearZ = 0.25f;
    float farZ = 1500.0f;

    vec3 forward() const { return glm::normalize(target - position); }
    mat4 view() const;
    // Right-handed, depth [0, 1], Y flipped for Vulkan's framebuffer.
    mat4 projection(float aspect) const;
};

// Parses "X,Y,Z:TX,TY,TZ" (the --camera option). Throws Error naming the text when it is not six
// finite numbers or the two points coincide.
Camera parseCamera(const std::string& text);

} // namespace meridian::render
