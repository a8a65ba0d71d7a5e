// Pipelines with reflected layouts, push descriptors and push constants (pipelines.h).
#include "gfx/pipelines.h"

#include "core/error.h"

#include <algorithm>
#include <map>

namespace meridian::gfx {

namespace {

const char* descriptorTypeName(VkDescriptorType type) {
    switch (type) {
    case VK_DESCRIPTOR_TYPE_SAMPLER:
        return "sampler";
    case VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER:
        return "combined image sampler";
    case VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE:
        return "sampled image";
    case VK_DESCRIPTOR_TYPE_STORAGE_IMAGE:
        return "storage image";
    case VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER:
        return "uniform texel buffer";
    case VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER:
        return "storage texel buffer";
    case VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER:
        return "uniform buffer";
    case VK_DESCRIPTOR_TYPE_STORAGE_BUFFER:
        return "storage buffer";
    case VK_DESCRIPTOR_TYPE_INPUT_ATTACHMENT:
        return "input attachment";
    default:
        return "descriptor";
    }
}

// Bindings of all stages merged: the same (set, binding) must have the same type and count.
std::vector<ShaderBinding> mergeBindings(const std::vector<const Shader*>& shaders,
                                         const std::string& name) {
    std::map<std::pair<uint32_t, uint32_t>, ShaderBinding> merged;
    for (const Shader* shader : shaders) {
        for (const ShaderBinding& b : shader->reflection.bindings) {
            auto [it, inserted] = merged.try_emplace({b.set, b.binding}, b);
            if (inserted) continue;
            ShaderBinding& m = it->second;
            if (m.type != b.type || m.count != b.count)
                fail("pipeline {}: set {} binding {} is a {} [{}] in one stage and a {} [{}] in "
                     "{}",
                     name, b.set, b.binding, descriptorTypeName(m.type), m.count,
                     descriptorTypeName(b.type), b.count, shader->name);
            if (m.blockSize != b.blockSize)
                fail("pipeline {}: uniform block '{}' (set {} binding {}) is {} bytes in one stage "
                     "and {} bytes in {}",
                     name, b.name, b.set, b.binding, m.blockSize, b.blockSize, shader->name);
            m.stages |= b.stages;
        }
    }
    std::vector<ShaderBinding> out;
    for (auto& [key, b] : merged) out.push_back(b);
    return out;
}

void createLayout(Context& ctx, Pipeline& p, const std::vector<const Shader*>& shaders) {
    p.bindings = mergeBindings(shaders, p.name);
    uint32_t setCount = p.bindings.empty() ? 0 : p.bindings.back().set + 1;
    if (setCount > ctx.properties.limits.maxBoundDescriptorSets)
        fail("pipeline {}: uses {} descriptor sets, the device has {}", p.name, setCount,
             ctx.properties.limits.maxBoundDescriptorSets);
    uint32_t pushed = 0;
    for (uint32_t set = 0; set < setCount; ++set) {
        std::vector<VkDescriptorSetLayoutBinding> layoutBindings;
        for (const ShaderBinding& b : p.bindings) {
            if (b.set != set) continue;
            layoutBindings.push_back({b.binding, b.type, b.count, b.stages, nullptr});
            if (set == 0) pushed += b.count;
        }
        VkDescriptorSetLayoutCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
        if (set == 0 && !layoutBindings.empty())
            info.flags = VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR;
        info.bindingCount = uint32_t(layoutBindings.size());
        info.pBindings = layoutBindings.data();
        VkDescriptorSetLayout layout = VK_NULL_HANDLE;
        VK_CHECK(vkCreateDescriptorSetLayout(ctx.device, &info, nullptr, &layout));
        p.setLayouts.push_back(layout);
    }
    VkPhysicalDevicePushDescriptorPropertiesKHR pushProps{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PUSH_DESCRIPTOR_PROPERTIES_KHR};
    VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    props.pNext = &pushProps;
    vkGetPhysicalDeviceProperties2(ctx.physicalDevice, &props);
    if (pushed > pushProps.maxPushDescriptors)
        fail("pipeline {}: set 0 has {} descriptors, push descriptors allow {}", p.name, pushed,
             pushProps.maxPushDescriptors);

    for (const Shader* shader : shaders) {
        if (shader->reflection.pushConstantSize == 0) continue;
        p.pushConstantSize = std::max(p.pushConstantSize, shader->reflection.pushConstantSize);
        p.pushConstantStages |= shader->reflection.stage;
    }
    if (p.pushConstantSize > ctx.properties.limits.maxPushConstantsSize)
        fail("pipeline {}: {} bytes of push constants, the device allows {}", p.name,
             p.pushConstantSize, ctx.properties.limits.maxPushConstantsSize);
    VkPushConstantRange range{p.pushConstantStages, 0, p.pushConstantSize};
    VkPipelineLayoutCreateInfo info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    info.setLayoutCount = uint32_t(p.setLayouts.size());
    info.pSetLayouts = p.setLayouts.data();
    info.pushConstantRangeCount = p.pushConstantSize ? 1 : 0;
    info.pPushConstantRanges = &range;
    VK_CHECK(vkCreatePipelineLayout(ctx.device, &info, nullptr, &p.layout));
}

VkPipelineShaderStageCreateInfo stageInfo(const Shader& shader) {
    VkPipelineShaderStageCreateInfo info{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    info.stage = shader.reflection.stage;
    info.module = shader.module;
    info.pName = "main";
    return info;
}

uint32_t formatBytes(VkFormat format) {
    switch (format) {
    case VK_FORMAT_R32_SFLOAT:
    case VK_FORMAT_R32_UINT:
    case VK_FORMAT_R32_SINT:
        return 4;
    case VK_FORMAT_R32G32_SFLOAT:
    case VK_FORMAT_R32G32_UINT:
    case VK_FORMAT_R32G32_SINT:
        return 8;
    case VK_FORMAT_R32G32B32_SFLOAT:
    case VK_FORMAT_R32G32B32_UINT:
    case VK_FORMAT_R32G32B32_SINT:
        return 12;
    default:
        return 16;
    }
}

} // namespace

BlendState blendAlpha() {
    BlendState b;
    b.enable = true;
    b.srcColor = VK_BLEND_FACTOR_ONE;
    b.dstColor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
    return b;
}

BlendState blendAdditive() {
    BlendState b;
    b.enable = true;
    b.srcColor = b.dstColor = b.srcAlpha = b.dstAlpha = VK_BLEND_FACTOR_ONE;
    return b;
}

Pipeline createComputePipeline(Context& ctx, const Shader& shader) {
    if (shader.reflection.stage != VK_SHADER_STAGE_COMPUTE_BIT)
        fail("createComputePipeline: {} is not a compute shader", shader.name);
    Pipeline p;
    p.name = shader.name;
    p.bindPoint = VK_PIPELINE_BIND_POINT_COMPUTE;
    p.localSize = shader.reflection.localSize;
    try {
        createLayout(ctx, p, {&shader});
        VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
        info.stage = stageInfo(shader);
        info.layout = p.layout;
        VK_CHECK(
            vkCreateComputePipelines(ctx.device, VK_NULL_HANDLE, 1, &info, nullptr, &p.pipeline));
    } catch (...) {
        destroyPipeline(ctx, p);
        throw;
    }
    setDebugName(ctx, VK_OBJECT_TYPE_PIPELINE, p.pipeline, p.name.c_str());
    return p;
}

Pipeline createGraphicsPipeline(Context& ctx, const GraphicsDesc& desc) {
    Pipeline p;
    p.bindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    const Shader* vertex = nullptr;
    for (const Shader* s : desc.shaders) {
        if (!s) fail("createGraphicsPipeline({}): null shader", desc.name);
        if (s->reflection.stage == VK_SHADER_STAGE_VERTEX_BIT) vertex = s;
        if (s->reflection.stage == VK_SHADER_STAGE_COMPUTE_BIT)
            fail("createGraphicsPipeline({}): {} is a compute shader", desc.name, s->name);
    }
    p.name = desc.name.empty() && vertex ? vertex->name : desc.name;
    if (!vertex) fail("createGraphicsPipeline({}): no vertex shader", p.name);
    if (!desc.blend.empty() && desc.blend.size() != desc.colorFormats.size())
        fail("createGraphicsPipeline({}): {} blend states for {} colour attachments", p.name,
             desc.blend.size(), desc.colorFormats.size());

    try {
        createLayout(ctx, p, desc.shaders);
        std::vector<VkPipelineShaderStageCreateInfo> stages;
        for (const Shader* s : desc.shaders) stages.push_back(stageInfo(*s));

        std::vector<VkVertexInputBindingDescription> bindings;
        std::vector<VkVertexInputAttributeDescription> attributes;
        if (desc.vertexBindings.empty() && desc.vertexAttributes.empty()) {
            uint32_t offset = 0;
            for (const ShaderInput& in : vertex->reflection.inputs) {
                attributes.push_back({in.location, 0, in.format, offset});
                offset += formatBytes(in.format);
            }
            if (offset > 0) bindings.push_back({0, offset, VK_VERTEX_INPUT_RATE_VERTEX});
        } else {
            for (const VertexBinding& b : desc.vertexBindings)
                bindings.push_back({b.binding, b.stride, b.rate});
            for (const VertexAttribute& a : desc.vertexAttributes)
                attributes.push_back({a.location, a.binding, a.format, a.offset});
        }
        VkPipelineVertexInputStateCreateInfo vertexInput{
            VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
        vertexInput.vertexBindingDescriptionCount = uint32_t(bindings.size());
        vertexInput.pVertexBindingDescriptions = bindings.data();
        vertexInput.vertexAttributeDescriptionCount = uint32_t(attributes.size());
        vertexInput.pVertexAttributeDescriptions = attributes.data();

        VkPipelineInputAssemblyStateCreateInfo assembly{
            VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
        assembly.topology = desc.topology;
        VkPipelineViewportStateCreateInfo viewport{
            VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
        viewport.viewportCount = 1;
        viewport.scissorCount = 1;
        VkPipelineRasterizationStateCreateInfo raster{
            VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
        raster.depthClampEnable = desc.depthClamp ? VK_TRUE : VK_FALSE;
        raster.polygonMode = desc.polygonMode;
        raster.cullMode = desc.cullMode;
        raster.frontFace = desc.frontFace;
        raster.depthBiasEnable = desc.depthBias ? VK_TRUE : VK_FALSE;
        raster.lineWidth = 1.0f;
        VkPipelineMultisampleStateCreateInfo multisample{
            VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
        multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
        VkPipelineDepthStencilStateCreateInfo depth{
            VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
        depth.depthTestEnable = desc.depthTest ? VK_TRUE : VK_FALSE;
        depth.depthWriteEnable = desc.depthWrite ? VK_TRUE : VK_FALSE;
        depth.depthCompareOp = desc.depthCompare;

        std::vector<VkPipelineColorBlendAttachmentState> blends;
        for (size_t i = 0; i < desc.colorFormats.size(); ++i) {
            BlendState b = desc.blend.empty() ? BlendState{} : desc.blend[i];
            VkPipelineColorBlendAttachmentState s{};
            s.blendEnable = b.enable ? VK_TRUE : VK_FALSE;
            s.srcColorBlendFactor = b.srcColor;
            s.dstColorBlendFactor = b.dstColor;
            s.colorBlendOp = b.colorOp;
            s.srcAlphaBlendFactor = b.srcAlpha;
            s.dstAlphaBlendFactor = b.dstAlpha;
            s.alphaBlendOp = b.alphaOp;
            s.colorWriteMask = b.writeMask;
            blends.push_back(s);
        }
        VkPipelineColorBlendStateCreateInfo blend{
            VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
        blend.attachmentCount = uint32_t(blends.size());
        blend.pAttachments = blends.data();

        std::vector<VkDynamicState> dynamic = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
        if (desc.depthBias) dynamic.push_back(VK_DYNAMIC_STATE_DEPTH_BIAS);
        VkPipelineDynamicStateCreateInfo dynamicState{
            VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
        dynamicState.dynamicStateCount = uint32_t(dynamic.size());
        dynamicState.pDynamicStates = dynamic.data();

        VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
        rendering.colorAttachmentCount = uint32_t(desc.colorFormats.size());
        rendering.pColorAttachmentFormats = desc.colorFormats.data();
        rendering.depthAttachmentFormat = desc.depthFormat;

        VkGraphicsPipelineCreateInfo info{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
        info.pNext = &rendering;
        info.stageCount = uint32_t(stages.size());
        info.pStages = stages.data();
        info.pVertexInputState = &vertexInput;
        info.pInputAssemblyState = &assembly;
        info.pViewportState = &viewport;
        info.pRasterizationState = &raster;
        info.pMultisampleState = &multisample;
        info.pDepthStencilState = &depth;
        info.pColorBlendState = &blend;
        info.pDynamicState = &dynamicState;
        info.layout = p.layout;
        VK_CHECK(
            vkCreateGraphicsPipelines(ctx.device, VK_NULL_HANDLE, 1, &info, nullptr, &p.pipeline));
    } catch (...) {
        destroyPipeline(ctx, p);
        throw;
    }
    setDebugName(ctx, VK_OBJECT_TYPE_PIPELINE, p.pipeline, p.name.c_str());
    return p;
}

void destroyPipeline(Context& ctx, Pipeline& p) {
    if (p.pipeline) vkDestroyPipeline(ctx.device, p.pipeline, nullptr);
    if (p.layout) vkDestroyPipelineLayout(ctx.device, p.layout, nullptr);
    for (VkDescriptorSetLayout l : p.setLayouts)
        vkDestroyDescriptorSetLayout(ctx.device, l, nullptr);
    p = {};
}

Bindings& Bindings::buffer(uint32_t binding, const Buffer& b, VkDeviceSize offset,
                           VkDeviceSize range, uint32_t arrayElement) {
    buffer(binding, b.buffer, offset, range, arrayElement);
    // The bytes the shader can see, so that pushBindings can check them against the block size.
    entries.back().bytes = range == VK_WHOLE_SIZE ? (b.size > offset ? b.size - offset : 0) : range;
    return *this;
}

Bindings& Bindings::buffer(uint32_t binding, VkBuffer b, VkDeviceSize offset, VkDeviceSize range,
                           uint32_t arrayElement) {
    Entry e;
    e.binding = binding;
    e.arrayElement = arrayElement;
    e.isBuffer = true;
    e.buffer = {b, offset, range};
    e.bytes = range; // VK_WHOLE_SIZE: unknown here (a raw VkBuffer carries no size)
    entries.push_back(e);
    return *this;
}

Bindings& Bindings::image(uint32_t binding, VkImageView view, VkImageLayout layout,
                          uint32_t arrayElement) {
    Entry e;
    e.binding = binding;
    e.arrayElement = arrayElement;
    e.image = {VK_NULL_HANDLE, view, layout};
    entries.push_back(e);
    return *this;
}

Bindings& Bindings::sampler(uint32_t binding, VkSampler s, uint32_t arrayElement) {
    Entry e;
    e.binding = binding;
    e.arrayElement = arrayElement;
    e.image = {s, VK_NULL_HANDLE, VK_IMAGE_LAYOUT_UNDEFINED};
    entries.push_back(e);
    return *this;
}

Bindings& Bindings::sampled(uint32_t binding, VkImageView view, VkSampler s, VkImageLayout layout,
                            uint32_t arrayElement) {
    Entry e;
    e.binding = binding;
    e.arrayElement = arrayElement;
    e.image = {s, view, layout};
    entries.push_back(e);
    return *this;
}

void pushBindings(VkCommandBuffer cmd, const Pipeline& pipeline, const Bindings& bindings) {
    std::vector<VkWriteDescriptorSet> writes;
    writes.reserve(bindings.entries.size());
    for (const Bindings::Entry& e : bindings.entries) {
        auto it = std::find_if(
            pipeline.bindings.begin(), pipeline.bindings.end(),
            [&](const ShaderBinding& b) { return b.set == 0 && b.binding == e.binding; });
        if (it == pipeline.bindings.end())
            fail("pipeline {}: set 0 has no binding {}", pipeline.name, e.binding);
        if (e.arrayElement >= it->count)
            fail("pipeline {}: binding {} ('{}') has {} elements, element {} was pushed",
                 pipeline.name, e.binding, it->name, it->count, e.arrayElement);
        bool bufferType = it->type == VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER ||
                          it->type == VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        bool texelBuffer = it->type == VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER ||
                           it->type == VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER;
        if (texelBuffer)
            fail("pipeline {}: binding {} ('{}') is a texel buffer, which Bindings cannot push",
                 pipeline.name, e.binding, it->name);
        if (bufferType != e.isBuffer)
            fail("pipeline {}: binding {} ('{}') is a {}, not a {}", pipeline.name, e.binding,
                 it->name, descriptorTypeName(it->type), e.isBuffer ? "buffer" : "image/sampler");
        // A uniform block bigger than what is bound reads past the C++ struct: the two layouts
        // disagree (the C++ side also checks sizeof at compile time, SHARED_SIZE_CHECK).
        if (e.isBuffer && it->type == VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER &&
            e.bytes != VK_WHOLE_SIZE && e.bytes < it->blockSize)
            fail("pipeline {}: binding {} ('{}') is a {}-byte uniform block, {} bytes were bound",
                 pipeline.name, e.binding, it->name, it->blockSize, e.bytes);
        if (!e.isBuffer) {
            bool needsView = it->type != VK_DESCRIPTOR_TYPE_SAMPLER;
            bool needsSampler = it->type == VK_DESCRIPTOR_TYPE_SAMPLER ||
                                it->type == VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
            if ((needsView && !e.image.imageView) || (needsSampler && !e.image.sampler))
                fail("pipeline {}: binding {} ('{}') is a {}: {} missing", pipeline.name, e.binding,
                     it->name, descriptorTypeName(it->type),
                     needsView && !e.image.imageView ? "the image view is" : "the sampler is");
        }
        VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        w.dstBinding = e.binding;
        w.dstArrayElement = e.arrayElement;
        w.descriptorCount = 1;
        w.descriptorType = it->type;
        if (e.isBuffer)
            w.pBufferInfo = &e.buffer;
        else
            w.pImageInfo = &e.image;
        writes.push_back(w);
    }
    if (writes.empty()) return;
    vkCmdPushDescriptorSetKHR(cmd, pipeline.bindPoint, pipeline.layout, 0, uint32_t(writes.size()),
                              writes.data());
}

void pushConstants(VkCommandBuffer cmd, const Pipeline& pipeline, const void* data, uint32_t size) {
    // A C++ struct may be padded up to 16 bytes past the GLSL block's declared size (a trailing
    // vec3, for one); only the declared bytes are pushed.
    uint32_t declared = pipeline.pushConstantSize;
    if (size < declared || size > ((declared + 15) & ~15u))
        fail("pipeline {}: {} bytes of push constants given, the shaders declare {}", pipeline.name,
             size, declared);
    vkCmdPushConstants(cmd, pipeline.layout, pipeline.pushConstantStages, 0, declared, data);
}

void bindPipeline(VkCommandBuffer cmd, const Pipeline& pipeline) {
    vkCmdBindPipeline(cmd, pipeline.bindPoint, pipeline.pipeline);
}

void dispatchThreads(VkCommandBuffer cmd, const Pipeline& pipeline, uint32_t x, uint32_t y,
                     uint32_t z) {
    auto groups = [](uint32_t n, uint32_t size) { return (n + size - 1) / size; };
    vkCmdDispatch(cmd, groups(x, pipeline.localSize.x), groups(y, pipeline.localSize.y),
                  groups(z, pipeline.localSize.z));
}

} // namespace meridian::gfx
