// Rain spawn (docs/rain.md): appends this frame's new drops on top of each of the 9 clusters, at
// random positions from the precomputed random buffer (shared/rain.h spawn hashing: spawn key ->
// two entries, combined), masked by the rain-occlusion map (no drop starts under a roof). A new
// drop falls at its terminal speed, carried by the wind. Dispatched as (spawns / 64, 9).
#version 460
#include "shared/rain.h"

layout(local_size_x = 64) in;

// Read-only storage, not uniform: lavapipe would recompile the shader for every new value
// of a uniform that steers a branch or a loop, and keep each copy (docs/gfx.md).
layout(std140, set = 0, binding = 0) readonly buffer RainBlock {
    RainConstants C;
};
layout(std430, set = 0, binding = 1) readonly buffer Randoms {
    vec4 randoms[];
};
layout(std430, set = 0, binding = 2) writeonly buffer Destination {
    RainDrop dst[];
};
layout(std430, set = 0, binding = 3) buffer Counters {
    uint counters[];
};
layout(std430, set = 0, binding = 4) readonly buffer RainMap {
    float rainMap[];
};

layout(push_constant) uniform Push {
    uint dstSide;
};

void main() {
    int cluster = int(gl_WorkGroupID.y);
    uint i = gl_GlobalInvocationID.x;
    uint perCluster = uint(C.counts.y);
    if (i >= perCluster) return;
    uint key = uint(C.counts.z) + uint(cluster) * perCluster + i;
    uint seed = uint(C.counts.w);
    uint mask = uint(C.rainMapSize.z);
    vec4 r = rainCombineRandom(randoms[rainRandomIndexA(key, seed, mask)],
                               randoms[rainRandomIndexB(key, seed, mask)]);
    vec2 xy = rainClusterCorner(cluster, C.window.xy, C.window.z) + r.xy * C.window.z;
    vec3 p = vec3(xy, mix(C.heights.z, C.heights.w, r.z));
    int c = rainClusterOf(p, C.window.xy, C.window.z);
    if (c < 0) return;

    ivec2 size = C.rainMapSize.xy;
    if (size.x > 0) {
        ivec2 t = rainMapTexel(p.xy, C.rainMap.xy, C.rainMap.z);
        if (rainMapInside(t, size) && rainCovered(p.z, rainMap[t.y * size.x + t.x], C.rainMap.w)) {
            atomicAdd(counters[kRainStatsBase + kRainStatMasked], 1u);
            return;
        }
    }
    float mass = rainMassOfRadius(rainSpawnRadius(r.w, C.drops.x, C.drops.y));
    RainDrop d;
    d.position = p;
    d.mass = mass;
    d.velocity = vec3(C.wind.xy, 0.0) - vec3(0.0, 0.0, rainTerminalSpeed(mass, C.wind.w));
    d.life = 0.0;
    d.id = key;
    d.flags = 0u;
    d.pad0 = 0u;
    d.pad1 = 0u;
    uint cap = uint(C.counts.x);
    uint slot = atomicAdd(counters[kRainLiveBase + int(dstSide) * 16 + c], 1u);
    if (slot >= cap) {
        atomicAdd(counters[kRainStatsBase + kRainStatOverflow], 1u);
        return;
    }
    dst[uint(c) * cap + slot] = d;
    atomicAdd(counters[kRainStatsBase + kRainStatSpawned], 1u);
}
