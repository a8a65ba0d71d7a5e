// Compute: 1M values written by a shader equal the CPU computation bit for bit; timestamps of
// the dispatch are non-negative; reflection of the shader gives its layout.
#include "gfx/gfx.h"
#include "gfx/testing.h"

#include <cmath>
#include <cstring>

namespace meridian::gfx {
namespace {

class Compute : public testing::GpuTest {};

// The same PCG hash as shaders/test_fill.comp.glsl.
uint32_t pcgHash(uint32_t v) {
    uint32_t state = v * 747796405u + 2891336453u;
    uint32_t word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

struct FillParams {
    uint32_t count;
    uint32_t seed;
};

TEST_F(Compute, MillionValuesMatchCpu) {
    Context& c = ctx();
    const uint32_t count = 1u << 20;
    const uint32_t seed = 0x9e3779b9u;
    Shader cs = loadShader(c, "test_fill.comp");
    Pipeline fill = createComputePipeline(c, cs);
    Buffer out = createBuffer(
        c, {count * 8ull, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUsage::GpuOnly, "fill output"});
    submitOnce(c, [&](VkCommandBuffer cmd) {
        use(cmd, out, storageWrite(VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT));
        bindPipeline(cmd, fill);
        pushBindings(cmd, fill, Bindings().buffer(0, out));
        pushConstants(cmd, fill, FillParams{count, seed});
        dispatchThreads(cmd, fill, count);
    });
    std::vector<uint32_t> values = readBufferAs<uint32_t>(c, out);
    ASSERT_EQ(values.size(), size_t(count) * 2);
    size_t mismatches = 0;
    for (uint32_t i = 0; i < count; ++i) {
        uint32_t h = pcgHash(i ^ seed);
        float f = float(h & 0xffffu) * 0.25f - float(i % 1000u);
        float gpu;
        std::memcpy(&gpu, &values[2 * i + 1], 4);
        if (values[2 * i] != h || gpu != f) {
            if (mismatches++ < 5)
                ADD_FAILURE() << "index " << i << ": gpu (" << values[2 * i] << ", " << gpu
                              << ") cpu (" << h << ", " << f << ")";
        }
    }
    EXPECT_EQ(mismatches, 0u);
    destroyBuffer(c, out);
    destroyPipeline(c, fill);
    destroyShader(c, cs);
}

TEST_F(Compute, ReflectionGivesLayoutAndLocalSize) {
    Context& c = ctx();
    Shader cs = loadShader(c, "test_basis.comp");
    const ShaderReflection& r = cs.reflection;
    EXPECT_EQ(r.stage, VK_SHADER_STAGE_COMPUTE_BIT);
    EXPECT_EQ(r.localSize, glm::uvec3(64, 1, 1));
    EXPECT_EQ(r.pushConstantSize, 4u);
    ASSERT_EQ(r.bindings.size(), 2u);
    EXPECT_EQ(r.bindings[0].set, 0u);
    EXPECT_EQ(r.bindings[0].binding, 0u);
    EXPECT_EQ(r.bindings[0].type, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    EXPECT_EQ(r.bindings[1].binding, 1u);
    EXPECT_EQ(r.bindings[1].type, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);

    Shader fs = loadShader(c, "test_tint.frag");
    ASSERT_EQ(fs.reflection.bindings.size(), 1u);
    EXPECT_EQ(fs.reflection.bindings[0].type, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER);
    EXPECT_EQ(fs.reflection.pushConstantSize, 16u);
    EXPECT_EQ(fs.reflection.stage, VK_SHADER_STAGE_FRAGMENT_BIT);
    destroyShader(c, fs);
    destroyShader(c, cs);
}

TEST_F(Compute, PushingTheWrongKindOfResourceThrows) {
    Context& c = ctx();
    Shader cs = loadShader(c, "test_fill.comp");
    Pipeline fill = createComputePipeline(c, cs);
    Buffer out = createBuffer(c, {64, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT});
    VkSampler sampler = createSampler(c);
    submitOnce(c, [&](VkCommandBuffer cmd) {
        bindPipeline(cmd, fill);
        EXPECT_THROW(pushBindings(cmd, fill, Bindings().sampler(0, sampler)), Error);
        EXPECT_THROW(pushBindings(cmd, fill, Bindings().buffer(3, out)), Error);
        EXPECT_THROW(pushConstants(cmd, fill, uint32_t(1)), Error);     // 4 != 8 bytes
        EXPECT_THROW(pushConstants(cmd, fill, glm::mat4(1.0f)), Error); // 64 != 8 bytes
    });
    destroySampler(c, sampler);
    destroyBuffer(c, out);
    destroyPipeline(c, fill);
    destroyShader(c, cs);
}

TEST_F(Compute, TimestampsGiveNonNegativeMilliseconds) {
    Context& c = ctx();
    const uint32_t count = 1u << 16;
    Shader cs = loadShader(c, "test_fill.comp");
    Pipeline fill = createComputePipeline(c, cs);
    Buffer out = createBuffer(c, {count * 8ull, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT});
    GpuTimer timer = createGpuTimer(c, 4);
    Frame frame = createFrame(c);
    for (int repeat = 0; repeat < 2; ++repeat) { // the second frame reuses timer and frame
        VkCommandBuffer cmd = beginFrame(c, frame);
        timerReset(cmd, timer);
        timerBegin(cmd, timer, "fill");
        use(cmd, out, storageWrite(VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT));
        bindPipeline(cmd, fill);
        pushBindings(cmd, fill, Bindings().buffer(0, out));
        pushConstants(cmd, fill, FillParams{count, 1u});
        dispatchThreads(cmd, fill, count);
        timerEnd(cmd, timer);
        timerBegin(cmd, timer, "empty");
        timerEnd(cmd, timer);
        EXPECT_THROW(timerEnd(cmd, timer), Error);
        submitFrame(c, frame);
        waitFrame(c, frame);
        auto results = timerResults(c, timer);
        ASSERT_EQ(results.size(), 2u);
        EXPECT_EQ(results[0].first, "fill");
        EXPECT_EQ(results[1].first, "empty");
        for (auto& [name, ms] : results) {
            EXPECT_GE(ms, 0.0) << name;
            EXPECT_TRUE(std::isfinite(ms)) << name;
        }
    }
    destroyFrame(c, frame);
    destroyGpuTimer(c, timer);
    destroyBuffer(c, out);
    destroyPipeline(c, fill);
    destroyShader(c, cs);
}

} // namespace
} // namespace meridian::gfx
