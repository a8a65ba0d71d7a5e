// SSR, step 3 of 4: a blur at half resolution whose radius follows gloss (ssrBlurRadius: none
// for a mirror, up to the maximum at the roughness cut-off), over a 5 x 5 grid of taps spread to
// that radius; taps off the centre's tangent plane (another surface) or not reflective are left
// out. Runs over the listed tiles only (indirect dispatch, one 8 x 8 workgroup per tile); the rest
// of the target was cleared to "not reflective", what this pass writes there.
// Output (rgba16f): rgb blurred reflected radiance, a the centre's reflectance.
#version 460
#include "shared/ssr.h"

layout(local_size_x = 8, local_size_y = 8) in;

layout(set = 0, binding = 0) uniform sampler2D colorImage;
layout(set = 0, binding = 1) uniform sampler2D gPosition;
layout(set = 0, binding = 2) uniform sampler2D gNormal;
// Read-only storage, not uniform: lavapipe would recompile the shader for every new value
// of a uniform that steers a branch or a loop, and keep each copy (docs/gfx.md).
layout(std140, set = 0, binding = 3) readonly buffer SsrBlock {
    SsrConstants C;
};
// The tiles the mask listed (ssr_tiles.comp.glsl); one workgroup per listed tile.
layout(std430, set = 0, binding = 5) readonly buffer TileList {
    uint dispatch[4];
    uint tiles[];
};
layout(set = 0, binding = 4, rgba16f) uniform writeonly image2D blurred;

void main() {
    uint packed = tiles[gl_WorkGroupID.x];
    ivec2 h = ivec2(packed & 0xffffu, packed >> 16) * (kSsrTileSize / 2) +
              ivec2(gl_LocalInvocationID.xy);
    if (h.x >= C.size.z || h.y >= C.size.w) return;
    vec4 centre = texelFetch(colorImage, h, 0);
    if (centre.a <= 0.0) {
        imageStore(blurred, h, centre);
        return;
    }
    ivec2 px = min(h * 2, C.size.xy - 1);
    vec4 pos = texelFetch(gPosition, px, 0);
    vec4 nr = texelFetch(gNormal, px, 0);
    vec3 n = normalize(nr.xyz);
    float radius = ssrBlurRadius(nr.w, C.surface.x, C.surface.w);
    if (radius < 0.5) {
        imageStore(blurred, h, centre);
        return;
    }
    float tolerance = C.upsample.y * pos.w + 0.01;
    vec3 sum = vec3(0.0);
    float weightSum = 0.0;
    for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
            ivec2 tq = h + ivec2(round(vec2(dx, dy) * (0.5 * radius)));
            if (tq.x < 0 || tq.y < 0 || tq.x >= C.size.z || tq.y >= C.size.w) continue;
            vec4 c = texelFetch(colorImage, tq, 0);
            if (c.a <= 0.0) continue;
            vec3 tpos = texelFetch(gPosition, min(tq * 2, C.size.xy - 1), 0).xyz;
            float plane = abs(dot(tpos - pos.xyz, n));
            // Gaussian over the 5 x 5 grid (sigma = 1.25 grid steps), times the plane weight.
            float w = exp(-float(dx * dx + dy * dy) / 3.125) * maxF(0.0, 1.0 - plane / tolerance);
            sum += w * c.rgb;
            weightSum += w;
        }
    imageStore(blurred, h, vec4(weightSum > 1e-6 ? sum / weightSum : centre.rgb, centre.a));
}
