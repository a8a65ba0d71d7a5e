// Sky pass 3, the sky-view LUT (Hillaire 2020, section 5.3): the sky's radiance seen from the
// camera's altitude, per unit irradiance of the light, over (azimuth from the light, zenith
// angle) with the paper's non-linear mapping (shared/atmosphere.h atmosphereSkyViewDirection).
// Each texel marches its ray to the ground or the top (kSkyViewSteps, quadratic spacing):
// single scattering of the light (Rayleigh and Cornette-Shanks phase functions, the planet's
// shadow) plus the multiple-scattering LUT's Psi_ms times sigma_s.
#version 460
#include "shared/atmosphere.h"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;

layout(set = 0, binding = 0, rgba32f) uniform writeonly image2D lutOut;
layout(set = 0, binding = 1) uniform sampler2D transmittanceLut;
layout(set = 0, binding = 2) uniform sampler2D multiScatterLut;
layout(std140, set = 0, binding = 3) readonly buffer AtmosphereBlock {
    AtmosphereConstants A;
};

void main() {
    ivec2 id = ivec2(gl_GlobalInvocationID.xy);
    if (id.x >= kSkyViewLutWidth || id.y >= kSkyViewLutHeight) return;
    float Rb = A.radii.x;
    float r = Rb + A.camera.w;
    vec2 ang = atmosphereSkyViewDirection(A, r, float(id.x) / float(kSkyViewLutWidth - 1),
                                          float(id.y) / float(kSkyViewLutHeight - 1));
    vec3 d = atmosphereLocalDirection(ang.x, ang.y);
    vec3 sun = atmosphereLocalSun(A.sunDirection.z);
    vec3 origin = vec3(0.0, 0.0, r);
    bool ground = atmosphereHitsGround(r, d.z, Rb);
    float tMax = ground ? atmosphereDistanceToGround(r, d.z, Rb)
                        : atmosphereDistanceToSphereOut(r, d.z, A.radii.y);
    float cosTheta = dot(d, sun);
    vec3 T = vec3(1.0);
    vec3 L = vec3(0.0);
    for (int s = 0; s < kSkyViewSteps; ++s) {
        float t0 = atmosphereStepT(float(s), float(kSkyViewSteps), tMax);
        float t1 = atmosphereStepT(float(s + 1), float(kSkyViewSteps), tMax);
        float dt = t1 - t0;
        vec3 p = origin + d * (0.5 * (t0 + t1));
        float rp = length(p);
        float muS = dot(p, sun) / rp;
        MediumSample m = atmosphereMedium(A, rp - Rb);
        vec3 sunT = atmosphereSampleTransmittance(transmittanceLut, A, rp, muS);
        vec3 psi = atmosphereSampleMultiScatter(multiScatterLut, A, rp - Rb, muS);
        vec3 S = atmosphereSource(m, cosTheta, A.radii.z, sunT, psi);
        L += T * atmosphereSegment(S, m.extinction, dt);
        T *= exp(-m.extinction * dt);
    }
    imageStore(lutOut, id, vec4(L, 1.0));
}
