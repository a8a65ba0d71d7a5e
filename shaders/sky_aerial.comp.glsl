// Sky pass 5, the aerial-perspective volume (Hillaire 2020, section 5.4): the air between the
// fog's range and each froxel of the camera's frustum, kAerialLutSize^3 froxels, the slices
// linear in view depth (shared/atmosphere.h atmosphereAerialCoord). One thread per froxel
// column marches from the volume's start outward (kAerialStepsPerSlice midpoint steps a slice,
// the energy-conserving segment integral), the source as the sky-view LUT's: single scattering
// of the sun and the night light (Rayleigh and Cornette-Shanks phase functions, the planet's
// shadow through the transmittance LUT) plus Psi_ms sigma_s, each times its irradiance, under
// the overcast layer as the visible sky is (docs/sky.md "Clouds"). Depends on the view: the
// frame records it every frame (timer scope "sky aerial"). Output: rgb in-scattered radiance,
// a mean transmittance, both from the volume's start.
#version 460
#include "shared/atmosphere.h"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;

layout(set = 0, binding = 0, rgba32f) uniform writeonly image3D volumeOut;
layout(set = 0, binding = 1) uniform sampler2D transmittanceLut;
layout(set = 0, binding = 2) uniform sampler2D multiScatterLut;
layout(std140, set = 0, binding = 3) readonly buffer SunBlock {
    AtmosphereConstants S;
};
layout(std140, set = 0, binding = 4) readonly buffer NightBlock {
    AtmosphereConstants N;
};

// One light's source at p (radius rp) seen along d, per km: its single and multiple scattering
// times its irradiance at the top of the atmosphere.
vec3 lightSource(vec3 s, vec3 irradiance, vec3 p, float rp, vec3 d, MediumSample m) {
    float muS = dot(p, s) / rp;
    vec3 sunT = atmosphereSampleTransmittance(transmittanceLut, S, rp, muS);
    vec3 psi = atmosphereSampleMultiScatter(multiScatterLut, S, rp - S.radii.x, muS);
    return atmosphereSource(m, dot(d, s), S.radii.z, sunT, psi) * irradiance;
}

void main() {
    ivec2 id = ivec2(gl_GlobalInvocationID.xy);
    if (id.x >= kAerialLutSize || id.y >= kAerialLutSize) return;
    // The froxel column's ray, as compose's: the far plane's point through the texel centre.
    vec2 uv = (vec2(id) + 0.5) / float(kAerialLutSize);
    vec4 far = S.invViewProj * vec4(uv * 2.0 - 1.0, 1.0, 1.0);
    vec3 d = normalize(far.xyz / far.w - S.camera.xyz);
    float Rb = S.radii.x;
    vec3 origin = vec3(0.0, 0.0, Rb + S.camera.w);
    // View depth (along the view direction) to distance along this ray, in km.
    float perDepth = 0.001 / max(dot(d, S.view.xyz), 1e-3);
    float slices = float(kAerialLutSize);
    float dt = S.aerial.x * 1000.0 / slices * perDepth / float(kAerialStepsPerSlice);
    float t = S.view.w * perDepth;
    float clear = 1.0 - S.cloud.x;
    vec3 isotropic = S.overcast.rgb * S.cloud.x + S.skyFloor.rgb;
    vec3 L = vec3(0.0);
    vec3 T = vec3(1.0);
    for (int k = 0; k < kAerialLutSize; ++k) {
        for (int j = 0; j < kAerialStepsPerSlice; ++j) {
            vec3 p = origin + d * (t + 0.5 * dt);
            float rp = length(p);
            MediumSample m = atmosphereMedium(S, rp - Rb);
            vec3 src = clear * (lightSource(S.sunDirection.xyz, S.sunIrradiance.rgb, p, rp, d, m) +
                                lightSource(N.sunDirection.xyz, N.sunIrradiance.rgb, p, rp, d, m)) +
                       (m.rayleighScatter + m.mieScatter) * isotropic;
            L += T * atmosphereSegment(src, m.extinction, dt);
            T *= exp(-m.extinction * dt);
            t += dt;
        }
        imageStore(volumeOut, ivec3(id, k), vec4(L, (T.x + T.y + T.z) / 3.0));
    }
}
