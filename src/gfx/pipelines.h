// Compute and graphics pipelines whose layouts come from SPIR-V reflection (shaders.h):
// descriptor set layouts (bindings merged across stages by set and binding number) and one
// push-constant range covering the largest block, visible to every stage that declares one.
// Set 0 is a push-descriptor set: bind resources with pushBindings() at record time, no pools.
// Sets 1+ get ordinary layouts (Pipeline::setLayouts) for sets the caller allocates.
// Graphics pipelines use dynamic rendering (no render passes) with dynamic viewport + scissor.
#pragma once

#include "gfx/resources.h"
#include "gfx/shaders.h"

#include <initializer_list>
#include <span>
#include <vector>

namespace meridian::gfx {

struct Pipeline {
    VkPipeline pipeline = VK_NULL_HANDLE;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkPipelineBindPoint bindPoint = VK_PIPELINE_BIND_POINT_COMPUTE;
    std::vector<VkDescriptorSetLayout> setLayouts; // index = set number (set 0: push descriptors)
    std::vector<ShaderBinding> bindings;           // merged over the stages, sorted
    uint32_t pushConstantSize = 0;
    VkShaderStageFlags pushConstantStages = 0;
    glm::uvec3 localSize{1, 1, 1}; // compute
    std::string name;
};

Pipeline createComputePipeline(Context& ctx, const Shader& shader);

struct VertexBinding {
    uint32_t binding = 0;
    uint32_t stride = 0;
    VkVertexInputRate rate = VK_VERTEX_INPUT_RATE_VERTEX;
};
struct VertexAttribute {
    uint32_t location = 0;
    uint32_t binding = 0;
    VkFormat format = VK_FORMAT_UNDEFINED;
    uint32_t offset = 0;
};

struct BlendState {
    bool enable = false;
    VkBlendFactor srcColor = VK_BLEND_FACTOR_SRC_ALPHA;
    VkBlendFactor dstColor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
    VkBlendOp colorOp = VK_BLEND_OP_ADD;
    VkBlendFactor srcAlpha = VK_BLEND_FACTOR_ONE;
    VkBlendFactor dstAlpha = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
    VkBlendOp alphaOp = VK_BLEND_OP_ADD;
    VkColorComponentFlags writeMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT |
                                      VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
};
// Premultiplied-alpha "over" and additive, the two blends the renderer uses.
BlendState blendAlpha();
BlendState blendAdditive();

struct GraphicsDesc {
    std::vector<const Shader*> shaders; // vertex + fragment (+ geometry), any order
    std::vector<VkFormat> colorFormats;
    VkFormat depthFormat = VK_FORMAT_UNDEFINED;
    VkPrimitiveTopology topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    VkPolygonMode polygonMode = VK_POLYGON_MODE_FILL;
    VkCullModeFlags cullMode = VK_CULL_MODE_NONE;
    VkFrontFace frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
    bool depthTest = false;
    bool depthWrite = false;
    VkCompareOp depthCompare = VK_COMPARE_OP_LESS_OR_EQUAL;
    bool depthClamp = false;
    bool depthBias = false; // constant/slope set with vkCmdSetDepthBias (dynamic when true)
    // One per colour attachment, or empty for no blending anywhere.
    std::vector<BlendState> blend;
    // Vertex input. Both empty: taken from the vertex shader's reflected inputs as one binding 0,
    // tightly packed in location order (none for a shader that uses gl_VertexIndex only).
    std::vector<VertexBinding> vertexBindings;
    std::vector<VertexAttribute> vertexAttributes;
    std::string name;
};

Pipeline createGraphicsPipeline(Context& ctx, const GraphicsDesc& desc);
void destroyPipeline(Context& ctx, Pipeline& pipeline);

// Resources for set 0, by binding number; the descriptor type is taken from the pipeline's
// reflection, so a wrong kind of resource for a binding throws meridian::Error.
struct Bindings {
    struct Entry {
        uint32_t binding = 0;
        uint32_t arrayElement = 0;
        VkDescriptorBufferInfo buffer{};
        VkDescriptorImageInfo image{};
        bool isBuffer = false;
        VkDeviceSize bytes = VK_WHOLE_SIZE; // buffers: bytes visible to the shader, if known
    };
    std::vector<Entry> entries;

    // Whole buffer, or [offset, offset + range).
    Bindings& buffer(uint32_t binding, const Buffer& buffer, VkDeviceSize offset = 0,
                     VkDeviceSize range = VK_WHOLE_SIZE, uint32_t arrayElement = 0);
    Bindings& buffer(uint32_t binding, VkBuffer buffer, VkDeviceSize offset = 0,
                     VkDeviceSize range = VK_WHOLE_SIZE, uint32_t arrayElement = 0);
    // Sampled or storage image view, in `layout` (GENERAL for storage images).
    Bindings& image(uint32_t binding, VkImageView view, VkImageLayout layout,
                    uint32_t arrayElement = 0);
    Bindings& sampler(uint32_t binding, VkSampler sampler, uint32_t arrayElement = 0);
    // A combined image sampler (GLSL sampler2D etc.).
    Bindings& sampled(uint32_t binding, VkImageView view, VkSampler sampler,
                      VkImageLayout layout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                      uint32_t arrayElement = 0);
};

// vkCmdPushDescriptorSetKHR for set 0 of `pipeline`. Throws if a binding is not in set 0, its
// type does not match what was pushed, or a uniform buffer is smaller than the reflected block.
void pushBindings(VkCommandBuffer cmd, const Pipeline& pipeline, const Bindings& bindings);

// vkCmdPushConstants for the pipeline's range: `size` is the reflected block size, or the same
// rounded up to 16 bytes (C++ padding); anything else throws meridian::Error.
void pushConstants(VkCommandBuffer cmd, const Pipeline& pipeline, const void* data, uint32_t size);
template <typename T>
void pushConstants(VkCommandBuffer cmd, const Pipeline& pipeline, const T& data) {
    pushConstants(cmd, pipeline, &data, uint32_t(sizeof(T)));
}

void bindPipeline(VkCommandBuffer cmd, const Pipeline& pipeline);

// vkCmdDispatch with enough groups of the pipeline's local size to cover x·y·z threads (the
// shader bounds-checks the rest).
void dispatchThreads(VkCommandBuffer cmd, const Pipeline& pipeline, uint32_t x, uint32_t y = 1,
                     uint32_t z = 1);

} // namespace meridian::gfx
