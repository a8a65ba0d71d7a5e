// The baker's relight and projection formulas (docs/baker.md, "Relight", "Projection" and "GPU
// bake"), compiled as C++ by src/bake (the CPU path) and as GLSL by bake_relight.comp.glsl and
// bake_project.comp.glsl (the GPU path), so that both paths run the very same arithmetic.
//
// Bytes: the GPU path must give the CPU bake's bytes, so every operation here is written out in
// the order the CPU evaluates it (a dot product is (x x' + y y') + z z', as glm evaluates it) and
// every intermediate is `precise` in GLSL (SPIR-V NoContraction): otherwise the compiler may fuse
// a multiply and an add into one FMA, whose single rounding differs from the CPU's two.
#ifndef MERIDIAN_SHARED_BAKE_RELIGHT_H
#define MERIDIAN_SHARED_BAKE_RELIGHT_H

#include "common.h"

#ifdef __cplusplus
#define BAKE_PRECISE
#else
#define BAKE_PRECISE precise
#endif

MERIDIAN_SHARED_BEGIN

// The receiver-plane depth bias of the shadow lookup (Isidoro, "Shadow mapping: GPU-based tips and
// techniques", GDC 2006; docs/baker.md, "Relight"): the slope 1 / n.l is clamped at grazing light,
// p is moved along its normal and a constant bias is taken off the receiver depth (metres).
SHARED_CONST float kBakeMaxReceiverSlope = 8.0;
SHARED_CONST float kBakeNormalOffset = 0.01;
SHARED_CONST float kBakeDepthBias = 0.02;

// glm::dot's order of operations, without contraction.
SHARED_FN float bakeDot(vec3 a, vec3 b) {
    BAKE_PRECISE float xy = a.x * b.x + a.y * b.y;
    BAKE_PRECISE float s = xy + a.z * b.z;
    return s;
}

// One orthographic shadow map's frame, as the lookup needs it (std430: 80 bytes). x0, y0 are the
// lattice index of texel (0, 0) as floats (float(int64) on the CPU), invTexel is 1 / texel
// computed by the CPU, `offset` where the map's depths start in the GPU's depth array.
struct BakeShadowFrame {
    vec4 light; // towards the light (xyz)
    vec4 axisU;
    vec4 axisV;
    float texel;
    float invTexel;
    float top; // depth(p) = top - dot(p, light)
    float x0;
    float y0;
    uint width;
    uint height;
    uint offset;
};
SHARED_SIZE_CHECK(BakeShadowFrame, 80);

// The four 2 x 2 PCF taps of a lookup: texel (xi, yi) and its three neighbours, the bilinear
// weights, and the receiver's depth at each tap (its own plane extended there).
struct BakeShadowTaps {
    int xi;
    int yi;
    float wx;
    float wy;
    float r00;
    float r10;
    float r01;
    float r11;
};

// The taps for point p with normal n (facing the probe's side, ndotl = dot(n, light) > 0).
SHARED_FN BakeShadowTaps bakeShadowTaps(BakeShadowFrame f, vec3 p, vec3 n, float ndotl) {
    vec3 light = vec3(f.light.x, f.light.y, f.light.z);
    vec3 axisU = vec3(f.axisU.x, f.axisU.y, f.axisU.z);
    vec3 axisV = vec3(f.axisV.x, f.axisV.y, f.axisV.z);
    BAKE_PRECISE vec3 q = p + n * kBakeNormalOffset;
    BAKE_PRECISE float depthQ = f.top - bakeDot(q, light) - kBakeDepthBias;
    BAKE_PRECISE float slope = min(kBakeMaxReceiverSlope, 1.0f / max(ndotl, float(1e-4)));
    // Receiver depth change per texel step along U and V.
    BAKE_PRECISE float du = bakeDot(n, axisU) * f.texel * slope;
    BAKE_PRECISE float dv = bakeDot(n, axisV) * f.texel * slope;
    BAKE_PRECISE float fx = bakeDot(q, axisU) * f.invTexel - 0.5f - f.x0;
    BAKE_PRECISE float fy = bakeDot(q, axisV) * f.invTexel - 0.5f - f.y0;
    float x0f = floor(fx);
    float y0f = floor(fy);
    BakeShadowTaps t;
    t.wx = fx - x0f;
    t.wy = fy - y0f;
    t.xi = int(x0f);
    t.yi = int(y0f);
    // Tap (xi + i, yi + j) lies (i - wx, j - wy) texels from q.
    BAKE_PRECISE float r00 = depthQ - t.wx * du - t.wy * dv;
    BAKE_PRECISE float r10 = r00 + du;
    BAKE_PRECISE float r01 = r00 + dv;
    BAKE_PRECISE float r11 = r00 + du + dv;
    t.r00 = r00;
    t.r10 = r10;
    t.r01 = r01;
    t.r11 = r11;
    return t;
}

// The bilinear blend of the four taps' lit (1) / shadowed (0) results.
SHARED_FN float bakeShadowBlend(BakeShadowTaps t, float l00, float l10, float l01, float l11) {
    BAKE_PRECISE float a = l00 + t.wx * (l10 - l00);
    BAKE_PRECISE float b = l01 + t.wx * (l11 - l01);
    BAKE_PRECISE float v = a + t.wy * (b - a);
    return v;
}

// The irradiance of a captured surface under the normalized white light (docs/baker.md,
// "Shading"): max(0, n.l) * V + ambient, with V the visibility (read only where n.l > 0).
SHARED_FN float bakeShade(float ndotl, float visibility, float ambient) {
    BAKE_PRECISE float e = ambient;
    if (ndotl > 0.0f) e = e + ndotl * visibility;
    return e;
}

// Real spherical harmonics up to l = 2 (Ramamoorthi and Hanrahan, "An efficient representation
// for irradiance environment maps", SIGGRAPH 2001, eq. 3), coefficient i of unit direction d.
SHARED_FN float bakeShBasis(vec3 d, int i) {
    BAKE_PRECISE float y = 0.282095f;
    if (i == 1) y = 0.488603f * d.y;
    if (i == 2) y = 0.488603f * d.z;
    if (i == 3) y = 0.488603f * d.x;
    if (i == 4) y = 1.092548f * d.x * d.y;
    if (i == 5) y = 1.092548f * d.y * d.z;
    if (i == 6) y = 0.315392f * (3.0f * d.z * d.z - 1.0f);
    if (i == 7) y = 1.092548f * d.x * d.z;
    if (i == 8) y = 0.546274f * (d.x * d.x - d.y * d.y);
    return y;
}

// The parameters of one GPU relight or projection dispatch, a std140 read-only storage block
// (docs/gfx.md, "lavapipe and uniform inlining: every per-frame constant block is a read-only
// storage buffer").
struct BakeGpuParams {
    uint hits;      // hits in the dispatch
    uint probes;    // probes in the dispatch
    uint times;     // baked times
    uint lightNext; // 1: shade the continuation points too (2 bounces or more)
    float ambient;
    float invPi;    // 1 / pi as the CPU rounds it
    uint firstTime; // the relight's time (one dispatch per time)
    uint pad1;
};
SHARED_SIZE_CHECK(BakeGpuParams, 32);

// Floats per probe and time that the projection sums (src/bake/relight.cpp, kStride): bounce 1 in
// the basis [0, 12), as an SH field [12, 39); bounce 2 in the basis [39, 51), as a field [51, 78).
SHARED_CONST uint kBakeSumStride = 78;

MERIDIAN_SHARED_END

#endif
