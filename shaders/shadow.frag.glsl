// Shadow-map pass, fragment stage for scenes with alpha-masked materials: a fragment where the
// material's alpha is below its cutoff casts no shadow (shared/alpha.h, the same test as the
// G-buffer and the baker's rays). Depth is written by the fixed function.
#version 460
#include "shared/alpha.h"

layout(location = 0) in vec2 inUv;

// The G-buffer's material records (src/render/scene_gpu.h GpuMaterial).
struct Material {
    vec4 baseColor; // linear RGB, alpha
    vec4 params;    // x roughness, y metallic, z normal scale, w alpha cutoff (0: opaque)
    ivec4 layers;   // x base-colour texture layer, y normal-map layer (-1: none)
};
layout(std430, set = 0, binding = 0) readonly buffer Materials {
    Material materials[];
};
layout(std430, set = 0, binding = 1) readonly buffer TriangleMaterials {
    uint triangleMaterial[];
};
layout(set = 0, binding = 2) uniform sampler2DArray baseColorTextures;

void main() {
    Material m = materials[triangleMaterial[gl_PrimitiveID]];
    if (m.params.w <= 0.0) return;
    float a = m.layers.x >= 0 ? texture(baseColorTextures, vec3(inUv, float(m.layers.x))).a : 1.0;
    if (!alphaKeeps(m.baseColor.a, a, m.params.w)) discard;
}
