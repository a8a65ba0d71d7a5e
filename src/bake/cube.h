// The probe's cube capture: texel directions and exact texel solid angles, and the per-texel
// projection weights onto the 4 basis directions (docs/baker.md, "Projection").
#pragma once

#include "core/math.h"

#include <array>
#include <cstdint>
#include <vector>

namespace meridian::bake {

// What the projection computes for each probe: 4 linear functionals of the captured radiance L
// (docs/probe-basis.md, "Which basis"), one per direction d_i:
//   ClampedCosine  E_i = integral of L(w) max(0, d_i . w) dw: the irradiance of a surface facing
//                  d_i (the seed's basis, basis 0).
//   ShL1           E_i = integral of L(w) (1/4 + (d_i . w) / 2) dw: the irradiance for normal d_i
//                  of L's spherical-harmonic projection up to l = 1 (Ramamoorthi and Hanrahan,
//                  SIGGRAPH 2001, eq. 8 with A_0 = pi, A_1 = 2 pi / 3; basis 1).
enum class ProjectionKernel { ClampedCosine, ShL1 };
struct Projection {
    ProjectionKernel kernel = ProjectionKernel::ClampedCosine;
    std::array<vec3, 4> directions{}; // unit
};

// The projection of the file's basis (INFO basis: 0 seed, 1 SH L1; shaders/shared/basis.h).
Projection basisProjection(uint32_t basis);

// Faces in the order +X, -X, +Y, -Y, +Z, -Z. Texel (face f, column s, row t) of an R x R face has
// face coordinates a = 2 (s + 0.5) / R - 1 and b = 2 (t + 0.5) / R - 1; its direction is
// normalize(major_f + a * uAxis_f + b * vAxis_f). Texel index = (f * R + t) * R + s.
struct CubeLayout {
    uint32_t resolution = 0;
    std::vector<vec3> direction;   // unit, per texel
    std::vector<float> solidAngle; // steradians, per texel; sums to 4 pi
    // Per texel: solidAngle * kernel(d_i, direction), i = 0..3 (the Projection's functionals; for
    // the seed's basis solidAngle * max(0, dot(b_i, direction))).
    std::vector<vec4> basisWeight;

    uint32_t texelCount() const { return 6 * resolution * resolution; }
};

CubeLayout makeCubeLayout(uint32_t resolution, const Projection& projection = basisProjection(0));

// The face frame: major axis and the axes that a and b run along.
void cubeFaceFrame(uint32_t face, vec3* major, vec3* uAxis, vec3* vAxis);

// Solid angle of the part of a cube face [a0, a1] x [b0, b1] (face coordinates in [-1, 1]) seen
// from the cube's centre: F(a1, b1) - F(a0, b1) - F(a1, b0) + F(a0, b0) with
// F(a, b) = atan(a b / sqrt(a^2 + b^2 + 1)) (the integral of the projected area element
// dA / (1 + a^2 + b^2)^(3/2); e.g. Driscoll, "Cubemap texel solid angle", 2012).
double cubeFaceSolidAngle(double a0, double b0, double a1, double b1);

} // namespace meridian::bake
