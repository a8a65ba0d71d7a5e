// Fog pass 3, accumulation: front to back along each froxel column, the energy-conserving
// per-slice integral of in-scattering and Beer-Lambert extinction (shaders/shared/fog.h
// fogSliceIntegral3), the fog's extinction plus the air's (fogAirMedium). Slice k of the
// output holds the fog between the camera and the slice's
// far boundary: rgb the in-scattered radiance, a the transmittance (what apply uses).
#version 460
#include "shared/fog.h"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;

layout(set = 0, binding = 0, rgba16f) uniform readonly image3D lightIn;
layout(set = 0, binding = 1, rgba16f) uniform writeonly image3D integrated;
// Read-only storage, not uniform: lavapipe would recompile the shader for every new value
// of a uniform that steers a branch or a loop, and keep each copy (docs/gfx.md).
layout(std140, set = 0, binding = 2) readonly buffer FogBlock {
    FogConstants F;
};

void main() {
    ivec3 id = ivec3(gl_GlobalInvocationID.xy, 0);
    if (id.x >= F.grid.x || id.y >= F.grid.y) return;
    vec3 dir = fogRayDirection(F.invViewProj, F.camera.xyz, fogFroxelUv(id, F.grid.xyz));
    // Slices are bounded by view depth; along this column's ray a slice is longer by
    // 1 / cos(angle to the view axis).
    float lengthPerDepth = 1.0 / dot(dir, F.forward.xyz);
    vec3 sigmaT0 = F.scattering.rgb + F.absorption.rgb;
    vec3 scattering = vec3(0.0);
    vec3 transmittance = vec3(1.0);
    float nearDepth = 0.0;
    for (int k = 0; k < F.grid.z; ++k) {
        float farDepth = fogSliceDepth(float(k + 1) / float(F.grid.z), F.camera.w, F.forward.w);
        float len = (farDepth - nearDepth) * lengthPerDepth;
        nearDepth = farDepth;
        vec4 s = imageLoad(lightIn, ivec3(id.xy, k));
        vec3 sigmaT = s.a * sigmaT0;
        if (F.airRayleigh.w > 0.0) {
            // The air's extinction at the point the lighting pass sampled (its jittered depth).
            float t = (float(k) + F.noise.z) / float(F.grid.z);
            vec3 p = fogPointAtDepth(F.camera.xyz, F.forward.xyz, dir,
                                     fogSliceDepth(t, F.camera.w, F.forward.w));
            sigmaT += fogAirMedium(F.airRayleigh, F.airMie, F.airExtinction, F.airAbsorption, p)
                          .extinction;
        }
        scattering += transmittance * fogSliceIntegral3(s.rgb, sigmaT, len);
        transmittance *= fogSliceTransmittance3(sigmaT, len);
        imageStore(integrated, ivec3(id.xy, k),
                   vec4(scattering, fogStoredTransmittance(transmittance)));
    }
}
