// The scene's materials as the fragment shaders that rasterize the scene read them (the G-buffer
// and the alpha-masked shadow pass), and the alpha cut-out both apply: one copy. GLSL only (no
// C++ evaluates it: the C++ side of the cut-out is shaders/shared/alpha.h itself). Descriptor
// set 0, bindings 0-2, as render/scene_gpu.h fills them. Not a shader stage of its own:
// cmake/Shaders.cmake compiles only shaders/NAME.STAGE.glsl (glslc's include directory is
// shaders/).
#ifndef MERIDIAN_INCLUDE_SCENE_MATERIAL_GLSL
#define MERIDIAN_INCLUDE_SCENE_MATERIAL_GLSL

#include "shared/alpha.h"

// One record per material (src/render/scene_gpu.h GpuMaterial).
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

// The material of the triangle this fragment belongs to.
Material fragmentMaterial() {
    return materials[triangleMaterial[gl_PrimitiveID]];
}

// The material's base-colour texel at `uv`; white without a texture.
vec4 baseColorTexel(Material m, vec2 uv) {
    return m.layers.x >= 0 ? texture(baseColorTextures, vec3(uv, float(m.layers.x))) : vec4(1.0);
}

// Alpha cut-out (glTF MASK; shared/alpha.h, the test the baker's rays use): true where the
// surface is absent, so the fragment is discarded.
bool alphaCutsOut(Material m, float textureAlpha) {
    return !alphaKeeps(m.baseColor.a, textureAlpha, m.params.w);
}

#endif
