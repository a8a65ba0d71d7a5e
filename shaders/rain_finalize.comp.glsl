// Rain finalize (docs/rain.md): one workgroup after update and spawn. Clamps each cluster's count
// of the destination side to its segment (appends past it were dropped), and writes, on the GPU,
// the indirect arguments that use those counts: both streak draws of every cluster and the next
// frame's update dispatch. No count ever goes to the CPU to drive the simulation.
#version 460
#include "shared/rain.h"

layout(local_size_x = 16) in;

// Read-only storage, not uniform: lavapipe would recompile the shader for every new value
// of a uniform that steers a branch or a loop, and keep each copy (docs/gfx.md).
layout(std140, set = 0, binding = 0) readonly buffer RainBlock {
    RainConstants C;
};
layout(std430, set = 0, binding = 1) buffer Counters {
    uint counters[];
};

layout(push_constant) uniform Push {
    uint dstSide;
};

shared uint live[16];

void main() {
    uint c = gl_LocalInvocationID.x;
    uint cap = uint(C.counts.x);
    uint n = 0u;
    if (c < uint(kRainClusters)) {
        uint at = uint(kRainLiveBase) + dstSide * 16u + c;
        n = min(counters[at], cap);
        counters[at] = n;
        uint inst = uint(kRainDrawInstBase) + c * 4u; // 4 strip vertices, n instances
        counters[inst + 0u] = 4u;
        counters[inst + 1u] = n;
        counters[inst + 2u] = 0u;
        counters[inst + 3u] = c * cap;
        uint pts = uint(kRainDrawPointBase) + c * 4u; // n points
        counters[pts + 0u] = n;
        counters[pts + 1u] = 1u;
        counters[pts + 2u] = c * cap;
        counters[pts + 3u] = 0u;
    }
    live[c] = n;
    barrier();
    if (c == 0u) {
        uint sum = 0u, most = 0u;
        for (int k = 0; k < kRainClusters; ++k) {
            sum += live[k];
            most = max(most, live[k]);
        }
        counters[kRainStatsBase + kRainStatLive] = sum;
        counters[kRainStatsBase + kRainStatMaxCount] = most;
        counters[kRainDispatchBase + 0] = (most + 63u) / 64u;
        counters[kRainDispatchBase + 1] = uint(kRainClusters);
        counters[kRainDispatchBase + 2] = 1u;
    }
}
