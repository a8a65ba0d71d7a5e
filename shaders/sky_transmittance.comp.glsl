// Sky pass 1, the transmittance LUT (Hillaire 2020, section 5.1; Bruneton 2017's
// parameterization): exp(-optical depth) from (r, mu) to the top of the atmosphere, one thread
// per texel (shaders/shared/atmosphere.h atmosphereOpticalDepth).
#version 460
#include "shared/atmosphere.h"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;

layout(set = 0, binding = 0, rgba32f) uniform writeonly image2D lutOut;
layout(std140, set = 0, binding = 1) readonly buffer AtmosphereBlock {
    AtmosphereConstants A;
};

void main() {
    ivec2 id = ivec2(gl_GlobalInvocationID.xy);
    if (id.x >= kTransmittanceLutWidth || id.y >= kTransmittanceLutHeight) return;
    float xMu = float(id.x) / float(kTransmittanceLutWidth - 1);
    float xR = float(id.y) / float(kTransmittanceLutHeight - 1);
    vec2 rmu = atmosphereTransmittanceRMu(A, xMu, xR);
    vec3 tau = atmosphereOpticalDepth(A, rmu.x, rmu.y, kTransmittanceSteps);
    imageStore(lutOut, id, vec4(exp(-tau), 1.0));
}
