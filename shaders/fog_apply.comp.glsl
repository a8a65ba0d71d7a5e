// Fog applied to an image of surfaces (tests, tools, and any layer that is not drawn in
// compose): per pixel the one fetch of the integrated volume and fogApply, the same code compose
// runs (shaders/shared/fog.h). Inputs: world positions (xyz; w > 0 where there is a surface,
// else the sky: the fog to the end of the range) and colours; outputs the fogged colour and the
// fetched froxel (rgb in-scattering, a transmittance).
#version 460
#include "shared/fog.h"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;

layout(set = 0, binding = 0, rgba32f) uniform readonly image2D positions;
layout(set = 0, binding = 1, rgba32f) uniform readonly image2D colours;
layout(set = 0, binding = 2, rgba32f) uniform writeonly image2D result;
layout(set = 0, binding = 3, rgba32f) uniform writeonly image2D fogOut;
layout(set = 0, binding = 4) uniform sampler3D integrated;
// Read-only storage, not uniform: lavapipe would recompile the shader for every new value
// of a uniform that steers a branch or a loop, and keep each copy (docs/gfx.md).
layout(std140, set = 0, binding = 5) readonly buffer FogBlock {
    FogConstants F;
};

void main() {
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(positions);
    if (px.x >= size.x || px.y >= size.y) return;
    vec2 uv = (vec2(px) + 0.5) / vec2(size);
    vec4 position = imageLoad(positions, px);
    float depth = position.w > 0.0 ? fogViewDepth(position.xyz, F.camera.xyz, F.forward.xyz)
                                   : F.camera.w;
    vec4 froxel = textureLod(integrated,
                             fogVolumeCoord(uv, depth, F.camera.w, F.forward.w, float(F.grid.z)),
                             0.0);
    vec4 colour = imageLoad(colours, px);
    imageStore(result, px, vec4(fogApply(colour.rgb, froxel), colour.a));
    imageStore(fogOut, px, froxel);
}
