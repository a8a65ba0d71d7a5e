// SSR, step 2 of 4: the ray march at half resolution, over the reflective pixels the tile mask
// listed only (indirect dispatch: one thread per listed pixel, kSsrMarchGroup per workgroup; the
// rest of `hit` and `color` was cleared to "not reflective"). Each pixel reflects
// the view ray about its normal and steps along it in world space (quadratic step lengths,
// jittered per pixel and frame), projecting each step; the first step that lands behind the
// visible surface (by less than the thickness) is refined by binary search between it and the
// step before. A hit takes the lit radiance at the hit pixel (direct + SSAO x (sky + indirect): the
// combined lit image of this frame before reflections, as compose builds it); a ray that leaves
// the screen (or reaches the maximum distance) takes the sky: the ambient cube's radiance in the
// reflected direction, occluded by the pixel's world AO.
// Outputs (rgba16f): hit = xy hit uv, z 1 hit / 0 sky, w reflectance;
//                    color = rgb reflected radiance, a reflectance (0: not reflective).
#version 460
#include "shared/sky.h"
#include "shared/ssr.h"

layout(local_size_x = kSsrMarchGroup) in;

layout(set = 0, binding = 0) uniform sampler2D gPosition;
layout(set = 0, binding = 1) uniform sampler2D gNormal;
layout(set = 0, binding = 2) uniform sampler2D direct;
layout(set = 0, binding = 3) uniform sampler2D skyLayer; // rgb sky radiance, a world AO
layout(set = 0, binding = 4) uniform sampler2D indirect;
// Read-only storage, not uniform: lavapipe would recompile the shader for every new value
// of a uniform that steers a branch or a loop, and keep each copy (docs/gfx.md).
layout(std140, set = 0, binding = 5) readonly buffer SsrBlock {
    SsrConstants C;
};
layout(std430, set = 0, binding = 6) readonly buffer PixelList {
    uint march[4]; // x workgroups, 1, 1, w pixels listed
    uint pixels[];
};
layout(set = 0, binding = 7, rgba16f) uniform writeonly image2D hitImage;
layout(set = 0, binding = 8, rgba16f) uniform writeonly image2D colorImage;
layout(set = 0, binding = 9) uniform sampler2D ssaoImage; // r = SSAO (read when C.upsample.z = 1)

// Interleaved gradient noise (Jimenez, SIGGRAPH 2014), the per-pixel step offset.
float noise(vec2 p) {
    return fract(52.9829189 * fract(0.06711056 * p.x + 0.00583715 * p.y));
}

bool project(vec3 x, out vec2 uv) {
    vec4 clip = C.viewProj * vec4(x, 1.0);
    if (clip.w <= 1e-6) return false;
    uv = clip.xy / clip.w * 0.5 + 0.5;
    return uv.x >= 0.0 && uv.y >= 0.0 && uv.x < 1.0 && uv.y < 1.0;
}

// How far x lies behind the visible surface at uv (negative: in front; -1e30 for the sky).
// x must also lie below that surface's tangent plane (by 1 mm per metre of distance, for the
// half-float normals): a ray that leaves a plane at a grazing angle stays above it, but its steps
// project onto pixels of the same plane whose stored distance, quantized to the pixel, is shorter
// than the step's own; without the plane test such rays "hit" the surface they started from.
float behind(vec3 x, vec2 uv) {
    ivec2 px = ivec2(uv * vec2(C.size.xy));
    vec4 q = texelFetch(gPosition, px, 0);
    if (q.w <= 0.0) return -1e30;
    vec3 nq = texelFetch(gNormal, px, 0).xyz;
    if (dot(x - q.xyz, nq) > -1e-3 * q.w) return -1.0;
    return length(x - C.camera.xyz) - q.w;
}

vec3 radianceAt(vec2 uv) {
    ivec2 px = ivec2(uv * vec2(C.size.xy));
    // SSAO darkens the ambient terms only (docs/ssao.md), as in the compose pass.
    float ao = C.upsample.z > 0.5 ? texelFetch(ssaoImage, px, 0).r : 1.0;
    return texelFetch(direct, px, 0).rgb +
           ao * (texelFetch(skyLayer, px, 0).rgb + texelFetch(indirect, px, 0).rgb);
}

void main() {
    if (gl_GlobalInvocationID.x >= march[3]) return;
    uint packed = pixels[gl_GlobalInvocationID.x];
    ivec2 h = ivec2(packed & 0xffffu, packed >> 16);
    ivec2 px = min(h * 2, C.size.xy - 1);
    vec4 pos = texelFetch(gPosition, px, 0);
    if (pos.w <= 0.0) {
        imageStore(hitImage, h, vec4(0.0));
        imageStore(colorImage, h, vec4(0.0));
        return;
    }
    vec3 p = pos.xyz;
    vec4 nr = texelFetch(gNormal, px, 0);
    vec3 n = normalize(nr.xyz);
    vec3 v = normalize(p - C.camera.xyz);
    float reflectance = ssrReflectance(dot(n, -v), nr.w, C.surface.y, C.surface.x);
    if (reflectance <= C.surface.z) {
        imageStore(hitImage, h, vec4(0.0));
        imageStore(colorImage, h, vec4(0.0));
        return;
    }
    vec3 r = reflect(v, n);

    float maxDistance = C.march.x;
    float thickness = C.march.y;
    float steps = C.march.z;
    int refine = int(C.march.w);
    float jitter = fract(noise(vec2(px)) + C.camera.w);
    // Start a little off the surface so that the first steps do not find the surface itself.
    float tMin = 0.02 + 0.002 * pos.w;
    float tPrev = tMin;
    bool hit = false;
    vec2 hitUv = vec2(0.0);
    for (float i = 1.0; i <= steps; i += 1.0) {
        float t = max(ssrStepDistance(i - 1.0 + jitter, steps, maxDistance), tMin);
        vec2 uv;
        if (!project(p + r * t, uv)) break; // the ray leaves the screen: sky
        float b = behind(p + r * t, uv);
        // A step may pass behind a surface by up to its own length before it is seen.
        if (b > 0.0 && b < max(thickness, 2.0 * (t - tPrev))) {
            float lo = tPrev, hi = t;
            for (int k = 0; k < refine; ++k) {
                float mid = 0.5 * (lo + hi);
                vec2 uvm;
                if (project(p + r * mid, uvm) && behind(p + r * mid, uvm) > 0.0)
                    hi = mid;
                else
                    lo = mid;
            }
            hit = project(p + r * hi, hitUv);
            break;
        }
        tPrev = t;
    }
    vec3 radiance;
    if (hit) {
        radiance = radianceAt(hitUv);
    } else {
        float ao = texelFetch(skyLayer, px, 0).a;
        radiance = ao / kSharedPi *
                   skyAmbientCube(r, C.sky[0].rgb, C.sky[1].rgb, C.sky[2].rgb, C.sky[3].rgb,
                                  C.sky[4].rgb, C.sky[5].rgb);
    }
    imageStore(hitImage, h, vec4(hitUv, hit ? 1.0 : 0.0, reflectance));
    imageStore(colorImage, h, vec4(radiance, reflectance));
}
