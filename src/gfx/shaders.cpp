// Shader loading and SPIR-V reflection through SPIRV-Cross's C API (shaders.h).
#include "gfx/shaders.h"

#include "core/error.h"
#include "core/file.h"

#include <spirv_cross/spirv_cross_c.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>

namespace meridian::gfx {

std::filesystem::path shaderDirectory() {
    if (const char* env = std::getenv("MERIDIAN_SHADER_DIR"); env && *env) return env;
    std::error_code ec;
    std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        // The build tree (build/bin/../shaders), then an installed tree
        // (<prefix>/bin/../share/meridian/shaders, CMakeLists.txt install rules), so that a copied
        // install runs without environment variables.
        const std::filesystem::path prefix = exe.parent_path().parent_path();
        for (const std::filesystem::path& dir :
             {prefix / "shaders", prefix / "share" / "meridian" / "shaders"})
            if (std::filesystem::is_directory(dir, ec)) return dir;
    }
#ifdef MERIDIAN_SHADER_DIR
    return MERIDIAN_SHADER_DIR;
#else
    return exe.empty() ? std::filesystem::path("shaders")
                       : exe.parent_path().parent_path() / "shaders";
#endif
}

namespace {

// Owns one SPIRV-Cross context; every failure becomes a meridian::Error naming the shader.
struct Reflector {
    spvc_context context = nullptr;
    spvc_compiler compiler = nullptr;
    std::string name;

    Reflector(std::span<const uint32_t> spirv, std::string_view shaderName) : name(shaderName) {
        if (spvc_context_create(&context) != SPVC_SUCCESS)
            fail("shader {}: cannot create a SPIRV-Cross context", name);
        try {
            spvc_parsed_ir ir = nullptr;
            check(spvc_context_parse_spirv(context, spirv.data(), spirv.size(), &ir), "parse");
            check(spvc_context_create_compiler(context, SPVC_BACKEND_NONE, ir,
                                               SPVC_CAPTURE_MODE_TAKE_OWNERSHIP, &compiler),
                  "reflect");
        } catch (...) {
            // A throwing constructor runs no destructor: free the context here.
            spvc_context_destroy(context);
            throw;
        }
    }
    ~Reflector() { spvc_context_destroy(context); }
    Reflector(const Reflector&) = delete;
    Reflector& operator=(const Reflector&) = delete;

    void check(spvc_result result, const char* what) {
        if (result != SPVC_SUCCESS)
            fail("shader {}: SPIR-V {} failed: {}", name, what,
                 spvc_context_get_last_error_string(context));
    }
};

VkShaderStageFlagBits stageOf(SpvExecutionModel model, const std::string& name) {
    switch (model) {
    case SpvExecutionModelVertex:
        return VK_SHADER_STAGE_VERTEX_BIT;
    case SpvExecutionModelFragment:
        return VK_SHADER_STAGE_FRAGMENT_BIT;
    case SpvExecutionModelGLCompute:
        return VK_SHADER_STAGE_COMPUTE_BIT;
    case SpvExecutionModelGeometry:
        return VK_SHADER_STAGE_GEOMETRY_BIT;
    case SpvExecutionModelTessellationControl:
        return VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT;
    case SpvExecutionModelTessellationEvaluation:
        return VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT;
    default:
        fail("shader {}: unsupported execution model {}", name, int(model));
    }
}

VkFormat inputFormat(spvc_type type, const std::string& shader, const char* input) {
    unsigned width = spvc_type_get_vector_size(type);
    if (spvc_type_get_columns(type) != 1)
        fail("shader {}: vertex input '{}' is a matrix; pass it as vectors", shader, input);
    static const VkFormat floats[] = {VK_FORMAT_R32_SFLOAT, VK_FORMAT_R32G32_SFLOAT,
                                      VK_FORMAT_R32G32B32_SFLOAT, VK_FORMAT_R32G32B32A32_SFLOAT};
    static const VkFormat uints[] = {VK_FORMAT_R32_UINT, VK_FORMAT_R32G32_UINT,
                                     VK_FORMAT_R32G32B32_UINT, VK_FORMAT_R32G32B32A32_UINT};
    static const VkFormat ints[] = {VK_FORMAT_R32_SINT, VK_FORMAT_R32G32_SINT,
                                    VK_FORMAT_R32G32B32_SINT, VK_FORMAT_R32G32B32A32_SINT};
    if (width < 1 || width > 4)
        fail("shader {}: vertex input '{}' has {} components", shader, input, width);
    switch (spvc_type_get_basetype(type)) {
    case SPVC_BASETYPE_FP32:
        return floats[width - 1];
    case SPVC_BASETYPE_UINT32:
        return uints[width - 1];
    case SPVC_BASETYPE_INT32:
        return ints[width - 1];
    default:
        fail("shader {}: vertex input '{}' is not a 32-bit float/int type", shader, input);
    }
}

// Descriptor bindings of every kind, sorted by (set, binding); uniform blocks with their size.
void reflectBindings(Reflector& r, spvc_resources resources, ShaderReflection& out) {
    struct Kind {
        spvc_resource_type resource;
        VkDescriptorType descriptor;
    };
    const Kind kinds[] = {
        {SPVC_RESOURCE_TYPE_UNIFORM_BUFFER, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER},
        {SPVC_RESOURCE_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
        {SPVC_RESOURCE_TYPE_STORAGE_IMAGE, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE},
        {SPVC_RESOURCE_TYPE_SAMPLED_IMAGE, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER},
        {SPVC_RESOURCE_TYPE_SEPARATE_IMAGE, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE},
        {SPVC_RESOURCE_TYPE_SEPARATE_SAMPLERS, VK_DESCRIPTOR_TYPE_SAMPLER},
        {SPVC_RESOURCE_TYPE_SUBPASS_INPUT, VK_DESCRIPTOR_TYPE_INPUT_ATTACHMENT},
    };
    for (const Kind& kind : kinds) {
        const spvc_reflected_resource* list = nullptr;
        size_t count = 0;
        r.check(spvc_resources_get_resource_list_for_type(resources, kind.resource, &list, &count),
                "resource reflection");
        for (size_t i = 0; i < count; ++i) {
            ShaderBinding b;
            b.name = list[i].name;
            b.set =
                spvc_compiler_get_decoration(r.compiler, list[i].id, SpvDecorationDescriptorSet);
            b.binding = spvc_compiler_get_decoration(r.compiler, list[i].id, SpvDecorationBinding);
            b.type = kind.descriptor;
            b.stages = out.stage;
            spvc_type type = spvc_compiler_get_type_handle(r.compiler, list[i].type_id);
            // Texel buffers reflect as images of dimension Buffer.
            if (kind.resource == SPVC_RESOURCE_TYPE_STORAGE_IMAGE ||
                kind.resource == SPVC_RESOURCE_TYPE_SAMPLED_IMAGE ||
                kind.resource == SPVC_RESOURCE_TYPE_SEPARATE_IMAGE) {
                if (spvc_type_get_image_dimension(type) == SpvDimBuffer)
                    b.type = kind.resource == SPVC_RESOURCE_TYPE_STORAGE_IMAGE
                                 ? VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER
                                 : VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
            }
            // Storage blocks too: constant blocks read as read-only storage buffers (docs/gfx.md,
            // lavapipe's uniform inlining); a runtime-sized array counts as empty.
            if (kind.resource == SPVC_RESOURCE_TYPE_UNIFORM_BUFFER ||
                kind.resource == SPVC_RESOURCE_TYPE_STORAGE_BUFFER) {
                size_t size = 0;
                spvc_type block = spvc_compiler_get_type_handle(r.compiler, list[i].base_type_id);
                r.check(spvc_compiler_get_declared_struct_size(r.compiler, block, &size),
                        "block size");
                b.blockSize = uint32_t(size);
            }
            b.count = 1;
            for (unsigned d = 0; d < spvc_type_get_num_array_dimensions(type); ++d) {
                if (!spvc_type_array_dimension_is_literal(type, d))
                    fail("shader {}: '{}' has an array size from a specialization constant", r.name,
                         b.name);
                unsigned size = spvc_type_get_array_dimension(type, d);
                if (size == 0)
                    fail("shader {}: '{}' is a runtime-sized descriptor array (no descriptor "
                         "indexing here)",
                         r.name, b.name);
                b.count *= size;
            }
            out.bindings.push_back(std::move(b));
        }
    }
    std::sort(out.bindings.begin(), out.bindings.end(), [](const auto& a, const auto& b) {
        return a.set != b.set ? a.set < b.set : a.binding < b.binding;
    });
    for (size_t i = 1; i < out.bindings.size(); ++i)
        if (out.bindings[i].set == out.bindings[i - 1].set &&
            out.bindings[i].binding == out.bindings[i - 1].binding)
            fail("shader {}: '{}' and '{}' share set {} binding {}", r.name,
                 out.bindings[i - 1].name, out.bindings[i].name, out.bindings[i].set,
                 out.bindings[i].binding);
}

void reflectPushConstants(Reflector& r, spvc_resources resources, ShaderReflection& out) {
    const spvc_reflected_resource* push = nullptr;
    size_t pushCount = 0;
    r.check(spvc_resources_get_resource_list_for_type(resources, SPVC_RESOURCE_TYPE_PUSH_CONSTANT,
                                                      &push, &pushCount),
            "push-constant reflection");
    for (size_t i = 0; i < pushCount; ++i) {
        size_t size = 0;
        spvc_type type = spvc_compiler_get_type_handle(r.compiler, push[i].base_type_id);
        r.check(spvc_compiler_get_declared_struct_size(r.compiler, type, &size),
                "push-constant size");
        out.pushConstantSize = std::max(out.pushConstantSize, uint32_t(size));
    }
}

void reflectVertexInputs(Reflector& r, spvc_resources resources, ShaderReflection& out) {
    if (out.stage == VK_SHADER_STAGE_VERTEX_BIT) {
        const spvc_reflected_resource* inputs = nullptr;
        size_t inputCount = 0;
        r.check(spvc_resources_get_resource_list_for_type(resources, SPVC_RESOURCE_TYPE_STAGE_INPUT,
                                                          &inputs, &inputCount),
                "vertex input reflection");
        for (size_t i = 0; i < inputCount; ++i) {
            ShaderInput in;
            in.name = inputs[i].name;
            in.location =
                spvc_compiler_get_decoration(r.compiler, inputs[i].id, SpvDecorationLocation);
            in.format = inputFormat(spvc_compiler_get_type_handle(r.compiler, inputs[i].type_id),
                                    r.name, inputs[i].name);
            out.inputs.push_back(std::move(in));
        }
        std::sort(out.inputs.begin(), out.inputs.end(),
                  [](const auto& a, const auto& b) { return a.location < b.location; });
    }
}

void reflectLocalSize(Reflector& r, ShaderReflection& out) {
    if (out.stage == VK_SHADER_STAGE_COMPUTE_BIT) {
        const SpvExecutionMode* modes = nullptr;
        size_t modeCount = 0;
        r.check(spvc_compiler_get_execution_modes(r.compiler, &modes, &modeCount),
                "execution-mode reflection");
        bool sizeId =
            std::find(modes, modes + modeCount, SpvExecutionModeLocalSizeId) != modes + modeCount;
        for (unsigned axis = 0; axis < 3; ++axis) {
            if (sizeId) {
                // SPIR-V 1.6 from glslc: LocalSizeId names constants that hold the sizes.
                unsigned id = spvc_compiler_get_execution_mode_argument_by_index(
                    r.compiler, SpvExecutionModeLocalSizeId, axis);
                spvc_constant c = spvc_compiler_get_constant_handle(r.compiler, id);
                if (!c) fail("shader {}: LocalSizeId names no constant", r.name);
                out.localSize[axis] = spvc_constant_get_scalar_u32(c, 0, 0);
            } else {
                out.localSize[axis] = spvc_compiler_get_execution_mode_argument_by_index(
                    r.compiler, SpvExecutionModeLocalSize, axis);
            }
            if (out.localSize[axis] == 0)
                fail("shader {}: local size is 0 on axis {}", r.name, axis);
        }
    }
}

} // namespace

ShaderReflection reflectShader(std::span<const uint32_t> spirv, std::string_view shaderName) {
    Reflector r(spirv, shaderName);
    ShaderReflection out;
    out.stage = stageOf(spvc_compiler_get_execution_model(r.compiler), r.name);

    spvc_resources resources = nullptr;
    r.check(spvc_compiler_create_shader_resources(r.compiler, &resources), "resource reflection");
    reflectBindings(r, resources, out);
    reflectPushConstants(r, resources, out);
    reflectVertexInputs(r, resources, out);
    reflectLocalSize(r, out);
    return out;
}

Shader createShader(Context& ctx, std::span<const uint32_t> spirv, std::string_view name) {
    Shader shader;
    shader.name = name;
    shader.reflection = reflectShader(spirv, name);
    VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    info.codeSize = spirv.size() * sizeof(uint32_t);
    info.pCode = spirv.data();
    VK_CHECK(vkCreateShaderModule(ctx.device, &info, nullptr, &shader.module));
    setDebugName(ctx, VK_OBJECT_TYPE_SHADER_MODULE, shader.module, shader.name.c_str());
    return shader;
}

Shader loadShader(Context& ctx, std::string_view name) {
    std::filesystem::path path = shaderDirectory() / (std::string(name) + ".spv");
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
        fail("{}: shader not found (is it shaders/{}.glsl? set MERIDIAN_SHADER_DIR to the "
             "folder of compiled .spv files)",
             path.string(), name);
    std::vector<uint8_t> bytes = readFile(path);
    if (bytes.size() < 20 || bytes.size() % 4 != 0)
        fail("{}: not SPIR-V ({} bytes, not a multiple of 4 or too short)", path.string(),
             bytes.size());
    std::vector<uint32_t> words(bytes.size() / 4);
    std::memcpy(words.data(), bytes.data(), bytes.size());
    if (words[0] != 0x07230203u)
        fail("{}: not SPIR-V (magic {:#010x}, expected 0x07230203)", path.string(), words[0]);
    return createShader(ctx, words, name);
}

void destroyShader(Context& ctx, Shader& shader) {
    if (shader.module) vkDestroyShaderModule(ctx.device, shader.module, nullptr);
    shader = {};
}

} // namespace meridian::gfx
