#include "render/cascades.h"

#include "shaders/shared/shadow.h"

#include <cmath>

namespace meridian::render {

namespace {

// Bounding sphere of the frustum slice between view distances d0 and d1 (measured along the view
// axis), for vertical half-angle tan ty and horizontal tan tx. Closed form: the centre lies on the
// view axis at distance c, equidistant from a near corner and a far corner (Valient 2008); when
// that point falls beyond d1 the far cap's own circumscribed sphere is the smaller one.
void sliceSphere(float d0, float d1, float tx, float ty, float& centre, float& radius) {
    float k2 = tx * tx + ty * ty; // squared corner offset per unit distance
    float c = 0.5f * (d0 + d1) * (1.0f + k2);
    if (c > d1) {
        centre = d1;
        radius = d1 * std::sqrt(k2);
        return;
    }
    centre = c;
    float dz = d1 - c;
    radius = std::sqrt(dz * dz + d1 * d1 * k2);
}

} // namespace

Cascades fitCascades(const Camera& camera, float aspect, vec3 toLight, const Aabb& casterBounds,
                     const CascadeSettings& settings) {
    Cascades cascades;
    const float nearZ = camera.nearZ;
    const float farZ = std::max(std::min(settings.shadowDistance, camera.farZ), nearZ * 2.0f);
    const float ty = std::tan(glm::radians(camera.fovYDegrees) * 0.5f);
    const float tx = ty * aspect;
    const vec3 forward = camera.forward();

    vec3 l = glm::normalize(toLight);
    // A fixed light orientation: looking along -l with north as up (east when the light lies
    // along the north axis), so the rotation depends on the light direction alone.
    vec3 upHint = std::abs(l.y) > 0.99f ? vec3(1.0f, 0.0f, 0.0f) : vec3(0.0f, 1.0f, 0.0f);
    mat4 lightRot = glm::lookAtRH(vec3(0.0f), -l, upHint);

    // Depth range of all casters along the light axis (view space looks down -Z).
    float casterMinZ = 1e30f, casterMaxZ = -1e30f;
    if (casterBounds.valid()) {
        for (int i = 0; i < 8; ++i) {
            vec3 corner((i & 1) ? casterBounds.max.x : casterBounds.min.x,
                        (i & 2) ? casterBounds.max.y : casterBounds.min.y,
                        (i & 4) ? casterBounds.max.z : casterBounds.min.z);
            float z = (lightRot * vec4(corner, 1.0f)).z;
            casterMinZ = std::min(casterMinZ, z);
            casterMaxZ = std::max(casterMaxZ, z);
        }
    }

    const int count = shared::kCascadeCount;
    for (int i = 0; i < count; ++i) {
        Cascade& c = cascades[size_t(i)];
        c.splitNear = shared::cascadeSplitDistance(i, count, nearZ, farZ, settings.splitLambda);
        c.splitFar = shared::cascadeSplitDistance(i + 1, count, nearZ, farZ, settings.splitLambda);
        float centreDist = 0.0f, radius = 0.0f;
        sliceSphere(c.splitNear, c.splitFar, tx, ty, centreDist, radius);
        // Round the radius up to 1/16 m so floating-point noise in the closed form cannot change
        // the texel size from frame to frame.
        radius = std::ceil(radius * 16.0f) / 16.0f;
        vec3 centre = camera.position + forward * centreDist;

        const float texel = 2.0f * radius / float(settings.mapSize);
        vec3 lc = vec3(lightRot * vec4(centre, 1.0f));
        lc.x = std::floor(lc.x / texel) * texel;
        lc.y = std::floor(lc.y / texel) * texel;

        // Depth: from the nearest caster (towards the light) to the far side of the sphere.
        float zNear = -(lc.z + radius); // view-space distances along -Z
        float zFar = -(lc.z - radius);
        if (casterBounds.valid()) {
            zNear = std::min(zNear, -casterMaxZ);
            zFar = std::max(zFar, -casterMinZ);
        }
        zNear -= 1.0f;
        zFar += 1.0f;
        mat4 proj = glm::orthoRH_ZO(lc.x - radius, lc.x + radius, lc.y - radius, lc.y + radius,
                                    zNear, zFar);
        c.sphereCenter = vec3(glm::inverse(lightRot) * vec4(lc, 1.0f));
        c.sphereRadius = radius;
        c.texelWorldSize = texel;
        c.viewProj = proj * lightRot;
        // Clip xy in [-1, 1] -> uv in [0, 1]; Vulkan's framebuffer row 0 is clip y = -1, which is
        // texture v = 0, so no flip. Depth is already [0, 1].
        mat4 bias(1.0f);
        bias[0][0] = 0.5f;
        bias[1][1] = 0.5f;
        bias[3][0] = 0.5f;
        bias[3][1] = 0.5f;
        c.worldToShadow = bias * c.viewProj;
    }
    return cascades;
}

} // namespace meridian::render
