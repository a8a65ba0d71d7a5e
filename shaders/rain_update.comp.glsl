// Rain update (docs/rain.md): integrates every live drop and splash droplet of the source side
// one step (shared/rain.h rainStepVelocity / rainStepPosition), kills what left the cluster window,
// went under cover (the rain map) or ran out of life, turns a drop whose step crossed the visible
// surface (screen-space collision against the G-buffer's depth) into exactly 6 splash droplets at
// the hit point, and appends the survivors to the destination side (ping-pong), by cluster.
// Dispatched indirectly: x covers the largest cluster count of the source side, y the 9 clusters.
#version 460
#include "shared/rain.h"

layout(local_size_x = 64) in;

// Read-only storage, not uniform: lavapipe would recompile the shader for every new value
// of a uniform that steers a branch or a loop, and keep each copy (docs/gfx.md).
layout(std140, set = 0, binding = 0) readonly buffer RainBlock {
    RainConstants C;
};
layout(std430, set = 0, binding = 1) readonly buffer Source {
    RainDrop src[];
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
layout(set = 0, binding = 5) uniform sampler2D gPosition; // xyz world, w distance (0: none)

layout(push_constant) uniform Push {
    uint srcSide;
    uint dstSide;
};

bool covered(vec3 p) {
    ivec2 size = C.rainMapSize.xy;
    if (size.x == 0) return false;
    ivec2 t = rainMapTexel(p.xy, C.rainMap.xy, C.rainMap.z);
    if (!rainMapInside(t, size)) return false;
    return rainCovered(p.z, rainMap[t.y * size.x + t.x], C.rainMap.w);
}

void stat(int which, uint n) {
    atomicAdd(counters[kRainStatsBase + which], n);
}

void append(int cluster, RainDrop d) {
    uint cap = uint(C.counts.x);
    uint slot = atomicAdd(counters[kRainLiveBase + int(dstSide) * 16 + cluster], 1u);
    if (slot >= cap) {
        stat(kRainStatOverflow, 1u);
        return;
    }
    dst[uint(cluster) * cap + slot] = d;
}

void main() {
    int cluster = int(gl_WorkGroupID.y);
    uint i = gl_GlobalInvocationID.x;
    uint cap = uint(C.counts.x);
    uint n = min(counters[kRainLiveBase + int(srcSide) * 16 + cluster], cap);
    if (i >= n) return;
    RainDrop d = src[uint(cluster) * cap + i];
    float dt = C.camera.w;
    vec3 cam = C.camera.xyz;
    bool splash = rainIsSplash(d);

    vec3 v1 = rainStepVelocity(d.velocity, d.mass, C.wind.xyz, C.wind.w, dt);
    vec3 p1 = rainStepPosition(d.position, v1, dt);
    if (splash) {
        d.life -= dt;
        if (d.life <= 0.0) return;
    }
    int c1 = rainClusterOf(p1, C.window.xy, C.window.z);
    if (c1 < 0 || p1.z < C.heights.x) return; // left the window
    if (covered(p1)) {
        stat(kRainStatCovered, 1u);
        return;
    }

    if (!splash) {
        ivec2 px1 = rainPixelOfClip(C.viewProj * vec4(p1, 1.0), C.extent.xy);
        if (px1.x >= 0) {
            vec4 s1 = texelFetch(gPosition, px1, 0);
            float thickness = max(C.forward.w, 2.0 * length(v1) * dt);
            if (rainBehind(distance(p1, cam), s1.w, thickness)) {
                ivec2 px0 = rainPixelOfClip(C.viewProj * vec4(d.position, 1.0), C.extent.xy);
                bool crossed = px0.x < 0 ||
                               rainInFront(distance(d.position, cam), texelFetch(gPosition, px0, 0).w);
                if (crossed) {
                    vec3 hit = s1.xyz;
                    int ch = rainClusterOf(hit, C.window.xy, C.window.z);
                    if (ch < 0) return; // the surface is outside the window
                    if (covered(hit)) {
                        stat(kRainStatCovered, 1u);
                        return;
                    }
                    stat(kRainStatCollided, 1u);
                    uint base = atomicAdd(counters[kRainLiveBase + int(dstSide) * 16 + ch],
                                          uint(kRainSplashCount));
                    uint written = 0u;
                    for (int j = 0; j < kRainSplashCount; ++j) {
                        uint slot = base + uint(j);
                        if (slot >= cap) continue;
                        RainDrop s;
                        s.position = hit + vec3(0.0, 0.0, C.splash.w);
                        s.mass = d.mass * C.splash.z / float(kRainSplashCount);
                        s.velocity = rainSplashVelocity(d.id, j, C.splash.x, C.splash.y);
                        s.life = C.window.w;
                        s.id = d.id;
                        s.flags = kRainSplashFlag | (uint(j) << 1u);
                        s.pad0 = 0u;
                        s.pad1 = 0u;
                        dst[uint(ch) * cap + slot] = s;
                        ++written;
                    }
                    stat(kRainStatSplashes, written);
                    if (written < uint(kRainSplashCount))
                        stat(kRainStatOverflow, uint(kRainSplashCount) - written);
                    return;
                }
            }
        }
    }
    d.position = p1;
    d.velocity = v1;
    append(c1, d);
}
