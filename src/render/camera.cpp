#include "render/camera.h"

#include "core/error.h"

#include <cmath>
#include <cstdio>

namespace meridian::render {

mat4 Camera::view() const {
    vec3 f = forward();
    // Looking straight up or down: the world's up is parallel to the view direction, so north
    // serves as the up vector instead.
    vec3 u = std::abs(glm::dot(f, glm::normalize(up))) > 0.999f ? vec3(0.0f, 1.0f, 0.0f) : up;
    return glm::lookAtRH(position, target, u);
}

mat4 Camera::projection(float aspect) const {
    mat4 p = glm::perspectiveRH_ZO(glm::radians(fovYDegrees), aspect, nearZ, farZ);
    p[1][1] = -p[1][1];
    return p;
}

Camera parseCamera(const std::string& text) {
    float v[6];
    char sep = 0;
    int consumed = 0;
    int n = std::sscanf(text.c_str(), "%f,%f,%f%c%f,%f,%f%n", &v[0], &v[1], &v[2], &sep, &v[3],
                        &v[4], &v[5], &consumed);
    if (n != 7 || sep != ':' || size_t(consumed) != text.size())
        fail("--camera '{}': expected X,Y,Z:TX,TY,TZ (camera position, then the point it looks at, "
             "in metres)",
             text);
    for (float x : v)
        if (!std::isfinite(x))
            fail("--camera '{}': every coordinate must be a finite number", text);
    Camera cam;
    cam.position = vec3(v[0], v[1], v[2]);
    cam.target = vec3(v[3], v[4], v[5]);
    if (glm::length(cam.target - cam.position) < 1e-4f)
        fail("--camera '{}': the camera position and the point it looks at coincide", text);
    return cam;
}

} // namespace meridian::render
