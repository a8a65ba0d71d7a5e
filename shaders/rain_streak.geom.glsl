// Rain streaks by geometry shader (docs/rain.md): one point in, the camera-facing quad of
// shared/rain.h rainDropCorner out as a 4-vertex strip (the least a quad can be), or nothing when
// all four corners are outside the same clip plane (per-drop frustum culling). The drop's colour,
// main light shadowed by the sun's cascades, is evaluated here once per drop.
#version 460
#include "shared/rain.h"

layout(points) in;
layout(triangle_strip, max_vertices = 4) out;

// Read-only storage, not uniform: lavapipe would recompile the shader for every new value
// of a uniform that steers a branch or a loop, and keep each copy (docs/gfx.md).
layout(std140, set = 0, binding = 0) readonly buffer RainBlock {
    RainConstants C;
};
layout(std430, set = 0, binding = 1) readonly buffer Drops {
    RainDrop drops[];
};
layout(set = 0, binding = 3) uniform sampler2DArrayShadow shadowMaps; // main light's cascades

layout(location = 0) flat in uint inIndex[];
layout(location = 0) out vec2 outUv;
layout(location = 1) flat out vec4 outColour;
layout(location = 2) out float outViewDepth;

void main() {
    RainDrop d = drops[inIndex[0]];
    vec3 p[4];
    vec4 clip[4];
    for (int k = 0; k < 4; ++k) {
        p[k] = rainDropCorner(C, d, k);
        clip[k] = C.viewProj * vec4(p[k], 1.0);
    }
    // Vulkan clip volume: -w <= x, y <= w, 0 <= z <= w.
    bvec4 l = bvec4(false), r = bvec4(false), b = bvec4(false), t = bvec4(false);
    bvec4 n = bvec4(false), f = bvec4(false);
    for (int k = 0; k < 4; ++k) {
        l[k] = clip[k].x < -clip[k].w;
        r[k] = clip[k].x > clip[k].w;
        b[k] = clip[k].y < -clip[k].w;
        t[k] = clip[k].y > clip[k].w;
        n[k] = clip[k].z < 0.0;
        f[k] = clip[k].z > clip[k].w;
    }
    if (all(l) || all(r) || all(b) || all(t) || all(n) || all(f)) return;
    // Lit once per drop: the main light through its cascaded shadow maps at the drop's head.
    vec4 colour = rainDropColour(C, d, rainSunVisibility(shadowMaps, C, d.position));
    for (int k = 0; k < 4; ++k) {
        gl_Position = clip[k];
        outUv = vec2(k % 2 == 0 ? -1.0 : 1.0, k < 2 ? 0.0 : 1.0);
        outColour = colour;
        outViewDepth = dot(p[k] - C.camera.xyz, C.forward.xyz);
        EmitVertex();
    }
    EndPrimitive();
}
