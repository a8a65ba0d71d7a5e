// The scene on the GPU, uploaded once: the flattened world's vertices and indices (world space),
// one material record per material, the material of every triangle, and the textures as two
// texture arrays (base colour, sRGB; normal maps, linear) resampled to one size, with mips.
// lavapipe has no descriptor indexing, so a texture is a layer of an array, not a descriptor.
#pragma once

#include "gfx/gfx.h"
#include "core/world.h"

namespace meridian::render {

// Interleaved vertex, 48 bytes (gbuffer.vert.glsl inputs 0..3).
struct GpuVertex {
    vec3 position;
    vec3 normal;
    vec4 tangent;
    vec2 uv;
};
static_assert(sizeof(GpuVertex) == 48);

// std430 record of `Material` in shaders/include/scene_material.glsl (G-buffer and shadow passes).
struct GpuMaterial {
    vec4 baseColor;
    vec4 params;       // roughness, metallic, normal scale, alpha cutoff (0: opaque)
    glm::ivec4 layers; // base-colour layer, normal-map layer (-1: none), 0, 0
};
static_assert(sizeof(GpuMaterial) == 48);

struct SceneGpu {
    gfx::Buffer vertices;
    gfx::Buffer indices;
    gfx::Buffer materials;
    gfx::Buffer triangleMaterials;
    gfx::Image baseColorTextures;       // Array2D, R8G8B8A8_SRGB
    gfx::Image normalTextures;          // Array2D, R8G8B8A8_UNORM
    VkSampler sampler = VK_NULL_HANDLE; // trilinear, repeat
    uint32_t indexCount = 0;
    bool alphaMasked = false; // some material is alpha-masked (Material::alphaCutoff > 0)
    uint32_t textureSize = 0; // side of every layer
    Aabb bounds;
};

// Throws Error when the scene has no triangles or a triangle names a material that does not
// exist.
SceneGpu createSceneGpu(gfx::Context& ctx, const World& world, const FlatScene& flat);
void destroy(gfx::Context& ctx, SceneGpu& scene);

} // namespace meridian::render
