// The baker's per-time projection on the GPU (docs/baker.md, "GPU bake"): one invocation per probe
// and baked time sums, over the probe's hits in cube texel order (the CPU's order, so the sums are
// the CPU's bytes), the shaded hits times the per-hit products of src/bake/relight.cpp's layout
// (kBakeSumStride): bounce 1 in the basis and as an SH field, bounce 2 likewise. The CPU then adds
// the time-independent terms (surfaces 3 and on through the probe's fields, the sky set).
#version 460
#include "shared/bake_relight.h"

layout(local_size_x = 64) in;
layout(std140, set = 0, binding = 0) readonly buffer Params {
    BakeGpuParams params;
};
layout(std430, set = 0, binding = 1) readonly buffer CubeDirections {
    vec4 cubeDirection[]; // per cube texel
};
layout(std430, set = 0, binding = 2) readonly buffer CubeSolidAngles {
    float cubeSolidAngle[];
};
layout(std430, set = 0, binding = 3) readonly buffer CubeBasisWeights {
    vec4 cubeBasisWeight[];
};
layout(std430, set = 0, binding = 4) readonly buffer ProbeHits {
    uvec2 probeHits[]; // per probe: first hit, hit count
};
layout(std430, set = 0, binding = 5) readonly buffer HitTexels {
    uint hitTexel[];
};
layout(std430, set = 0, binding = 6) readonly buffer Albedos {
    vec4 albedos[];
};
layout(std430, set = 0, binding = 7) readonly buffer NextAlbedos {
    vec4 nextAlbedos[];
};
layout(std430, set = 0, binding = 8) readonly buffer NextKinds {
    uint nextKind[];
};
layout(std430, set = 0, binding = 9) readonly buffer Shade {
    float shade[]; // [time * hits + hit]
};
layout(std430, set = 0, binding = 10) readonly buffer ShadeNext {
    float shadeNext[];
};
layout(std430, set = 0, binding = 11) writeonly buffer Sums {
    float sums[]; // [(probe * times + time) * kBakeSumStride + j]
};

void main() {
    uint p = gl_GlobalInvocationID.x;
    uint t = gl_GlobalInvocationID.y;
    if (p >= params.probes || t >= params.times) return;
    precise float acc[78];
    for (int j = 0; j < 78; ++j) acc[j] = 0.0;
    uvec2 range = probeHits[p];
    for (uint k = 0u; k < range.y; ++k) {
        uint h = range.x + k;
        uint texel = hitTexel[h];
        vec3 d = cubeDirection[texel].xyz;
        float sa = cubeSolidAngle[texel];
        vec4 wb = cubeBasisWeight[texel];
        precise vec3 a = albedos[h].xyz * params.invPi;
        precise vec3 a2 = nextKind[h] == 1u ? a * nextAlbedos[h].xyz : vec3(0.0);
        float s = shade[t * params.hits + h];
        float sn = shadeNext[t * params.hits + h];
        precise float y[9];
        for (int i = 0; i < 9; ++i) y[i] = bakeShBasis(d, i) * sa;
        for (int c = 0; c < 3; ++c) {
            for (int b = 0; b < 4; ++b) {
                precise float w1 = a[c] * wb[b];
                precise float w2 = a2[c] * wb[b];
                acc[c * 4 + b] = acc[c * 4 + b] + s * w1;
                acc[39 + c * 4 + b] = acc[39 + c * 4 + b] + sn * w2;
            }
            for (int i = 0; i < 9; ++i) {
                precise float w1 = a[c] * y[i];
                precise float w2 = a2[c] * y[i];
                acc[12 + c * 9 + i] = acc[12 + c * 9 + i] + s * w1;
                acc[51 + c * 9 + i] = acc[51 + c * 9 + i] + sn * w2;
            }
        }
    }
    uint o = (p * params.times + t) * kBakeSumStride;
    for (int j = 0; j < 78; ++j) sums[o + uint(j)] = acc[j];
}
