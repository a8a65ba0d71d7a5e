// SSAO, step 2 of 3: temporal accumulation at the work resolution. The pixel's world position is
// reprojected into the previous frame; the history texel there is used when it stored the same
// surface (its distance from the previous camera matches: ssaoHistoryMatches), and this frame's
// raw estimate is averaged in with weight 1 / min(count + 1, max). Successive frames rotate the
// kernel by 0, 120 and 240 degrees and move the step jitter, so the mean gathers new samples.
// Output (rgba16f): r accumulated AO, g frames accumulated, b distance from this frame's camera.
#version 460
#include "shared/ssao.h"

layout(local_size_x = 8, local_size_y = 8) in;

layout(set = 0, binding = 0) uniform sampler2D rawAo;
layout(set = 0, binding = 1) uniform sampler2D gPosition;
layout(set = 0, binding = 2) uniform sampler2D history; // the previous frame's output
// Read-only storage, not uniform: lavapipe would recompile the shader for every new value
// of a uniform that steers a branch or a loop, and keep each copy (docs/gfx.md).
layout(std140, set = 0, binding = 3) readonly buffer SsaoBlock {
    SsaoConstants C;
};
layout(set = 0, binding = 4, rgba16f) uniform writeonly image2D accumulated;

void main() {
    ivec2 q = ivec2(gl_GlobalInvocationID.xy);
    if (q.x >= C.size.z || q.y >= C.size.w) return;
    int scale = int(C.blur.w);
    ivec2 px = min(q * scale, C.size.xy - 1);
    vec4 pos = texelFetch(gPosition, px, 0);
    if (pos.w <= 0.0) {
        imageStore(accumulated, q, vec4(1.0, 0.0, 0.0, 1.0));
        return;
    }
    vec3 p = pos.xyz;
    float raw = texelFetch(rawAo, q, 0).r;
    float count = 0.0;
    float previous = raw;
    if (C.camera.w > 0.5) {
        vec4 clip = C.prevViewProj * vec4(p, 1.0);
        if (clip.w > 1e-6) {
            vec2 uv = clip.xy / clip.w * 0.5 + 0.5;
            if (uv.x >= 0.0 && uv.y >= 0.0 && uv.x < 1.0 && uv.y < 1.0) {
                vec4 h = texelFetch(history, ivec2(uv * vec2(C.size.zw)), 0);
                if (h.b > 0.0 && ssaoHistoryMatches(h.b, length(p - C.prevCamera.xyz))) {
                    count = h.g;
                    previous = h.r;
                }
            }
        }
    }
    float maxCount = C.sampling.w;
    float ao = mix(previous, raw, ssaoHistoryWeight(count, maxCount));
    imageStore(accumulated, q, vec4(ao, minF(count + 1.0, maxCount), length(p - C.camera.xyz), 1.0));
}
