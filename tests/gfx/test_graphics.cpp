// Graphics: a known triangle rasterized offscreen covers exactly the pixel centres a CPU
// evaluation of the same edge functions says it does; the full-screen pass of OVERVIEW.md
// samples a texture through push descriptors.
#include "gfx/gfx.h"
#include "gfx/testing.h"

#include <array>

namespace meridian::gfx {
namespace {

class Graphics : public testing::GpuTest {};

constexpr uint32_t kSize = 64;

float edge(glm::vec2 a, glm::vec2 b, glm::vec2 p) {
    return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
}

TEST_F(Graphics, TriangleCoverageMatchesEdgeFunctions) {
    Context& c = ctx();
    // Corners in framebuffer pixels, multiples of 1/8 (exact on any subpixel grid of 8+ bits);
    // no pixel centre is within 0.375 of an edge (checked below), so the top-left rule never
    // decides a pixel.
    const std::array<glm::vec2, 3> corners = {glm::vec2(5.25f, 3.75f), glm::vec2(60.125f, 20.625f),
                                              glm::vec2(18.375f, 58.875f)};

    std::vector<uint8_t> expected(kSize * kSize, 0);
    float closest = 1e9f;
    uint32_t covered = 0;
    for (uint32_t y = 0; y < kSize; ++y) {
        for (uint32_t x = 0; x < kSize; ++x) {
            glm::vec2 p(float(x) + 0.5f, float(y) + 0.5f);
            float e0 = edge(corners[0], corners[1], p);
            float e1 = edge(corners[1], corners[2], p);
            float e2 = edge(corners[2], corners[0], p);
            closest = std::min({closest, std::abs(e0), std::abs(e1), std::abs(e2)});
            bool inside = (e0 > 0 && e1 > 0 && e2 > 0) || (e0 < 0 && e1 < 0 && e2 < 0);
            expected[y * kSize + x] = inside;
            covered += inside;
        }
    }
    ASSERT_GT(closest, 0.1f) << "test setup: a pixel centre lies on an edge";
    ASSERT_GT(covered, 1000u);

    Image target = createImage(c, {ImageKind::Image2D, VK_FORMAT_R8G8B8A8_UNORM, kSize, kSize, 1, 1,
                                   1, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT, "triangle target"});
    Shader vs = loadShader(c, "test_triangle.vert");
    Shader fs = loadShader(c, "test_triangle.frag");
    GraphicsDesc desc;
    desc.shaders = {&vs, &fs};
    desc.colorFormats = {target.format};
    Pipeline pipeline = createGraphicsPipeline(c, desc);

    // NDC of the corners: x_fb = (x_ndc + 1) / 2 * width, and the same for y (Vulkan: y down).
    std::array<glm::vec4, 3> ndc;
    for (int i = 0; i < 3; ++i)
        ndc[i] = glm::vec4(corners[i] / float(kSize) * 2.0f - 1.0f, 0.0f, 0.0f);

    submitOnce(c, [&](VkCommandBuffer cmd) {
        use(cmd, target, colorAttachment().discarding());
        beginRendering(cmd, {kSize, kSize}, {ColorTarget{.view = target.view}});
        bindPipeline(cmd, pipeline);
        pushConstants(cmd, pipeline, ndc);
        vkCmdDraw(cmd, 3, 1, 0, 0);
        endRendering(cmd);
    });
    std::vector<uint32_t> pixels = readImageUint(c, target);
    ASSERT_EQ(pixels.size(), size_t(kSize) * kSize * 4);
    uint32_t wrong = 0;
    for (uint32_t i = 0; i < kSize * kSize; ++i) {
        bool gpuInside = pixels[4 * i] != 0;
        if (gpuInside != bool(expected[i]) && wrong++ < 5)
            ADD_FAILURE() << "pixel (" << i % kSize << ", " << i / kSize << "): gpu " << gpuInside
                          << ", cpu " << int(expected[i]);
        // Covered pixels hold the fragment shader's colour, the rest the clear colour (0).
        std::array<uint32_t, 4> want = gpuInside ? std::array<uint32_t, 4>{255, 128, 64, 255}
                                                 : std::array<uint32_t, 4>{0, 0, 0, 0};
        for (int ch = 0; ch < 4; ++ch) EXPECT_EQ(pixels[4 * i + ch], want[ch]) << i;
    }
    EXPECT_EQ(wrong, 0u);

    destroyPipeline(c, pipeline);
    destroyShader(c, fs);
    destroyShader(c, vs);
    destroyImage(c, target);
}

TEST_F(Graphics, FullScreenPassSamplesTexture) {
    Context& c = ctx();
    const uint32_t size = 16;
    // Source: a 16x16 RGBA16F gradient; nearest sampling maps each target pixel to its texel.
    Image source = createImage(c, {ImageKind::Image2D, VK_FORMAT_R16G16B16A16_SFLOAT, size, size, 1,
                                   1, 1, VK_IMAGE_USAGE_SAMPLED_BIT, "tint source"});
    std::vector<float> texels;
    for (uint32_t y = 0; y < size; ++y)
        for (uint32_t x = 0; x < size; ++x)
            texels.insert(texels.end(), {float(x) / 16.0f, float(y) / 16.0f, 0.5f, 1.0f});
    std::vector<uint8_t> bytes = encodeTexels(source.format, texels);
    uploadImage(c, source, bytes.data(), bytes.size());
    Image target = createImage(c, {ImageKind::Image2D, VK_FORMAT_R32G32B32A32_SFLOAT, size, size, 1,
                                   1, 1, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT, "tint target"});
    VkSampler sampler =
        createSampler(c, {.filter = VK_FILTER_NEAREST, .mipmap = VK_SAMPLER_MIPMAP_MODE_NEAREST});
    Shader vs = loadShader(c, "test_fullscreen.vert");
    Shader fs = loadShader(c, "test_tint.frag");
    Pipeline tint =
        createGraphicsPipeline(c, {.shaders = {&vs, &fs}, .colorFormats = {target.format}});
    const glm::vec4 tintColor(2.0f, 1.0f, 0.5f, 1.0f);

    Frame frame = createFrame(c);
    VkCommandBuffer cmd = beginFrame(c, frame);
    use(cmd, source, sampled(VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT));
    use(cmd, target, colorAttachment().discarding());
    beginRendering(cmd, {size, size}, {ColorTarget{.view = target.view}});
    bindPipeline(cmd, tint);
    pushBindings(cmd, tint, Bindings().sampled(0, source.view, sampler));
    pushConstants(cmd, tint, tintColor);
    vkCmdDraw(cmd, 3, 1, 0, 0);
    endRendering(cmd);
    submitFrame(c, frame);
    waitFrame(c, frame);

    std::vector<float> rgba = readImageFloat(c, target);
    ASSERT_EQ(rgba.size(), texels.size());
    for (size_t i = 0; i < rgba.size(); ++i)
        ASSERT_NEAR(rgba[i], texels[i] * tintColor[int(i % 4)], 1e-3f) << "channel " << i;

    destroyFrame(c, frame);
    destroyPipeline(c, tint);
    destroyShader(c, fs);
    destroyShader(c, vs);
    destroySampler(c, sampler);
    destroyImage(c, target);
    destroyImage(c, source);
}

} // namespace
} // namespace meridian::gfx
