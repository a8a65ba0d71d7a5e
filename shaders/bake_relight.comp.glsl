// The baker's relight on the GPU (docs/baker.md, "GPU bake"): one dispatch per baked time
// (params.firstTime, whose shadow maps are bound), one invocation per captured hit. The shading of the hit and, from 2 bounces on, of its continuation point under the
// normalized white light, with the 2 x 2 PCF lookup of its sector's shadow map; the formulas are
// shaders/shared/bake_relight.h, the ones the CPU path (src/bake/relight.cpp) runs.
#version 460
#include "shared/bake_relight.h"

layout(local_size_x = 64) in;
layout(std140, set = 0, binding = 0) readonly buffer Params {
    BakeGpuParams params;
};
layout(std430, set = 0, binding = 1) readonly buffer Lights {
    vec4 lights[]; // per time, towards the light
};
layout(std430, set = 0, binding = 2) readonly buffer Frames {
    BakeShadowFrame frames[]; // per sector of the batch, at this time
};
layout(std430, set = 0, binding = 3) readonly buffer Depths {
    float depths[];
};
layout(std430, set = 0, binding = 4) readonly buffer HitSector {
    uint hitSector[]; // per hit: its probe's sector in the batch
};
layout(std430, set = 0, binding = 5) readonly buffer Positions {
    vec4 positions[];
};
layout(std430, set = 0, binding = 6) readonly buffer Normals {
    vec4 normals[];
};
layout(std430, set = 0, binding = 7) readonly buffer NextPositions {
    vec4 nextPositions[];
};
layout(std430, set = 0, binding = 8) readonly buffer NextNormals {
    vec4 nextNormals[];
};
layout(std430, set = 0, binding = 9) readonly buffer NextKinds {
    uint nextKind[]; // 1: the continuation hit a surface (kNextHit)
};
layout(std430, set = 0, binding = 10) writeonly buffer Shade {
    float shade[]; // [time * hits + hit]
};
layout(std430, set = 0, binding = 11) writeonly buffer ShadeNext {
    float shadeNext[];
};

float lit(BakeShadowFrame f, int x, int y, float r) {
    if (x < 0 || y < 0 || x >= int(f.width) || y >= int(f.height)) return 1.0;
    return r <= depths[f.offset + uint(y) * f.width + uint(x)] ? 1.0 : 0.0;
}

float visibility(BakeShadowFrame f, vec3 p, vec3 n, float ndotl) {
    BakeShadowTaps t = bakeShadowTaps(f, p, n, ndotl);
    float l00 = lit(f, t.xi, t.yi, t.r00);
    float l10 = lit(f, t.xi + 1, t.yi, t.r10);
    float l01 = lit(f, t.xi, t.yi + 1, t.r01);
    float l11 = lit(f, t.xi + 1, t.yi + 1, t.r11);
    return bakeShadowBlend(t, l00, l10, l01, l11);
}

void main() {
    uint h = gl_GlobalInvocationID.x;
    uint t = params.firstTime;
    if (h >= params.hits) return;
    BakeShadowFrame f = frames[hitSector[h]];
    vec3 l = lights[t].xyz;
    vec3 n = normals[h].xyz;
    float ndotl = bakeDot(n, l);
    float v = ndotl > 0.0 ? visibility(f, positions[h].xyz, n, ndotl) : 0.0;
    uint o = t * params.hits + h;
    shade[o] = bakeShade(ndotl, v, params.ambient);
    float en = 0.0;
    if (params.lightNext != 0u && nextKind[h] == 1u) {
        vec3 nn = nextNormals[h].xyz;
        float nl = bakeDot(nn, l);
        float vn = nl > 0.0 ? visibility(f, nextPositions[h].xyz, nn, nl) : 0.0;
        en = bakeShade(nl, vn, params.ambient);
    }
    shadeNext[o] = en;
}
