#include "render/ssao_pass.h"

#include "core/error.h"
#include "render/pass.h"

#include <cstring>

namespace meridian::render {

namespace {

constexpr VkPipelineStageFlags2 kCompute = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;

gfx::Image workImage(gfx::Context& ctx, VkExtent2D e, const char* name) {
    return gfx::createImage(ctx, {.format = kSsaoFormat,
                                  .width = e.width,
                                  .height = e.height,
                                  .usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
                                  .name = name});
}

void destroyTargets(gfx::Context& ctx, SsaoPass& pass) {
    gfx::destroyImage(ctx, pass.rawAo);
    gfx::destroyImage(ctx, pass.history[0]);
    gfx::destroyImage(ctx, pass.history[1]);
    gfx::destroyImage(ctx, pass.blurTemp);
    gfx::destroyImage(ctx, pass.ao);
}

} // namespace

void validate(const SsaoSettings& s) {
    if (!(s.radius > 0.0f && s.radius <= 100.0f))
        fail("ssao radius {}: must be in (0, 100] metres", s.radius);
    if (!(s.thickness >= 0.1f && s.thickness <= 100.0f))
        fail("ssao thickness {}: must be in [0.1, 100] radii", s.thickness);
    if (s.taps < 1 || s.taps > 64) fail("ssao taps {}: must be 1..64", s.taps);
    if (s.steps < 1 || s.steps > 16) fail("ssao steps {}: must be 1..16", s.steps);
    if (!(s.spiralTurns > 0.0f && s.spiralTurns <= 64.0f))
        fail("ssao spiral turns {}: must be in (0, 64]", s.spiralTurns);
    if (s.historyFrames < 1 || s.historyFrames > 256)
        fail("ssao history frames {}: must be 1..256", s.historyFrames);
    if (s.blurRadius > 8) fail("ssao blur radius {}: must be 0..8", s.blurRadius);
}

SsaoPass createSsaoPass(gfx::Context& ctx, const SsaoSettings& settings) {
    validate(settings);
    SsaoPass pass;
    pass.settings = settings;
    pass.rawShader = gfx::loadShader(ctx, "ssao_raw.comp");
    pass.temporalShader = gfx::loadShader(ctx, "ssao_temporal.comp");
    pass.blurShader = gfx::loadShader(ctx, "ssao_blur.comp");
    pass.raw = gfx::createComputePipeline(ctx, pass.rawShader);
    pass.temporal = gfx::createComputePipeline(ctx, pass.temporalShader);
    pass.blur = gfx::createComputePipeline(ctx, pass.blurShader);
    // Storage too: the compute shaders read it as a read-only storage buffer (docs/gfx.md).
    pass.ubo = gfx::createBuffer(
        ctx, {.size = sizeof(shared::SsaoConstants),
              .usage = VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
              .memory = gfx::MemoryUsage::Upload,
              .name = "ssao constants"});
    pass.pointSampler = gfx::createSampler(ctx, {.filter = VK_FILTER_NEAREST,
                                                 .mipmap = VK_SAMPLER_MIPMAP_MODE_NEAREST,
                                                 .maxLod = 0.0f,
                                                 .name = "ssao point"});
    return pass;
}

void configure(gfx::Context&, SsaoPass& pass, const SsaoSettings& settings) {
    if (pass.settings == settings) return;
    validate(settings);
    if (pass.settings.halfResolution != settings.halfResolution) pass.extent = {0, 0};
    pass.settings = settings;
    resetHistory(pass);
}

void resize(gfx::Context& ctx, SsaoPass& pass, VkExtent2D extent) {
    if (pass.extent.width == extent.width && pass.extent.height == extent.height && pass.ao.image)
        return;
    destroyTargets(ctx, pass);
    const uint32_t scale = pass.settings.halfResolution ? 2 : 1;
    pass.work = {(extent.width + scale - 1) / scale, (extent.height + scale - 1) / scale};
    pass.rawAo = workImage(ctx, pass.work, "ssao raw");
    pass.history[0] = workImage(ctx, pass.work, "ssao history 0");
    pass.history[1] = workImage(ctx, pass.work, "ssao history 1");
    pass.blurTemp = workImage(ctx, pass.work, "ssao blur");
    pass.ao = workImage(ctx, extent, "ssao");
    pass.extent = extent;
    resetHistory(pass);
}

void resetHistory(SsaoPass& pass) {
    pass.historyValid = false;
}

shared::SsaoConstants makeSsaoConstants(const SsaoPass& pass, const SsaoCamera& camera) {
    const SsaoSettings& s = pass.settings;
    shared::SsaoConstants c{};
    c.viewProj = camera.viewProj;
    c.prevViewProj = pass.historyValid ? pass.previous.viewProj : camera.viewProj;
    c.camera = vec4(camera.position, pass.historyValid ? 1.0f : 0.0f);
    c.prevCamera = vec4(pass.historyValid ? pass.previous.position : camera.position, 0.0f);
    c.params = vec4(s.radius, s.thickness * s.radius, s.spiralTurns,
                    shared::ssaoFrameRotation(pass.frame));
    // Step jitter: the golden-ratio sequence over frames, so no two nearby frames repeat.
    const float jitter = float(pass.frame) * 0.61803398875f;
    c.sampling =
        vec4(float(s.taps), float(s.steps), jitter - std::floor(jitter), float(s.historyFrames));
    c.size = glm::ivec4(int(pass.extent.width), int(pass.extent.height), int(pass.work.width),
                        int(pass.work.height));
    // Blur: radius (work texels); a tap 1 % of the view distance (+ 1 cm) off the centre's tangent
    // plane gets weight 0; normal agreement to the 8th power; resolution scale.
    c.blur = vec4(float(s.blurRadius), 0.01f, 8.0f, s.halfResolution ? 2.0f : 1.0f);
    return c;
}

void record(VkCommandBuffer cmd, SsaoPass& pass, const GBufferPass& gbuffer,
            const SsaoCamera& camera, gfx::GpuTimer* timer) {
    using namespace gfx;
    const PassScope scope(cmd, timer, "ssao");
    if (pass.extent.width != gbuffer.extent.width || pass.extent.height != gbuffer.extent.height)
        fail("ssao: pass extent {}x{} differs from the G-buffer's {}x{} (call resize first)",
             pass.extent.width, pass.extent.height, gbuffer.extent.width, gbuffer.extent.height);
    if (!pass.settings.enabled) {
        const VkClearColorValue one{{1.0f, 1.0f, 1.0f, 1.0f}};
        const VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        use(cmd, pass.ao, transferWrite(VK_IMAGE_LAYOUT_GENERAL).discarding());
        vkCmdClearColorImage(cmd, pass.ao.image, VK_IMAGE_LAYOUT_GENERAL, &one, 1, &range);
        pass.historyValid = false;
        ++pass.frame;
        return;
    }

    pass.constants = makeSsaoConstants(pass, camera);
    std::memcpy(pass.ubo.data, &pass.constants, sizeof(pass.constants));

    const Image& prev = pass.history[pass.current ^ 1u];
    const Image& cur = pass.history[pass.current];
    // The G-buffer is read from compute. The history written last frame is read now (before its
    // first frame it is only made GENERAL: historyValid is false, nothing of it is used); this
    // frame's history and the scratch targets are rewritten from scratch.
    const VkImageLayout general = VK_IMAGE_LAYOUT_GENERAL;
    Barriers(cmd)
        .use(gbuffer.position, sampled(kCompute))
        .use(gbuffer.normal, sampled(kCompute))
        .use(pass.rawAo, storageWrite(kCompute).discarding())
        .use(prev, sampled(kCompute, general))
        .use(cur, storageWrite(kCompute).discarding())
        .use(pass.blurTemp, storageWrite(kCompute).discarding())
        .use(pass.ao, storageWrite(kCompute).discarding());

    const VkImageLayout readOnly = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
    const VkSampler s = pass.pointSampler;

    bindPipeline(cmd, pass.raw);
    pushBindings(cmd, pass.raw,
                 Bindings()
                     .sampled(0, gbuffer.position.view, s, readOnly)
                     .sampled(1, gbuffer.normal.view, s, readOnly)
                     .buffer(2, pass.ubo)
                     .image(3, pass.rawAo.view, general));
    dispatchThreads(cmd, pass.raw, pass.work.width, pass.work.height);
    use(cmd, pass.rawAo, sampled(kCompute, general));

    bindPipeline(cmd, pass.temporal);
    pushBindings(cmd, pass.temporal,
                 Bindings()
                     .sampled(0, pass.rawAo.view, s, general)
                     .sampled(1, gbuffer.position.view, s, readOnly)
                     .sampled(2, prev.view, s, general)
                     .buffer(3, pass.ubo)
                     .image(4, cur.view, general));
    dispatchThreads(cmd, pass.temporal, pass.work.width, pass.work.height);
    use(cmd, cur, sampled(kCompute, general));

    bindPipeline(cmd, pass.blur);
    pushBindings(cmd, pass.blur,
                 Bindings()
                     .sampled(0, cur.view, s, general)
                     .sampled(1, gbuffer.position.view, s, readOnly)
                     .sampled(2, gbuffer.normal.view, s, readOnly)
                     .buffer(3, pass.ubo)
                     .image(4, pass.blurTemp.view, general));
    pushConstants(cmd, pass.blur, glm::ivec4(1, 0, 0, 0));
    dispatchThreads(cmd, pass.blur, pass.work.width, pass.work.height);
    use(cmd, pass.blurTemp, sampled(kCompute, general));

    pushBindings(cmd, pass.blur,
                 Bindings()
                     .sampled(0, pass.blurTemp.view, s, general)
                     .sampled(1, gbuffer.position.view, s, readOnly)
                     .sampled(2, gbuffer.normal.view, s, readOnly)
                     .buffer(3, pass.ubo)
                     .image(4, pass.ao.view, general));
    pushConstants(cmd, pass.blur, glm::ivec4(0, 1, 1, 0));
    dispatchThreads(cmd, pass.blur, pass.extent.width, pass.extent.height);

    pass.previous = camera;
    pass.historyValid = pass.settings.historyFrames > 1;
    pass.current ^= 1u;
    ++pass.frame;
}

void destroy(gfx::Context& ctx, SsaoPass& pass) {
    destroyTargets(ctx, pass);
    gfx::destroyBuffer(ctx, pass.ubo);
    gfx::destroySampler(ctx, pass.pointSampler);
    gfx::destroyPipeline(ctx, pass.raw);
    gfx::destroyPipeline(ctx, pass.temporal);
    gfx::destroyPipeline(ctx, pass.blur);
    gfx::destroyShader(ctx, pass.rawShader);
    gfx::destroyShader(ctx, pass.temporalShader);
    gfx::destroyShader(ctx, pass.blurShader);
    pass = {};
}

} // namespace meridian::render
