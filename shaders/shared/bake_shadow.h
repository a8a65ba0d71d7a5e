// The baker's shadow lattice rasterizer (docs/baker.md, "Relight" and "GPU bake"), compiled as
// C++ by src/bake (the CPU path: ShadowTiles) and as GLSL by bake_shadow.comp.glsl (the GPU
// path), so that both render the very same depths.
//
// The lattice is the orthographic first-hit depth along the light: texel (X, Y) has its centre at
// u = (X + 0.5) texel along axisU, v = (Y + 0.5) texel along axisV, and holds the smallest
// depth = top - dot(p, light) over the triangles covering that centre (+inf where none does):
// what a ray from the lattice's top along -light hits first. The minimum is exact and does not
// depend on the order of the triangles, so the CPU (tiles in parallel) and the GPU (one workgroup
// per tile) give the same float.
//
// Coverage: exact edge functions in a fixed order, with the top-left tie rule (Pineda, "A
// parallel algorithm for polygon rasterization", SIGGRAPH 1988; the rule as D3D10 and Vulkan
// state it), so that a texel centre on an edge two triangles share is covered by exactly one of
// them. Each edge function is evaluated from the edge's lexicographically smaller end, so the two
// triangles sharing an edge compute the same magnitude with opposite signs. Only additions,
// subtractions, multiplications and comparisons run here (each correctly rounded in IEEE single
// precision on the CPU and by the Vulkan spec on any GPU; no division, whose GPU precision is
// 2.5 ULP): the triangle's plane gradients are computed by the CPU once (bakeLatticeTriangle's
// caller, src/bake/lattice.cpp) and uploaded. `precise` (SPIR-V NoContraction) keeps the GPU
// from fusing a multiply and an add; the C++ file is compiled with -ffp-contract=off.
#ifndef MERIDIAN_SHARED_BAKE_SHADOW_H
#define MERIDIAN_SHARED_BAKE_SHADOW_H

#include "common.h"

#ifdef __cplusplus
#define BAKE_SHADOW_PRECISE
#else
#define BAKE_SHADOW_PRECISE precise
#endif

MERIDIAN_SHARED_BEGIN

// Texels per side of a lattice tile (ShadowTiles::kTile), the GPU's workgroup tile;
// bake_shadow_assemble.comp divides by it with a shift of 6.
SHARED_CONST int kBakeShadowTile = 64;

// One triangle projected to light space, counter-clockwise in (u, v) (back faces turned, as the
// lattice's rays hit both sides), std430: 48 bytes. Depth over the triangle's plane is
// d0 + (u - u0) ddu + (v - v0) ddv; the box is the exact min / max of the vertices' u and v.
struct BakeLatticeTriangle {
    vec4 a; // u0, v0, u1, v1
    vec4 b; // u2, v2, d0, ddu
    vec4 c; // ddv, 0, 0, 0
};
SHARED_SIZE_CHECK(BakeLatticeTriangle, 48);

// A lattice coordinate's texel centre in metres: (index + 0.5) texel (index as a float: exact
// below 2^24 texels).
SHARED_FN float bakeLatticeCentre(float index, float texel) {
    BAKE_SHADOW_PRECISE float c = (index + 0.5f) * texel;
    return c;
}

// One edge a -> b of a counter-clockwise triangle (v up), set up once for many texel centres:
// its lexicographically smaller end s, the direction from s to the other end, the sign that
// turns the function back to a -> b, and whether a centre on it is covered (top-left rule: a
// left edge goes down, b.y < a.y; a top edge is horizontal and goes left).
struct BakeEdgeSetup {
    vec2 s;
    float ex;
    float ey;
    float sign;
    bool inclusive;
};

SHARED_FN BakeEdgeSetup bakeEdgeSetup(vec2 a, vec2 b) {
    bool swap = b.x < a.x || (b.x == a.x && b.y < a.y);
    BakeEdgeSetup e;
    e.s = swap ? b : a;
    vec2 other = swap ? a : b;
    BAKE_SHADOW_PRECISE float ex = other.x - e.s.x;
    BAKE_SHADOW_PRECISE float ey = other.y - e.s.y;
    e.ex = ex;
    e.ey = ey;
    e.sign = swap ? -1.0f : 1.0f;
    e.inclusive = b.y < a.y || (b.y == a.y && b.x < a.x);
    return e;
}

// The part of the edge function that depends on the row only: ex (p.y - s.y).
SHARED_FN float bakeEdgeRow(BakeEdgeSetup e, float py) {
    BAKE_SHADOW_PRECISE float r = e.ex * (py - e.s.y);
    return r;
}

// Whether the centre (px, row's py) is covered on this edge's side: the edge function of a -> b,
// sign (ex (p.y - s.y) - ey (p.x - s.x)), evaluated from the smaller end so that edge b -> a
// gives exactly its negative; inside when positive, on the edge when 0.
SHARED_FN bool bakeEdgeCoversAt(BakeEdgeSetup e, float row, float px) {
    BAKE_SHADOW_PRECISE float w = row - e.ey * (px - e.s.x);
    float signedW = e.sign * w; // exact: a sign change
    if (signedW > 0.0f) return true;
    if (signedW < 0.0f) return false;
    return e.inclusive;
}

// The edge function of p against edge a -> b, (b - a) x (p - a) as bakeEdgeCoversAt evaluates
// it, positive on the edge's left.
SHARED_FN float bakeEdge(vec2 a, vec2 b, vec2 p) {
    BakeEdgeSetup e = bakeEdgeSetup(a, b);
    BAKE_SHADOW_PRECISE float w = bakeEdgeRow(e, p.y) - e.ey * (p.x - e.s.x);
    return e.sign * w;
}

// Whether triangle t covers the texel centre p = (u, v): inside its box (exact comparisons: what
// lets a caller skip texels outside it) and on the inner side of all three edges.
SHARED_FN bool bakeLatticeCovers(BakeLatticeTriangle t, vec2 p) {
    vec2 p0 = vec2(t.a.x, t.a.y);
    vec2 p1 = vec2(t.a.z, t.a.w);
    vec2 p2 = vec2(t.b.x, t.b.y);
    if (p.x < min(min(p0.x, p1.x), p2.x) || p.x > max(max(p0.x, p1.x), p2.x)) return false;
    if (p.y < min(min(p0.y, p1.y), p2.y) || p.y > max(max(p0.y, p1.y), p2.y)) return false;
    BakeEdgeSetup e0 = bakeEdgeSetup(p0, p1);
    BakeEdgeSetup e1 = bakeEdgeSetup(p1, p2);
    BakeEdgeSetup e2 = bakeEdgeSetup(p2, p0);
    return bakeEdgeCoversAt(e0, bakeEdgeRow(e0, p.y), p.x) &&
           bakeEdgeCoversAt(e1, bakeEdgeRow(e1, p.y), p.x) &&
           bakeEdgeCoversAt(e2, bakeEdgeRow(e2, p.y), p.x);
}

// The depth of triangle t's plane at p (meaningful where t covers p).
SHARED_FN float bakeLatticePlaneDepth(BakeLatticeTriangle t, vec2 p) {
    BAKE_SHADOW_PRECISE float du = p.x - t.a.x;
    BAKE_SHADOW_PRECISE float dv = p.y - t.a.y;
    BAKE_SHADOW_PRECISE float d = t.b.z + du * t.b.w;
    BAKE_SHADOW_PRECISE float depth = d + dv * t.c.x;
    return depth;
}

// The parameters of one GPU lattice dispatch (a std140 read-only storage block): tiles
// [firstTile, firstTile + tiles) of the bin list, one workgroup each.
struct BakeShadowParams {
    float texel;
    uint firstTile;
    uint tiles;
    uint pad0;
};
SHARED_SIZE_CHECK(BakeShadowParams, 16);

// One tile of the GPU's bin list (std430: 16 bytes): its lattice tile coordinates and its
// triangles [first, first + count) of the triangle index list.
struct BakeShadowBin {
    int tx;
    int ty;
    uint first;
    uint count;
};
SHARED_SIZE_CHECK(BakeShadowBin, 16);

// Where one sector's map is assembled from the tiles on the GPU (std430: 48 bytes): map texel
// (x, y) of the width x height map is lattice texel (x0 + x, y0 + y), held in tile slot
// slots[slotOffset + (ty - ty0) * tilesX + (tx - tx0)] of the tile depths, and goes to
// depths[depthOffset + y * width + x].
struct BakeShadowAssembly {
    int x0;
    int y0;
    int tx0;
    int ty0;
    uint tilesX;
    uint slotOffset;
    uint depthOffset;
    uint width;
    uint height;
    uint pad0;
    uint pad1;
    uint pad2;
};
SHARED_SIZE_CHECK(BakeShadowAssembly, 48);

MERIDIAN_SHARED_END

#endif
