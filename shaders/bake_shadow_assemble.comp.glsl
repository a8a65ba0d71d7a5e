// The sector shadow maps assembled from the GPU's lattice tiles (docs/baker.md, "GPU bake"): one
// invocation per texel of each map (y: the map), copying the tile texel that holds its lattice
// texel into the depth array the relight reads (bake_relight.comp.glsl), as the CPU's
// ShadowTiles::assemble copies its tiles.
#version 460
#include "shared/bake_shadow.h"

layout(local_size_x = 64) in;
layout(std140, set = 0, binding = 0) readonly buffer Params {
    BakeShadowParams params; // tiles: the number of maps
};
layout(std430, set = 0, binding = 1) readonly buffer Maps {
    BakeShadowAssembly maps[];
};
layout(std430, set = 0, binding = 2) readonly buffer Slots {
    uint slots[];
};
layout(std430, set = 0, binding = 3) readonly buffer TileDepths {
    float tileDepths[];
};
layout(std430, set = 0, binding = 4) writeonly buffer Depths {
    float depths[];
};

void main() {
    uint m = gl_GlobalInvocationID.y;
    if (m >= params.tiles) return;
    BakeShadowAssembly a = maps[m];
    uint i = gl_GlobalInvocationID.x;
    if (i >= a.width * a.height) return;
    int x = a.x0 + int(i % a.width);
    int y = a.y0 + int(i / a.width);
    int tx = x >> 6; // floor division by the tile (64): an arithmetic shift
    int ty = y >> 6;
    uint slot = slots[a.slotOffset + uint(ty - a.ty0) * a.tilesX + uint(tx - a.tx0)];
    uint inTile = uint((y - ty * kBakeShadowTile) * kBakeShadowTile + (x - tx * kBakeShadowTile));
    depths[a.depthOffset + i] = tileDepths[slot * uint(kBakeShadowTile * kBakeShadowTile) + inTile];
}
