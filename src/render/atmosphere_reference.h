// A CPU reference of the atmosphere of shaders/shared/atmosphere.h, by brute force: the same
// media and phase functions, integrated with many more steps and directions than the LUT passes
// and without their look-up tables for the view rays (docs/sky.md "Tests"). Used by the tests to
// check the GPU LUTs, and by `meridian sky` for the sky map an outside renderer is lit by; never
// by the renderer. Its methods may be called from several threads.
#pragma once

#include "core/math.h"
#include "shaders/shared/atmosphere.h"

#include <array>
#include <memory>
#include <mutex>
#include <vector>

namespace meridian::render {

class AtmosphereReference {
  public:
    // Builds the sun-transmittance table (the multiple-scattering table is built on first use).
    explicit AtmosphereReference(const shared::AtmosphereConstants& a);

    const shared::AtmosphereConstants& constants() const { return a_; }

    // exp(-optical depth) from radius r along cos(zenith) mu to the top, midpoint rule with
    // `steps` uniform steps; 0 if the ray meets the ground.
    vec3 transmittance(float r, float mu, int steps = 4096) const;
    // The same from a fine table (512 x 128 texels of transmittance(r, mu, 256), bilinear):
    // what the brute-force marches use for the light reaching each sample.
    vec3 sunTransmittance(float r, float mu) const;
    // Psi_ms at altitude h (km) for cos(sun zenith) muS, per unit sun irradiance: the paper's
    // integrals over 24 x 24 directions, 64 steps each (not from the table).
    vec3 multiScatterDirect(float h, float muS) const;
    // Psi_ms from the reference table (multiScatterDirect at the 32 x 32 texel centres of the
    // GPU's LUT, bilinear).
    vec3 multiScatter(float h, float muS) const;
    // Sky radiance per unit irradiance of the light seen from radius r along the unit local
    // direction d (+Z up) with the light towards `sun` (unit, local): single scattering plus
    // Psi_ms, `steps` segments (quadratic spacing) to the ground or the top.
    vec3 skyRadiance(float r, vec3 d, vec3 sun, int steps = 1024) const;
    // The air between distances t0 and t1 (km) along the unit local direction d from radius r,
    // per unit irradiance of the light towards `sun`: the in-scattered radiance seen from t0
    // (single scattering plus Psi_ms, as skyRadiance) and the transmittance, `steps` uniform
    // midpoint segments. What one froxel of the aerial-perspective volume holds.
    struct AirSegment {
        vec3 radiance{0.0f};
        vec3 transmittance{1.0f};
    };
    AirSegment airSegment(float r, vec3 d, vec3 sun, float t0, float t1, int steps = 512) const;
    // The ambient cube per unit irradiance of the light (+X, -X, +Y, -Y, +Z, -Z, world axes =
    // local axes): the upper hemisphere's radiance integrated by the midpoint rule over
    // zenith x azimuth cells.
    std::array<vec3, 6> ambientCube(float r, vec3 sun, int zenithCells = 48,
                                    int azimuthCells = 96) const;

  private:
    shared::AtmosphereConstants a_;
    int tw_ = 512, th_ = 128; // fine transmittance table
    std::vector<vec3> trans_;
    mutable std::vector<vec3> ms_; // kMultiScatterLutSize^2, built by the first multiScatter()
    std::unique_ptr<std::once_flag> msOnce_ = std::make_unique<std::once_flag>();
};

} // namespace meridian::render
