// The baker's shadow lattice on the GPU (docs/baker.md, "GPU bake"): one workgroup per 64 x 64
// tile of the bin list, each invocation owning a 4 x 4 block of its texels, loops the tile's
// triangles and keeps the smallest depth that covers each texel centre. Coverage and depth are
// shaders/shared/bake_shadow.h, the rasterizer the CPU path (src/bake/lattice.cpp) runs, and the
// minimum does not depend on the order, so the tiles equal the CPU's bit for bit.
#version 460
#include "shared/bake_shadow.h"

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
    ivec2 block = ivec2(gl_LocalInvocationID.xy) * 4;
    float cu[4];
    float cv[4];
    for (int i = 0; i < 4; ++i) {
        cu[i] = bakeLatticeCentre(float(bin.tx * kBakeShadowTile + block.x + i), params.texel);
        cv[i] = bakeLatticeCentre(float(bin.ty * kBakeShadowTile + block.y + i), params.texel);
    }
    float depth[16];
    for (int k = 0; k < 16; ++k) depth[k] = uintBitsToFloat(0x7f800000u); // +inf
    for (uint j = bin.first; j < bin.first + bin.count; ++j) {
        BakeLatticeTriangle t = triangles[triangleIndex[j]];
        // The block's centres against the triangle's box (part of bakeLatticeCovers).
        if (cu[3] < min(min(t.a.x, t.a.z), t.b.x) || cu[0] > max(max(t.a.x, t.a.z), t.b.x) ||
            cv[3] < min(min(t.a.y, t.a.w), t.b.y) || cv[0] > max(max(t.a.y, t.a.w), t.b.y))
            continue;
        for (int y = 0; y < 4; ++y)
            for (int x = 0; x < 4; ++x) {
                vec2 p = vec2(cu[x], cv[y]);
                if (bakeLatticeCovers(t, p))
                    depth[y * 4 + x] = min(depth[y * 4 + x], bakeLatticePlaneDepth(t, p));
            }
    }
    uint base = tile * uint(kBakeShadowTile * kBakeShadowTile);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x)
            tileDepths[base + uint((block.y + y) * kBakeShadowTile + block.x + x)] =
                depth[y * 4 + x];
}
