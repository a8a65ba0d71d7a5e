// Fog pass 1, density: the medium's density at every froxel, as a multiple of the weather's
// sea-level medium (shaders/shared/fog.h fogDensity: height fog times wind-blown noise, plus the
// local fog boxes). One thread per froxel; the sample sits at the slice's jittered depth.
#version 460
#include "shared/fog.h"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;

layout(set = 0, binding = 0, r16f) uniform writeonly image3D densityOut;
// Read-only storage, not uniform: lavapipe would recompile the shader for every new value
// of a uniform that steers a branch or a loop, and keep each copy (docs/gfx.md).
layout(std140, set = 0, binding = 1) readonly buffer FogBlock {
    FogConstants F;
};
layout(std430, set = 0, binding = 2) readonly buffer BoxBlock {
    FogBox boxes[];
};

void main() {
    ivec3 id = ivec3(gl_GlobalInvocationID);
    if (any(greaterThanEqual(id, F.grid.xyz))) return;
    vec3 dir = fogRayDirection(F.invViewProj, F.camera.xyz, fogFroxelUv(id, F.grid.xyz));
    float t = (float(id.z) + F.noise.z) / float(F.grid.z);
    vec3 p = fogPointAtDepth(F.camera.xyz, F.forward.xyz, dir,
                             fogSliceDepth(t, F.camera.w, F.forward.w));
    float rho = fogDensity(p, F.scattering.w, F.noise.x, F.noise.y, F.windOffset.xyz);
    for (int i = 0; i < F.counts.y; ++i)
        rho += fogBoxDensity(p, boxes[i].lo.xyz, boxes[i].hi.xyz, boxes[i].lo.w, boxes[i].hi.w);
    imageStore(densityOut, id, vec4(rho, 0.0, 0.0, 0.0));
}
