// SSAO, step 3 of 3: the edge-aware separable blur (McGuire et al. 2012, section 3.3: a
// bilateral 2-pass Gaussian), weighted by the distance of each tap from the centre pixel's
// tangent plane (depth) and by the agreement of the normals. The first pass runs along x at the
// work resolution; the second along y writes the full resolution, taking the centre's geometry
// from the full-resolution pixel, so that at half resolution it is also the depth- and
// normal-aware upsampling. The radius shrinks as the history grows: the accumulated estimate of
// `count` frames has 1/count of one frame's variance, so a blur of radius R / sqrt(count) leaves
// it as smooth as R leaves one frame, and the blur's bias (one-sided support next to an edge,
// where AO changes fastest: +0.05 at the foot of a wall with R = 4) fades as the history fills.
// Output (rgba16f): r = AO (1 where there is no geometry); after the first pass g = the centre's
// accumulated frame count, which the second pass reads.
#version 460
#include "shared/ssao.h"

layout(local_size_x = 8, local_size_y = 8) in;

layout(set = 0, binding = 0) uniform sampler2D source; // r = AO, work resolution
layout(set = 0, binding = 1) uniform sampler2D gPosition;
layout(set = 0, binding = 2) uniform sampler2D gNormal;
// Read-only storage, not uniform: lavapipe would recompile the shader for every new value
// of a uniform that steers a branch or a loop, and keep each copy (docs/gfx.md).
layout(std140, set = 0, binding = 3) readonly buffer SsaoBlock {
    SsaoConstants C;
};
layout(set = 0, binding = 4, rgba16f) uniform writeonly image2D result;

layout(push_constant) uniform Push {
    ivec4 mode; // xy: tap direction; z: 1 = output at full resolution (second pass)
};

void main() {
    ivec2 o = ivec2(gl_GlobalInvocationID.xy);
    bool full = mode.z != 0;
    ivec2 outSize = full ? C.size.xy : C.size.zw;
    if (o.x >= outSize.x || o.y >= outSize.y) return;
    int scale = int(C.blur.w);
    ivec2 workSize = C.size.zw;
    // Centre geometry: the output pixel's own G-buffer texel; its work-resolution position.
    ivec2 centrePx = full ? o : min(o * scale, C.size.xy - 1);
    ivec2 centreQ = full ? min(o / scale, workSize - 1) : o;
    vec4 pos = texelFetch(gPosition, centrePx, 0);
    if (pos.w <= 0.0) {
        imageStore(result, o, vec4(1.0));
        return;
    }
    vec3 p = pos.xyz;
    vec3 n = normalize(texelFetch(gNormal, centrePx, 0).xyz);
    float tolerance = C.blur.y * pos.w + 0.01; // metres off the tangent plane for weight 0
    float normalPower = C.blur.z;
    // The centre's accumulated frame count: the temporal target's g in the first pass, carried in
    // g of the first pass's output to the second.
    float count = max(texelFetch(source, centreQ, 0).g, 1.0);
    float scaled = C.blur.x * inversesqrt(count);
    int radius = int(ceil(scaled - 1e-3));
    float sigma = max(0.5 * scaled, 0.5);

    float sum = 0.0, weightSum = 0.0, nearest = 1.0;
    bool haveNearest = false;
    for (int k = -radius; k <= radius; ++k) {
        ivec2 tq = centreQ + mode.xy * k;
        if (tq.x < 0 || tq.y < 0 || tq.x >= workSize.x || tq.y >= workSize.y) continue;
        ivec2 tpx = min(tq * scale, C.size.xy - 1);
        vec4 tpos = texelFetch(gPosition, tpx, 0);
        if (tpos.w <= 0.0) continue;
        float value = texelFetch(source, tq, 0).r;
        if (k == 0) {
            nearest = value;
            haveNearest = true;
        }
        vec3 tn = normalize(texelFetch(gNormal, tpx, 0).xyz);
        float plane = abs(dot(tpos.xyz - p, n));
        float w = exp(-float(k * k) / (2.0 * sigma * sigma)) *
                  maxF(0.0, 1.0 - plane / tolerance) * pow(maxF(dot(tn, n), 0.0), normalPower);
        sum += w * value;
        weightSum += w;
    }
    float ao = weightSum > 1e-4 ? sum / weightSum : (haveNearest ? nearest : 1.0);
    imageStore(result, o, full ? vec4(ao, ao, ao, 1.0) : vec4(ao, count, 0.0, 1.0));
}
