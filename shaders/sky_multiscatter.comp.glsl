// Sky pass 2, the multiple-scattering LUT (Hillaire 2020, section 5.5, equations 5 to 10): at
// each (altitude, sun zenith) the second-order radiance L2 and the transfer f_ms averaged over
// the sphere of directions (16 x 16, equal solid angle), each direction marched to the ground or
// the top with isotropic scattering of the sun and the lit ground (Lambertian) at the end;
// Psi_ms = L2 / (1 - f_ms). Per unit sun irradiance.
#version 460
#include "shared/atmosphere.h"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;

layout(set = 0, binding = 0, rgba32f) uniform writeonly image2D lutOut;
layout(set = 0, binding = 1) uniform sampler2D transmittanceLut;
layout(std140, set = 0, binding = 2) readonly buffer AtmosphereBlock {
    AtmosphereConstants A;
};

void main() {
    ivec2 id = ivec2(gl_GlobalInvocationID.xy);
    if (id.x >= kMultiScatterLutSize || id.y >= kMultiScatterLutSize) return;
    float n = float(kMultiScatterLutSize - 1);
    vec2 hm = atmosphereMultiScatterTexel(A, float(id.x) / n, float(id.y) / n);
    float Rb = A.radii.x;
    float r = Rb + hm.x;
    vec3 sun = atmosphereLocalSun(hm.y);
    vec3 origin = vec3(0.0, 0.0, r);
    vec3 sumL = vec3(0.0);
    vec3 sumF = vec3(0.0);
    int N = kMultiScatterDirections;
    for (int i = 0; i < N; ++i) {
        float cosT = 1.0 - 2.0 * (float(i) + 0.5) / float(N);
        float sinT = sqrt(max(1.0 - cosT * cosT, 0.0));
        for (int j = 0; j < N; ++j) {
            float phi = 2.0 * kSharedPi * (float(j) + 0.5) / float(N);
            vec3 d = vec3(sinT * cos(phi), sinT * sin(phi), cosT);
            bool ground = atmosphereHitsGround(r, cosT, Rb);
            float tMax = ground ? atmosphereDistanceToGround(r, cosT, Rb)
                                : atmosphereDistanceToSphereOut(r, cosT, A.radii.y);
            vec3 T = vec3(1.0);
            vec3 L = vec3(0.0);
            vec3 F = vec3(0.0);
            for (int s = 0; s < kMultiScatterSteps; ++s) {
                float t0 = atmosphereStepT(float(s), float(kMultiScatterSteps), tMax);
                float t1 = atmosphereStepT(float(s + 1), float(kMultiScatterSteps), tMax);
                float dt = t1 - t0;
                vec3 p = origin + d * (0.5 * (t0 + t1));
                float rp = length(p);
                MediumSample m = atmosphereMedium(A, rp - Rb);
                vec3 sunT = atmosphereSampleTransmittance(transmittanceLut, A, rp, dot(p, sun) / rp);
                vec3 sigmaS = m.rayleighScatter + m.mieScatter;
                L += T * atmosphereSegment(sigmaS * kIsotropicPhase * sunT, m.extinction, dt);
                F += T * atmosphereSegment(sigmaS, m.extinction, dt);
                T *= exp(-m.extinction * dt);
            }
            if (ground) {
                vec3 pg = origin + d * tMax;
                float muG = dot(normalize(pg), sun);
                vec3 sunT = atmosphereSampleTransmittance(transmittanceLut, A, Rb, muG);
                L += T * sunT * A.groundAlbedo.rgb * (max(muG, 0.0) / kSharedPi);
            }
            sumL += L;
            sumF += F;
        }
    }
    float count = float(N * N);
    imageStore(lutOut, id, vec4(atmosphereMultiScatterSum(sumL / count, sumF / count), 1.0));
}
