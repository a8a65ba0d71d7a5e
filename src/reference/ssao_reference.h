// The ground truth of the SSAO pass (docs/ssao.md, "Ground truth"): ambient occlusion traced with
// Embree from the same pixels' positions and normals, with the same estimator — the
// cosine-weighted fraction of directions whose segment of length `radius` hits nothing
// (shaders/shared/ssao.h). Used by tests/render/ssao_test.cpp and bench/ssao.cpp.
#pragma once

#include "core/image.h"
#include "scene/raytrace.h"

#include <cstdint>

namespace meridian::reference {

// Per pixel of a read-back G-buffer (position: xyz world + w distance, 0 = no geometry;
// normal: xyz world): `rays` cosine-distributed directions (stratified on the unit disc,
// Malley's method, rotated per pixel), each occluded when `scene` has a hit within `radius`.
// Returns AO in r (= g = b), a = 1; 1 where there is no geometry. Throws Error when the images
// differ in size or rays is 0.
ImageF referenceAo(const scene::RayScene& scene, const ImageF& position, const ImageF& normal,
                   float radius, uint32_t rays, uint32_t seed = 1);

// Mean of (a.r - b.r)^2 over the pixels where `position` has geometry (w > 0). Throws Error when
// the sizes differ or there is no such pixel.
double aoMeanSquaredError(const ImageF& a, const ImageF& b, const ImageF& position);

} // namespace meridian::reference
