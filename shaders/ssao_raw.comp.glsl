// SSAO, step 1 of 3: this frame's raw estimate at the work resolution (full or half). For each
// pixel, `taps` cosine-distributed directions from the rotated spiral (shaders/shared/ssao.h)
// are marched in `steps` jittered steps over (0, r]; a direction counts as occluded when a step
// lands behind the visible surface (ssaoOccludes). AO = the fraction of unoccluded taps.
// Output (rgba16f): r = raw AO.
#version 460
#include "shared/ssao.h"

layout(local_size_x = 8, local_size_y = 8) in;

layout(set = 0, binding = 0) uniform sampler2D gPosition; // xyz world position, w distance (0: sky)
layout(set = 0, binding = 1) uniform sampler2D gNormal;   // xyz world normal
// Read-only storage, not uniform: lavapipe would recompile the shader for every new value
// of a uniform that steers a branch or a loop, and keep each copy (docs/gfx.md).
layout(std140, set = 0, binding = 2) readonly buffer SsaoBlock {
    SsaoConstants C;
};
layout(set = 0, binding = 3, rgba16f) uniform writeonly image2D rawAo;

void main() {
    ivec2 q = ivec2(gl_GlobalInvocationID.xy);
    if (q.x >= C.size.z || q.y >= C.size.w) return;
    int scale = int(C.blur.w);
    ivec2 px = min(q * scale, C.size.xy - 1);
    vec4 pos = texelFetch(gPosition, px, 0);
    if (pos.w <= 0.0) {
        imageStore(rawAo, q, vec4(1.0));
        return;
    }
    vec3 p = pos.xyz;
    vec3 n = normalize(texelFetch(gNormal, px, 0).xyz);
    vec3 t = ssaoTangent(n);
    vec3 b = cross(n, t);
    vec3 camera = C.camera.xyz;
    float radius = C.params.x;
    float thickness = C.params.y;
    float planeEps = 0.01 * radius;
    int taps = int(C.sampling.x);
    int steps = int(C.sampling.y);
    float rotation = ssaoPixelRotation(px.x, px.y) + C.params.w;
    float noise = ssaoInterleavedNoise(float(px.x), float(px.y));
    vec2 fullSize = vec2(C.size.xy);

    int occluded = 0;
    for (int i = 0; i < taps; ++i) {
        vec3 d = ssaoTapDirection(i, taps, C.params.z, rotation);
        vec3 w = t * d.x + b * d.y + n * d.z;
        // Step offsets in (0, 1]: per pixel, per tap (golden-ratio sequence) and per frame.
        float jitter = fract(noise + C.sampling.z + 0.61803398875 * float(i));
        for (int k = 0; k < steps; ++k) {
            // The last step lies at r itself: an occluder that a direction meets within r and
            // that is thick (a wall, the ground) still contains the point at r, so pinning the
            // last step makes the test exact for thick occluders. A jittered last step
            // (r (n - jitter) / n) misses every hit beyond it and biased AO upwards by ~0.04.
            float s = k == steps - 1 ? radius : radius * (float(k) + 1.0 - jitter) / float(steps);
            vec3 x = p + w * s;
            vec4 clip = C.viewProj * vec4(x, 1.0);
            if (clip.w <= 1e-6) break;
            vec2 uv = clip.xy / clip.w * 0.5 + 0.5;
            if (uv.x < 0.0 || uv.y < 0.0 || uv.x >= 1.0 || uv.y >= 1.0) break; // no information
            ivec2 sp = ivec2(uv * fullSize);
            vec4 qpos = texelFetch(gPosition, sp, 0);
            vec3 nq = texelFetch(gNormal, sp, 0).xyz;
            if (ssaoOccludes(x, camera, qpos.xyz, nq, qpos.w, thickness, planeEps)) {
                ++occluded;
                break;
            }
        }
    }
    float ao = 1.0 - float(occluded) / float(taps);
    imageStore(rawAo, q, vec4(ao, ao, ao, 1.0));
}
