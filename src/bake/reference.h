// A brute-force Monte Carlo reference for the baker (docs/baker.md, "Checking the numbers"):
// the same single bounce of the same normalized white light, path traced with Embree — from the
// probe, cosine-weighted directions about each basis direction; at the first hit within the
// capture distance, the diffuse radiance albedo / pi * (max(0, n.l) * V + ambient), with V from
// an exact shadow ray instead of the baker's shadow map, and no cube discretization.
#pragma once

#include "bake/baker.h"

#include <array>

namespace meridian::bake {

struct ReferenceResult {
    std::array<vec3, 4> irradiance{}; // per basis direction, linear normalized RGB
    std::array<vec3, 4> stdError{};   // standard error of each estimate
    uint64_t rays = 0;
};

// `samples` per basis direction (stratified on a sqrt(samples)^2 grid of the unit square,
// jittered by a fixed-seed generator, so the result is reproducible).
ReferenceResult referenceIrradiance(const BakeScene& scene, const BakeSettings& settings,
                                    vec3 probe, vec3 lightDirection, uint32_t samples,
                                    uint64_t seed = 1);

} // namespace meridian::bake
