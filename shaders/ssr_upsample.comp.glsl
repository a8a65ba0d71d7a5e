// SSR, step 4 of 4: upsampling to full resolution. Each pixel computes its own reflectance and
// takes the 4 nearest half-resolution samples with bilinear weights, rejecting those whose
// reflectance differs from its own by more than the tolerance (another material, wetness or
// angle) or that lie off its tangent plane (another surface). With nothing left it falls back to
// the sky in its own reflected direction, occluded by its world AO.
// Runs over the listed tiles only (indirect dispatch, one 16 x 16 workgroup per tile): a tile the
// mask left out has no reflective pixel, and the target was cleared to 0 there beforehand.
// Output (rgba16f): rgb reflected radiance, a reflectance (0 where nothing is reflective).
#version 460
#include "shared/sky.h"
#include "shared/ssr.h"

layout(local_size_x = 16, local_size_y = 16) in;

layout(set = 0, binding = 0) uniform sampler2D blurred;
layout(set = 0, binding = 1) uniform sampler2D gPosition;
layout(set = 0, binding = 2) uniform sampler2D gNormal;
layout(set = 0, binding = 3) uniform sampler2D skyLayer; // a: world AO
// Read-only storage, not uniform: lavapipe would recompile the shader for every new value
// of a uniform that steers a branch or a loop, and keep each copy (docs/gfx.md).
layout(std140, set = 0, binding = 4) readonly buffer SsrBlock {
    SsrConstants C;
};
// The tiles the mask listed (ssr_tiles.comp.glsl); one workgroup per listed tile.
layout(std430, set = 0, binding = 6) readonly buffer TileList {
    uint dispatch[4];
    uint tiles[];
};
layout(set = 0, binding = 5, rgba16f) uniform writeonly image2D result;

void main() {
    uint packed = tiles[gl_WorkGroupID.x];
    ivec2 px = ivec2(packed & 0xffffu, packed >> 16) * kSsrTileSize + ivec2(gl_LocalInvocationID.xy);
    if (px.x >= C.size.x || px.y >= C.size.y) return;
    vec4 pos = texelFetch(gPosition, px, 0);
    if (pos.w <= 0.0) {
        imageStore(result, px, vec4(0.0));
        return;
    }
    vec4 nr = texelFetch(gNormal, px, 0);
    vec3 n = normalize(nr.xyz);
    vec3 v = normalize(pos.xyz - C.camera.xyz);
    float reflectance = ssrReflectance(dot(n, -v), nr.w, C.surface.y, C.surface.x);
    if (reflectance <= C.surface.z) {
        imageStore(result, px, vec4(0.0));
        return;
    }
    vec2 hc = (vec2(px) + 0.5) * 0.5 - 0.5;
    ivec2 h0 = ivec2(floor(hc));
    vec2 f = hc - vec2(h0);
    float tolerance = C.upsample.y * pos.w + 0.01;
    vec3 sum = vec3(0.0);
    float weightSum = 0.0;
    for (int k = 0; k < 4; ++k) {
        ivec2 o = ivec2(k & 1, k >> 1);
        ivec2 hq = clamp(h0 + o, ivec2(0), C.size.zw - 1);
        vec4 s = texelFetch(blurred, hq, 0);
        if (s.a <= 0.0 || abs(s.a - reflectance) > C.upsample.x * reflectance) continue;
        vec3 tpos = texelFetch(gPosition, min(hq * 2, C.size.xy - 1), 0).xyz;
        if (abs(dot(tpos - pos.xyz, n)) > tolerance) continue;
        float w = (o.x == 1 ? f.x : 1.0 - f.x) * (o.y == 1 ? f.y : 1.0 - f.y) + 1e-4;
        sum += w * s.rgb;
        weightSum += w;
    }
    vec3 radiance;
    if (weightSum > 0.0) {
        radiance = sum / weightSum;
    } else {
        vec3 r = reflect(v, n);
        radiance = texelFetch(skyLayer, px, 0).a / kSharedPi *
                   skyAmbientCube(r, C.sky[0].rgb, C.sky[1].rgb, C.sky[2].rgb, C.sky[3].rgb,
                                  C.sky[4].rgb, C.sky[5].rgb);
    }
    imageStore(result, px, vec4(radiance, reflectance));
}
