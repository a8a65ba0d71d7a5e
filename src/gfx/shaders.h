// Shader modules and their SPIR-V reflection (SPIRV-Cross): descriptor bindings, push-constant
// size, vertex inputs, compute local size. Pipelines (pipelines.h) build their layouts from this,
// never from a table kept by hand.
//
// loadShader(ctx, "fullscreen.vert") reads SHADER_DIR/fullscreen.vert.spv, compiled at build time
// from shaders/fullscreen.vert.glsl. SHADER_DIR: $MERIDIAN_SHADER_DIR, else <exe>/../shaders
// (every Meridian executable is in build/bin/), else <exe>/../share/meridian/shaders (an
// installed tree), else the build folder compiled in (if defined).
#pragma once

#include "gfx/context.h"

#include "core/math.h"

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace meridian::gfx {

struct ShaderBinding {
    uint32_t set = 0;
    uint32_t binding = 0;
    VkDescriptorType type = VK_DESCRIPTOR_TYPE_MAX_ENUM;
    uint32_t count = 1; // array size
    VkShaderStageFlags stages = 0;
    std::string name;
    // Uniform buffers: the declared size of the block in bytes (std140), as push constants have
    // pushConstantSize; 0 for every other type. The C++ struct bound there must be this size.
    uint32_t blockSize = 0;
};

struct ShaderInput {
    uint32_t location = 0;
    VkFormat format = VK_FORMAT_UNDEFINED; // from the GLSL type: vec3 -> R32G32B32_SFLOAT
    std::string name;
};

struct ShaderReflection {
    VkShaderStageFlagBits stage = VK_SHADER_STAGE_VERTEX_BIT;
    std::vector<ShaderBinding> bindings; // sorted by (set, binding)
    uint32_t pushConstantSize = 0;       // bytes; 0: none
    glm::uvec3 localSize{1, 1, 1};       // compute only
    std::vector<ShaderInput> inputs;     // vertex only, sorted by location (built-ins left out)
};

struct Shader {
    VkShaderModule module = VK_NULL_HANDLE;
    std::string name; // "fullscreen.vert"
    ShaderReflection reflection;
};

std::filesystem::path shaderDirectory();

// Throws meridian::Error naming the file when it is missing or not SPIR-V.
Shader loadShader(Context& ctx, std::string_view name);
Shader createShader(Context& ctx, std::span<const uint32_t> spirv, std::string_view name);
void destroyShader(Context& ctx, Shader& shader);

// Reflection alone (no device needed). `name` is used in error messages.
ShaderReflection reflectShader(std::span<const uint32_t> spirv, std::string_view name);

} // namespace meridian::gfx
