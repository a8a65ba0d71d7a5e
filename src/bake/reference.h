// A brute-force Monte Carlo reference for the baker (docs/baker.md, "Checking the numbers"):
// the same light paths as the bake, path traced with Embree — from the probe, cosine-weighted
// directions about each basis direction; at each of up to `bounces` diffuse surfaces within the
// capture distance of the previous point, the normalized white light max(0, n.l) * V + ambient
// with V from an exact shadow ray (next-event estimation), then a cosine-weighted continuation
// about the surface normal. No cube, no shadow map, no SH. A path that leaves the capture
// distance upwards (z > 0) sees a sky of unit radiance (the sky set, after at most `bounces`
// surfaces).
#pragma once

#include "bake/baker.h"

#include <array>
#include <vector>

namespace meridian::bake {

struct ReferenceResult {
    std::array<vec3, 4> irradiance{}; // per basis direction, linear normalized RGB
    std::array<vec3, 4> stdError{};   // standard error of each estimate
    std::array<vec3, 4> sky{};        // irradiance from a unit-radiance sky, divided by pi
    std::array<vec3, 4> skyStdError{};
    uint64_t rays = 0;
};

// `samples` per basis direction (stratified on a sqrt(samples)^2 grid of the unit square,
// jittered by a fixed-seed generator, so the result is reproducible).
ReferenceResult referenceIrradiance(const BakeScene& scene, const BakeSettings& settings,
                                    vec3 probe, vec3 lightDirection, uint32_t samples,
                                    uint64_t seed = 1, uint32_t bounces = 1);

// The same estimates for any unit normals (the basis comparison, docs/probe-basis.md): element i
// is what referenceIrradiance gives for basis direction i when normals[i] is that direction (the
// same stratified samples, drawn from the same streams).
struct ReferenceNormals {
    std::vector<vec3> irradiance, stdError, sky, skyStdError;
    uint64_t rays = 0;
};
ReferenceNormals referenceIrradianceAt(const BakeScene& scene, const BakeSettings& settings,
                                       vec3 probe, vec3 lightDirection,
                                       const std::vector<vec3>& normals, uint32_t samples,
                                       uint64_t seed = 1, uint32_t bounces = 1);

} // namespace meridian::bake
