// The baker's shadow lattice on the GPU (docs/baker.md, "GPU bake"): one workgroup per 64 x 64
// tile of the bin list, each invocation owning a 4 x 4 block of its texels, loops the tile's
// triangles and keeps the smallest depth that covers each texel centre. Coverage and depth are
// shaders/shared/bake_shadow.h, the rasterizer the CPU path (src/bake/lattice.cpp) runs, and the
// minimum does not depend on the order, so the tiles equal the CPU's bit for bit.
#version 460
#include "shared/bake_shadow.h"

// Texels per invocation side: a 16 x 16 workgroup covers the 64 x 64 tile in 4 x 4 blocks (on
// lavapipe 4 x 4 measured faster than 2 x 2 in 32 x 32 and 8 x 8 in 8 x 8).
const int kBlock = 4;
layout(local_size_x = 16, local_size_y = 16) in;
layout(std140, set = 0, binding = 0) readonly buffer Params {
    BakeShadowParams params;
};
layout(std430, set = 0, binding = 1) readonly buffer Bins {
    BakeShadowBin bins[];
};
layout(std430, set = 0, binding = 2) readonly buffer TriangleIndex {
    uint triangleIndex[];
};
layout(std430, set = 0, binding = 3) readonly buffer Triangles {
    BakeLatticeTriangle triangles[];
};
layout(std430, set = 0, binding = 4) writeonly buffer TileDepths {
    float tileDepths[]; // [tile * 64 * 64 + y * 64 + x]
};

void main() {
    uint tile = params.firstTile + gl_WorkGroupID.z;
    if (tile >= params.tiles) return;
    BakeShadowBin bin = bins[tile];
    ivec2 block = ivec2(gl_LocalInvocationID.xy) * kBlock;
    float cu[kBlock];
    float cv[kBlock];
    for (int i = 0; i < kBlock; ++i) {
        cu[i] = bakeLatticeCentre(float(bin.tx * kBakeShadowTile + block.x + i), params.texel);
        cv[i] = bakeLatticeCentre(float(bin.ty * kBakeShadowTile + block.y + i), params.texel);
    }
    float depth[kBlock * kBlock];
    for (int k = 0; k < kBlock * kBlock; ++k) depth[k] = uintBitsToFloat(0x7f800000u); // +inf
    for (uint j = bin.first; j < bin.first + bin.count; ++j) {
        BakeLatticeTriangle t = triangles[triangleIndex[j]];
        // bakeLatticeCovers, its box first (for the whole block, then per texel), its three
        // edges set up once per triangle and once per row.
        float umin = min(min(t.a.x, t.a.z), t.b.x);
        float umax = max(max(t.a.x, t.a.z), t.b.x);
        float vmin = min(min(t.a.y, t.a.w), t.b.y);
        float vmax = max(max(t.a.y, t.a.w), t.b.y);
        if (cu[kBlock - 1] < umin || cu[0] > umax || cv[kBlock - 1] < vmin || cv[0] > vmax)
            continue;
        vec2 p0 = vec2(t.a.x, t.a.y);
        vec2 p1 = vec2(t.a.z, t.a.w);
        vec2 p2 = vec2(t.b.x, t.b.y);
        BakeEdgeSetup e0 = bakeEdgeSetup(p0, p1);
        BakeEdgeSetup e1 = bakeEdgeSetup(p1, p2);
        BakeEdgeSetup e2 = bakeEdgeSetup(p2, p0);
        for (int y = 0; y < kBlock; ++y) {
            if (cv[y] < vmin || cv[y] > vmax) continue;
            float r0 = bakeEdgeRow(e0, cv[y]);
            float r1 = bakeEdgeRow(e1, cv[y]);
            float r2 = bakeEdgeRow(e2, cv[y]);
            for (int x = 0; x < kBlock; ++x) {
                if (cu[x] < umin || cu[x] > umax) continue;
                if (!bakeEdgeCoversAt(e0, r0, cu[x]) || !bakeEdgeCoversAt(e1, r1, cu[x]) ||
                    !bakeEdgeCoversAt(e2, r2, cu[x]))
                    continue;
                depth[y * kBlock + x] =
                    min(depth[y * kBlock + x], bakeLatticePlaneDepth(t, vec2(cu[x], cv[y])));
            }
        }
    }
    uint base = tile * uint(kBakeShadowTile * kBakeShadowTile);
    for (int y = 0; y < kBlock; ++y)
        for (int x = 0; x < kBlock; ++x)
            tileDepths[base + uint((block.y + y) * kBakeShadowTile + block.x + x)] =
                depth[y * kBlock + x];
}
