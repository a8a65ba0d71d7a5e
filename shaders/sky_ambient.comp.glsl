// Sky pass 4, the ambient cube: each face's irradiance E_f = integral over the upper hemisphere
// of L(w) max(n_f . w, 0) dw, with L read from the sky-view LUT (bilinear) times the light's
// irradiance (docs/sky.md). Midpoint rule over 32 zenith x 64 azimuth cells (solid angle
// sin(theta) dtheta dphi). Directions below the horizon give nothing: there the ground is
// geometry, and its bounce is the probes' job. One thread per face.
#version 460
#include "shared/atmosphere.h"

layout(local_size_x = 8, local_size_y = 1, local_size_z = 1) in;

layout(set = 0, binding = 0) uniform sampler2D skyViewLut;
layout(std140, set = 0, binding = 1) readonly buffer AtmosphereBlock {
    AtmosphereConstants A;
};
layout(std430, set = 0, binding = 2) writeonly buffer CubeBlock {
    vec4 faces[6];
};

const vec3 kFaceNormals[6] = vec3[6](vec3(1, 0, 0), vec3(-1, 0, 0), vec3(0, 1, 0), vec3(0, -1, 0),
                                     vec3(0, 0, 1), vec3(0, 0, -1));

void main() {
    int f = int(gl_GlobalInvocationID.x);
    if (f >= 6) return;
    vec3 n = kFaceNormals[f];
    float r = A.radii.x + A.camera.w;
    vec3 s = A.sunDirection.xyz;
    const int NT = kSkyAmbientZenithCells;
    const int NP = kSkyAmbientAzimuthCells;
    float dTheta = 0.5 * kSharedPi / float(NT);
    float dPhi = 2.0 * kSharedPi / float(NP);
    vec3 E = vec3(0.0);
    for (int i = 0; i < NT; ++i) {
        float theta = (float(i) + 0.5) * dTheta;
        float sinT = sin(theta);
        for (int j = 0; j < NP; ++j) {
            float phi = (float(j) + 0.5) * dPhi;
            vec3 w = vec3(sinT * cos(phi), sinT * sin(phi), cos(theta));
            float c = max(dot(n, w), 0.0);
            if (c <= 0.0) continue;
            E += atmosphereSampleSkyView(skyViewLut, A, r, w, s) * (c * sinT * dTheta * dPhi);
        }
    }
    faces[f] = vec4(E * A.sunIrradiance.rgb, 0.0);
}
