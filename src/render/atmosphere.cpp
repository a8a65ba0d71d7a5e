#include "render/atmosphere.h"

#include <algorithm>
#include <cmath>

namespace meridian::render {

shared::AtmosphereConstants makeAtmosphereConstants(const AtmosphereParams& p, vec3 lightDirection,
                                                    vec3 cameraMetres) {
    shared::AtmosphereConstants a{};
    // Hillaire 2020, table 1 (the Earth of Bruneton 2017): radii 6360 / 6460 km; Rayleigh
    // sigma_s (5.802, 13.558, 33.1) 1e-6 / m with an 8 km scale height; Mie sigma_s 3.996e-6 / m,
    // sigma_t 4.40e-6 / m, 1.2 km scale height, g = 0.8; ozone sigma_a (0.650, 1.881, 0.085)
    // 1e-6 / m in a tent peaking at 25 km, 15 km half width. Sun angular radius 0.2678 degrees
    // (Bruneton 2017, kSunAngularRadius 0.004675 rad).
    const float turbidity = std::max(p.turbidity, 0.0f);
    const float ozone = std::max(p.ozone, 0.0f);
    a.radii = vec4(6360.0f, 6460.0f, 0.8f, 0.004675f);
    a.rayleighScatter = vec4(5.802e-3f, 13.558e-3f, 33.1e-3f, 8.0f);
    a.mieScatter = vec4(vec3(3.996e-3f * turbidity), 1.2f);
    a.mieExtinction = vec4(vec3(4.40e-3f * turbidity), 25.0f);
    a.ozoneAbsorption = vec4(vec3(0.650e-3f, 1.881e-3f, 0.085e-3f) * ozone, 15.0f);
    a.groundAlbedo = vec4(glm::clamp(p.groundAlbedo, vec3(0.0f), vec3(1.0f)), 0.0f);
    a.sunIrradiance = vec4(vec3(kSunIrradianceTop), 0.0f);
    const float len = glm::length(lightDirection);
    a.sunDirection = vec4(len > 0.0f ? lightDirection / len : vec3(0.0f, 0.0f, 1.0f), 0.0f);
    a.camera = vec4(cameraMetres, std::max(cameraMetres.z * 0.001f, kMinSkyAltitudeKm));
    a.invViewProj = mat4(1.0f);
    a.aerial = vec4(32.0f, float(shared::kAerialLutSize), 0.0f, 0.0f);
    a.cloud = vec4(0.0f);
    a.overcast = vec4(0.0f);
    a.skyFloor = vec4(0.0f);
    a.moon = vec4(0.0f);
    a.moonRadiance = vec4(0.0f);
    a.view = vec4(0.0f, 1.0f, 0.0f, 0.0f);
    return a;
}

vec3 atmosphereTransmittanceTowards(const shared::AtmosphereConstants& a, float altitudeKm,
                                    vec3 direction) {
    const float r = a.radii.x + std::max(altitudeKm, kMinSkyAltitudeKm);
    const float mu = glm::normalize(direction).z;
    if (shared::atmosphereHitsGround(r, mu, a.radii.x)) return vec3(0.0f);
    return glm::exp(-shared::atmosphereOpticalDepth(a, r, mu, shared::kTransmittanceSteps));
}

} // namespace meridian::render
