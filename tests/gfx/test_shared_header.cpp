// shaders/shared/basis.h compiled by glslc (test_basis.comp.glsl) gives the same numbers as the
// C++ compile of the same header, over many normals and basis colours.
#include "gfx/gfx.h"
#include "gfx/testing.h"

#include "shaders/shared/test_basis_io.h"

#include <algorithm>
#include <random>

namespace meridian::gfx {
namespace {

class SharedHeader : public testing::GpuTest {};

TEST_F(SharedHeader, BasisReconstructionMatchesCpp) {
    using shared::BasisTestInput;
    using shared::BasisTestOutput;
    static_assert(sizeof(BasisTestInput) == 80 && sizeof(BasisTestOutput) == 64,
                  "std430 layout of the test records");
    Context& c = ctx();
    const uint32_t count = 20000;
    std::vector<BasisTestInput> inputs(count);
    std::mt19937 rng(1234);
    std::normal_distribution<float> gauss(0.0f, 1.0f);
    std::uniform_real_distribution<float> uniform(0.0f, 4.0f);
    for (uint32_t i = 0; i < count; ++i) {
        glm::vec3 n;
        if (i < 4) {
            n = shared::basisDirection(int(i)); // exactly on a basis direction
        } else if (i < 10) {
            const glm::vec3 axes[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                       {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
            n = axes[i - 4];
        } else {
            do n = glm::vec3(gauss(rng), gauss(rng), gauss(rng));
            while (glm::length(n) < 1e-3f);
            n = glm::normalize(n);
        }
        inputs[i].normal = glm::vec4(n, 0.0f);
        for (glm::vec4* e : {&inputs[i].e0, &inputs[i].e1, &inputs[i].e2, &inputs[i].e3})
            *e = glm::vec4(uniform(rng), uniform(rng), uniform(rng), 0.0f);
    }

    Shader cs = loadShader(c, "test_basis.comp");
    Pipeline pipeline = createComputePipeline(c, cs);
    Buffer in =
        createBufferWithData(c,
                             {count * sizeof(BasisTestInput), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                              MemoryUsage::GpuOnly, "basis inputs"},
                             inputs.data());
    Buffer out =
        createBuffer(c, {count * sizeof(BasisTestOutput), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                         MemoryUsage::GpuOnly, "basis outputs"});
    submitOnce(c, [&](VkCommandBuffer cmd) {
        Barriers(cmd)
            .use(in, storageRead(VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT))
            .use(out, storageWrite(VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT));
        bindPipeline(cmd, pipeline);
        pushBindings(cmd, pipeline, Bindings().buffer(0, in).buffer(1, out));
        pushConstants(cmd, pipeline, count);
        dispatchThreads(cmd, pipeline, count);
    });
    std::vector<BasisTestOutput> gpu = readBufferAs<BasisTestOutput>(c, out);
    ASSERT_EQ(gpu.size(), count);

    // Tolerance: a few float ulps of values up to ~4 (dot, square, divide, weighted sum).
    const float tolerance = 2e-5f;
    float worst = 0.0f;
    size_t failures = 0;
    for (uint32_t i = 0; i < count; ++i) {
        BasisTestOutput cpu = shared::runBasisTest(inputs[i]);
        float err = std::max({glm::length(cpu.weights - gpu[i].weights),
                              glm::length(cpu.irradiance - gpu[i].irradiance) / 4.0f,
                              glm::length(cpu.weightsSh1 - gpu[i].weightsSh1),
                              glm::length(cpu.irradianceSh1 - gpu[i].irradianceSh1) / 4.0f});
        worst = std::max(worst, err);
        if (err > tolerance && failures++ < 5)
            ADD_FAILURE() << "input " << i << ": weights cpu (" << cpu.weights.x << ", "
                          << cpu.weights.y << ", " << cpu.weights.z << ", " << cpu.weights.w
                          << ") gpu (" << gpu[i].weights.x << ", " << gpu[i].weights.y << ", "
                          << gpu[i].weights.z << ", " << gpu[i].weights.w << ")";
    }
    EXPECT_EQ(failures, 0u) << "worst error " << worst;
    // The first four inputs lie on the basis directions: weight 1 on that direction.
    // The SH L1 weights too, and they sum to 1 for every normal (a linear function through the
    // 4 values: a constant is returned unchanged).
    for (int i = 0; i < 4; ++i) {
        EXPECT_NEAR(gpu[i].weights[i], 1.0f, 1e-5f) << i;
        EXPECT_NEAR(gpu[i].weightsSh1[i], 1.0f, 1e-5f) << i;
        for (int j = 0; j < 4; ++j)
            if (j != i) EXPECT_NEAR(gpu[i].weightsSh1[j], 0.0f, 1e-5f) << i << " " << j;
    }
    for (uint32_t i = 0; i < count; ++i) {
        const glm::vec4 w = gpu[i].weightsSh1;
        EXPECT_NEAR(w.x + w.y + w.z + w.w, 1.0f, 1e-5f) << i;
    }
    RecordProperty("worst_error", std::to_string(worst));

    destroyBuffer(c, out);
    destroyBuffer(c, in);
    destroyPipeline(c, pipeline);
    destroyShader(c, cs);
}

} // namespace
} // namespace meridian::gfx
