// Rain streak fragments (docs/rain.md), for both paths: the drop's radiance (main light + sky,
// shared/rain.h rainDropColour), fogged like any particle with the fog volume's apply function
// (shared/fog.h fogVolumeCoord + fogApply), written premultiplied into the rain layer, which
// compose lays over the fogged frame: a soft profile across the streak, brighter at the head.
// Premultiplied particles fogged one by one composite exactly: with a drop of opacity a in front
// of a fogged background, (1 - a)(B T_b + S_b) + a (L T + S) = S + T ((1 - a)(B T' + S') + a L).
#version 460
#include "shared/fog.h"
#include "shared/rain.h"

// Read-only storage, not uniform: lavapipe would recompile the shader for every new value
// of a uniform that steers a branch or a loop, and keep each copy (docs/gfx.md).
layout(std140, set = 0, binding = 0) readonly buffer RainBlock {
    RainConstants C;
};
layout(set = 0, binding = 2) uniform sampler3D fogVolume;

layout(location = 0) in vec2 inUv;
layout(location = 1) flat in vec4 inColour;
layout(location = 2) in float inViewDepth;
layout(location = 0) out vec4 outRain;

void main() {
    float across = 1.0 - inUv.x * inUv.x;
    float along = 0.35 + 0.65 * inUv.y;
    float a = clamp(inColour.a * across * along, 0.0, 1.0);
    vec3 radiance = inColour.rgb;
    if (C.fog.w > 0.5) {
        vec2 uv = gl_FragCoord.xy / C.extent.zw;
        vec4 froxel = texture(fogVolume, fogVolumeCoord(uv, inViewDepth, C.fog.x, C.fog.y, C.fog.z));
        radiance = fogApply(radiance, froxel);
    }
    outRain = vec4(radiance * a, a);
}
