// SSR, step 1 of 4: the tile reflection mask. One workgroup per 16 x 16 tile; each thread
// evaluates its pixel's reflectance (shaders/shared/ssr.h ssrReflectance: Fresnel and the gloss
// cut-off). A tile with any pixel above the threshold is appended to the tile list, whose count is
// the x of the blur's and the upsampling's indirect dispatches: tiles with no reflective pixel
// cost nothing later. The reflective pixels the half-resolution march samples (even x and y) are
// also appended, one by one, to the pixel list that the march's indirect dispatch covers (one
// thread per listed pixel): a tile with a few glossy pixels (a window, a lantern) then costs the
// march those few rays, not a full 8 x 8 workgroup of mostly idle lanes.
#version 460
#include "shared/ssr.h"

layout(local_size_x = 16, local_size_y = 16) in;

layout(set = 0, binding = 0) uniform sampler2D gPosition;
layout(set = 0, binding = 1) uniform sampler2D gNormal; // xyz normal, w roughness
// Read-only storage, not uniform: lavapipe would recompile the shader for every new value
// of a uniform that steers a branch or a loop, and keep each copy (docs/gfx.md).
layout(std140, set = 0, binding = 2) readonly buffer SsrBlock {
    SsrConstants C;
};
// dispatch: the indirect arguments (x = tiles listed, 1, 1); tiles: x | y << 16 per listed tile.
layout(std430, set = 0, binding = 3) buffer TileList {
    uint dispatch[4];
    uint tiles[];
};
// march: the indirect arguments (x = workgroups of kSsrMarchGroup pixels, 1, 1, w = pixels
// listed); pixels: half-resolution x | y << 16 per listed pixel.
layout(std430, set = 0, binding = 4) buffer PixelList {
    uint march[4];
    uint pixels[];
};

shared uint anyReflective;

void main() {
    if (gl_LocalInvocationIndex == 0) anyReflective = 0u;
    barrier();
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    if (px.x < C.size.x && px.y < C.size.y) {
        vec4 pos = texelFetch(gPosition, px, 0);
        if (pos.w > 0.0) {
            vec4 nr = texelFetch(gNormal, px, 0);
            vec3 v = normalize(C.camera.xyz - pos.xyz);
            float r = ssrReflectance(dot(normalize(nr.xyz), v), nr.w, C.surface.y, C.surface.x);
            if (r > C.surface.z) {
                atomicOr(anyReflective, 1u);
                if ((px.x & 1) == 0 && (px.y & 1) == 0) {
                    uint i = atomicAdd(march[3], 1u);
                    pixels[i] = uint(px.x >> 1) | (uint(px.y >> 1) << 16);
                    // The pixel that opens a workgroup adds the workgroup: x = ceil(n / group).
                    if (i % uint(kSsrMarchGroup) == 0u) atomicAdd(march[0], 1u);
                }
            }
        }
    }
    barrier();
    if (gl_LocalInvocationIndex == 0 && anyReflective != 0u) {
        uint slot = atomicAdd(dispatch[0], 1u);
        tiles[slot] = gl_WorkGroupID.x | (gl_WorkGroupID.y << 16);
    }
}
