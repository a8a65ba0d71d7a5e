// Rain streaks by vertex-shader instancing (docs/rain.md): one instance per drop, 4 strip
// vertices each, expanded to the camera-facing quad of shared/rain.h rainDropCorner. Drawn with
// one indirect draw per visible cluster (firstInstance = the cluster's segment).
#version 460
#include "shared/rain.h"

// Read-only storage, not uniform: lavapipe would recompile the shader for every new value
// of a uniform that steers a branch or a loop, and keep each copy (docs/gfx.md).
layout(std140, set = 0, binding = 0) readonly buffer RainBlock {
    RainConstants C;
};
layout(std430, set = 0, binding = 1) readonly buffer Drops {
    RainDrop drops[];
};
layout(set = 0, binding = 3) uniform sampler2DArrayShadow shadowMaps; // main light's cascades

layout(location = 0) out vec2 outUv;
layout(location = 1) flat out vec4 outColour;
layout(location = 2) out float outViewDepth;

void main() {
    RainDrop d = drops[gl_InstanceIndex];
    int corner = gl_VertexIndex;
    vec3 p = rainDropCorner(C, d, corner);
    gl_Position = C.viewProj * vec4(p, 1.0);
    outUv = vec2(corner % 2 == 0 ? -1.0 : 1.0, corner < 2 ? 0.0 : 1.0);
    // The main light through its cascaded shadow maps at the drop's head (the same value at all
    // 4 corners of the drop: one lookup per vertex, no interpolation).
    outColour = rainDropColour(C, d, rainSunVisibility(shadowMaps, C, d.position));
    outViewDepth = dot(p - C.camera.xyz, C.forward.xyz);
}
