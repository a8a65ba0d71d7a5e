#include "bake/cube.h"

#include "core/error.h"
#include "shaders/shared/basis.h"

#include <cmath>

namespace meridian::bake {

void cubeFaceFrame(uint32_t face, vec3* major, vec3* uAxis, vec3* vAxis) {
    switch (face) {
    case 0:
        *major = {1, 0, 0}, *uAxis = {0, 1, 0}, *vAxis = {0, 0, 1};
        break;
    case 1:
        *major = {-1, 0, 0}, *uAxis = {0, -1, 0}, *vAxis = {0, 0, 1};
        break;
    case 2:
        *major = {0, 1, 0}, *uAxis = {-1, 0, 0}, *vAxis = {0, 0, 1};
        break;
    case 3:
        *major = {0, -1, 0}, *uAxis = {1, 0, 0}, *vAxis = {0, 0, 1};
        break;
    case 4:
        *major = {0, 0, 1}, *uAxis = {1, 0, 0}, *vAxis = {0, 1, 0};
        break;
    default:
        *major = {0, 0, -1}, *uAxis = {1, 0, 0}, *vAxis = {0, -1, 0};
        break;
    }
}

static double faceAreaIntegral(double a, double b) {
    return std::atan2(a * b, std::sqrt(a * a + b * b + 1.0));
}

double cubeFaceSolidAngle(double a0, double b0, double a1, double b1) {
    return faceAreaIntegral(a1, b1) - faceAreaIntegral(a0, b1) - faceAreaIntegral(a1, b0) +
           faceAreaIntegral(a0, b0);
}

Projection basisProjection(uint32_t basis) {
    if (basis > uint32_t(shared::kBasisSh1)) fail("bake: unknown basis {}", basis);
    Projection p;
    p.kernel = basis == uint32_t(shared::kBasisSh1) ? ProjectionKernel::ShL1
                                                    : ProjectionKernel::ClampedCosine;
    for (int i = 0; i < 4; ++i) p.directions[size_t(i)] = shared::basisDirection(i);
    return p;
}

CubeLayout makeCubeLayout(uint32_t resolution, const Projection& projection) {
    if (resolution == 0) fail("cube capture: face resolution must be at least 1");
    CubeLayout cube;
    cube.resolution = resolution;
    const uint32_t n = cube.texelCount();
    cube.direction.resize(n);
    cube.solidAngle.resize(n);
    cube.basisWeight.resize(n);
    const double r = double(resolution);
    const bool sh = projection.kernel == ProjectionKernel::ShL1;
    for (uint32_t f = 0; f < 6; ++f) {
        vec3 major, ua, va;
        cubeFaceFrame(f, &major, &ua, &va);
        for (uint32_t t = 0; t < resolution; ++t)
            for (uint32_t s = 0; s < resolution; ++s) {
                const uint32_t i = (f * resolution + t) * resolution + s;
                double a0 = 2.0 * s / r - 1.0, a1 = 2.0 * (s + 1) / r - 1.0;
                double b0 = 2.0 * t / r - 1.0, b1 = 2.0 * (t + 1) / r - 1.0;
                float a = float(0.5 * (a0 + a1)), b = float(0.5 * (b0 + b1));
                vec3 d = glm::normalize(major + a * ua + b * va);
                float omega = float(cubeFaceSolidAngle(a0, b0, a1, b1));
                cube.direction[i] = d;
                cube.solidAngle[i] = omega;
                vec4 w;
                for (int k = 0; k < 4; ++k) {
                    const float c = glm::dot(projection.directions[size_t(k)], d);
                    w[k] = omega * (sh ? 0.25f + 0.5f * c : std::max(0.0f, c));
                }
                cube.basisWeight[i] = w;
            }
    }
    return cube;
}

} // namespace meridian::bake
