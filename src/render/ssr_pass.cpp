#include "render/ssr_pass.h"

#include "core/error.h"
#include "render/pass.h"

#include <cstring>

namespace meridian::render {

namespace {

constexpr VkPipelineStageFlags2 kCompute = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;

gfx::Image target(gfx::Context& ctx, VkExtent2D e, const char* name) {
    return gfx::createImage(ctx, {.format = kSsrFormat,
                                  .width = e.width,
                                  .height = e.height,
                                  .usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
                                  .name = name});
}

void destroyTargets(gfx::Context& ctx, SsrPass& pass) {
    gfx::destroyImage(ctx, pass.hit);
    gfx::destroyImage(ctx, pass.color);
    gfx::destroyImage(ctx, pass.blurred);
    gfx::destroyImage(ctx, pass.ssr);
    gfx::destroyBuffer(ctx, pass.tileList);
    gfx::destroyBuffer(ctx, pass.pixelList);
}

void clearImage(VkCommandBuffer cmd, const gfx::Image& img, float value) {
    const VkClearColorValue c{{value, value, value, value}};
    const VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    vkCmdClearColorImage(cmd, img.image, VK_IMAGE_LAYOUT_GENERAL, &c, 1, &range);
}

} // namespace

void validate(const SsrSettings& s) {
    if (!(s.maxRoughness > 0.0f && s.maxRoughness <= 1.0f))
        fail("ssr max roughness {}: must be in (0, 1]", s.maxRoughness);
    if (!(s.f0 >= 0.0f && s.f0 <= 1.0f)) fail("ssr f0 {}: must be in [0, 1]", s.f0);
    if (!(s.reflectanceThreshold >= 0.0f && s.reflectanceThreshold < 1.0f))
        fail("ssr reflectance threshold {}: must be in [0, 1)", s.reflectanceThreshold);
    if (!(s.maxDistance > 0.0f && s.maxDistance <= 10000.0f))
        fail("ssr max distance {}: must be in (0, 10000] metres", s.maxDistance);
    if (!(s.thickness > 0.0f && s.thickness <= 100.0f))
        fail("ssr thickness {}: must be in (0, 100] metres", s.thickness);
    if (s.steps < 1 || s.steps > 256) fail("ssr steps {}: must be 1..256", s.steps);
    if (s.refineSteps > 16) fail("ssr refine steps {}: must be 0..16", s.refineSteps);
    if (!(s.maxBlurRadius >= 0.0f && s.maxBlurRadius <= 16.0f))
        fail("ssr max blur radius {}: must be in [0, 16] texels", s.maxBlurRadius);
    if (!(s.reflectanceTolerance > 0.0f && s.reflectanceTolerance <= 10.0f))
        fail("ssr reflectance tolerance {}: must be in (0, 10]", s.reflectanceTolerance);
}

SsrPass createSsrPass(gfx::Context& ctx, const SsrSettings& settings) {
    validate(settings);
    SsrPass pass;
    pass.settings = settings;
    pass.tilesShader = gfx::loadShader(ctx, "ssr_tiles.comp");
    pass.marchShader = gfx::loadShader(ctx, "ssr_march.comp");
    pass.blurShader = gfx::loadShader(ctx, "ssr_blur.comp");
    pass.upsampleShader = gfx::loadShader(ctx, "ssr_upsample.comp");
    pass.tiles = gfx::createComputePipeline(ctx, pass.tilesShader);
    pass.march = gfx::createComputePipeline(ctx, pass.marchShader);
    pass.blur = gfx::createComputePipeline(ctx, pass.blurShader);
    pass.upsample = gfx::createComputePipeline(ctx, pass.upsampleShader);
    // Storage too: the compute shaders read it as a read-only storage buffer (docs/gfx.md).
    pass.ubo = gfx::createBuffer(
        ctx, {.size = sizeof(shared::SsrConstants),
              .usage = VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
              .memory = gfx::MemoryUsage::Upload,
              .name = "ssr constants"});
    pass.pointSampler = gfx::createSampler(ctx, {.filter = VK_FILTER_NEAREST,
                                                 .mipmap = VK_SAMPLER_MIPMAP_MODE_NEAREST,
                                                 .maxLod = 0.0f,
                                                 .name = "ssr point"});
    return pass;
}

void configure(gfx::Context&, SsrPass& pass, const SsrSettings& settings) {
    if (pass.settings == settings) return;
    validate(settings);
    pass.settings = settings;
}

void resize(gfx::Context& ctx, SsrPass& pass, VkExtent2D extent) {
    if (pass.extent.width == extent.width && pass.extent.height == extent.height && pass.ssr.image)
        return;
    destroyTargets(ctx, pass);
    pass.half = {(extent.width + 1) / 2, (extent.height + 1) / 2};
    const uint32_t tile = uint32_t(shared::kSsrTileSize);
    pass.tileCount = {(extent.width + tile - 1) / tile, (extent.height + tile - 1) / tile};
    pass.hit = target(ctx, pass.half, "ssr hit");
    pass.color = target(ctx, pass.half, "ssr colour");
    pass.blurred = target(ctx, pass.half, "ssr blurred");
    pass.ssr = target(ctx, extent, "ssr");
    pass.tileList = gfx::createBuffer(
        ctx, {.size = 16 + 4 * VkDeviceSize(pass.tileCount.width) * pass.tileCount.height,
              .usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT |
                       VK_BUFFER_USAGE_TRANSFER_DST_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
              .memory = gfx::MemoryUsage::GpuOnly,
              .name = "ssr tile list"});
    pass.pixelList = gfx::createBuffer(
        ctx, {.size = 16 + 4 * VkDeviceSize(pass.half.width) * pass.half.height,
              .usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT |
                       VK_BUFFER_USAGE_TRANSFER_DST_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
              .memory = gfx::MemoryUsage::GpuOnly,
              .name = "ssr pixel list"});
    pass.extent = extent;
}

shared::SsrConstants makeSsrConstants(const SsrPass& pass, const SsrView& view, bool ssaoBound) {
    const SsrSettings& s = pass.settings;
    shared::SsrConstants c{};
    c.viewProj = view.viewProj;
    const float jitter = float(pass.frame) * 0.61803398875f;
    c.camera = vec4(view.camera, jitter - std::floor(jitter));
    for (size_t i = 0; i < 6; ++i) c.sky[i] = vec4(view.sky[i], 0.0f);
    c.march = vec4(s.maxDistance, s.thickness, float(s.steps), float(s.refineSteps));
    c.surface = vec4(s.maxRoughness, s.f0, s.reflectanceThreshold, s.maxBlurRadius);
    // A neighbour 2 % of the view distance (+ 1 cm) off the tangent plane is another surface.
    c.upsample = vec4(s.reflectanceTolerance, 0.02f, ssaoBound ? 1.0f : 0.0f, 0.0f);
    c.size = glm::ivec4(int(pass.extent.width), int(pass.extent.height), int(pass.half.width),
                        int(pass.half.height));
    c.tiles = glm::ivec4(int(pass.tileCount.width), int(pass.tileCount.height), 0, 0);
    return c;
}

namespace {

constexpr VkImageLayout kGeneral = VK_IMAGE_LAYOUT_GENERAL;
constexpr VkImageLayout kReadOnly = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;

// Stage 1: resets the lists, clears every target and lists the reflective tiles and pixels.
void recordTiles(VkCommandBuffer cmd, SsrPass& pass, const GBufferPass& gbuffer,
                 const SsrInputs& in, gfx::GpuTimer* stepTimer) {
    using namespace gfx;
    const PassScope step(cmd, stepTimer, "ssr tiles");
    // Reset the lists' indirect arguments to (0, 1, 1, 0), after the previous frame's indirect
    // and compute reads of them (their records).
    Barriers(cmd).use(pass.tileList, transferWrite()).use(pass.pixelList, transferWrite());
    const uint32_t args[4] = {0, 1, 1, 0};
    vkCmdUpdateBuffer(cmd, pass.tileList.buffer, 0, sizeof(args), args);
    vkCmdUpdateBuffer(cmd, pass.pixelList.buffer, 0, sizeof(args), args);
    // The march writes only the listed pixels, the blur and the upsampling only the listed
    // tiles: the rest of every target must read as "not reflective" (0), so all are cleared
    // first (what the passes would have written there; a clear costs far less than a dispatch).
    Barriers(cmd)
        .use(pass.hit, transferWrite(kGeneral).discarding())
        .use(pass.color, transferWrite(kGeneral).discarding())
        .use(pass.blurred, transferWrite(kGeneral).discarding())
        .use(pass.ssr, transferWrite(kGeneral).discarding())
        .use(gbuffer.position, sampled(kCompute))
        .use(gbuffer.normal, sampled(kCompute))
        .use(*in.direct, sampled(kCompute))
        .use(*in.sky, sampled(kCompute))
        .use(*in.indirect, sampled(kCompute))
        .use(in.ssao ? *in.ssao : *in.sky, sampled(kCompute));
    clearImage(cmd, pass.hit, 0.0f);
    clearImage(cmd, pass.color, 0.0f);
    clearImage(cmd, pass.blurred, 0.0f);
    clearImage(cmd, pass.ssr, 0.0f);
    Barriers(cmd)
        .use(pass.tileList, storageReadWrite(kCompute))
        .use(pass.pixelList, storageReadWrite(kCompute));

    const VkSampler s = pass.pointSampler;
    bindPipeline(cmd, pass.tiles);
    pushBindings(cmd, pass.tiles,
                 Bindings()
                     .sampled(0, gbuffer.position.view, s, kReadOnly)
                     .sampled(1, gbuffer.normal.view, s, kReadOnly)
                     .buffer(2, pass.ubo)
                     .buffer(3, pass.tileList)
                     .buffer(4, pass.pixelList));
    dispatchThreads(cmd, pass.tiles, pass.extent.width, pass.extent.height);
}

// Stage 2: marches the listed pixels at half resolution (hit and colour targets).
void recordMarch(VkCommandBuffer cmd, SsrPass& pass, const GBufferPass& gbuffer,
                 const SsrInputs& in, gfx::GpuTimer* stepTimer) {
    using namespace gfx;
    const PassScope step(cmd, stepTimer, "ssr march");
    // The lists as the tiles pass left them, read as indirect arguments and by the shaders.
    const Use listed = indirectRead() | storageRead(kCompute);
    Barriers(cmd)
        .use(pass.hit, storageWrite(kCompute))
        .use(pass.color, storageWrite(kCompute))
        .use(pass.pixelList, listed)
        .use(pass.tileList, listed);

    const VkSampler s = pass.pointSampler;
    bindPipeline(cmd, pass.march);
    pushBindings(cmd, pass.march,
                 Bindings()
                     .sampled(0, gbuffer.position.view, s, kReadOnly)
                     .sampled(1, gbuffer.normal.view, s, kReadOnly)
                     .sampled(2, in.direct->view, s, kReadOnly)
                     .sampled(3, in.sky->view, s, kReadOnly)
                     .sampled(4, in.indirect->view, s, kReadOnly)
                     .buffer(5, pass.ubo)
                     .buffer(6, pass.pixelList)
                     .image(7, pass.hit.view, kGeneral)
                     .image(8, pass.color.view, kGeneral)
                     // Without SSAO the sky layer stands in (the shader does not read it then).
                     .sampled(9, (in.ssao ? in.ssao : in.sky)->view, s, kReadOnly));
    vkCmdDispatchIndirect(cmd, pass.pixelList.buffer, 0);
}

// Stage 3: blurs the marched colour by roughness over the listed tiles.
void recordBlur(VkCommandBuffer cmd, SsrPass& pass, const GBufferPass& gbuffer,
                gfx::GpuTimer* stepTimer) {
    using namespace gfx;
    const PassScope step(cmd, stepTimer, "ssr blur");
    Barriers(cmd)
        .use(pass.color, sampled(kCompute, kGeneral))
        .use(pass.blurred, storageWrite(kCompute));

    const VkSampler s = pass.pointSampler;
    bindPipeline(cmd, pass.blur);
    pushBindings(cmd, pass.blur,
                 Bindings()
                     .sampled(0, pass.color.view, s, kGeneral)
                     .sampled(1, gbuffer.position.view, s, kReadOnly)
                     .sampled(2, gbuffer.normal.view, s, kReadOnly)
                     .buffer(3, pass.ubo)
                     .image(4, pass.blurred.view, kGeneral)
                     .buffer(5, pass.tileList));
    vkCmdDispatchIndirect(cmd, pass.tileList.buffer, 0);
}

// Stage 4: upsamples the blurred reflection to full resolution over the listed tiles.
void recordUpsample(VkCommandBuffer cmd, SsrPass& pass, const GBufferPass& gbuffer,
                    const SsrInputs& in, gfx::GpuTimer* stepTimer) {
    using namespace gfx;
    const PassScope step(cmd, stepTimer, "ssr upsample");
    Barriers(cmd)
        .use(pass.blurred, sampled(kCompute, kGeneral))
        .use(pass.ssr, storageWrite(kCompute));

    const VkSampler s = pass.pointSampler;
    bindPipeline(cmd, pass.upsample);
    pushBindings(cmd, pass.upsample,
                 Bindings()
                     .sampled(0, pass.blurred.view, s, kGeneral)
                     .sampled(1, gbuffer.position.view, s, kReadOnly)
                     .sampled(2, gbuffer.normal.view, s, kReadOnly)
                     .sampled(3, in.sky->view, s, kReadOnly)
                     .buffer(4, pass.ubo)
                     .image(5, pass.ssr.view, kGeneral)
                     .buffer(6, pass.tileList));
    vkCmdDispatchIndirect(cmd, pass.tileList.buffer, 0);
}

} // namespace

void record(VkCommandBuffer cmd, SsrPass& pass, const GBufferPass& gbuffer, const SsrInputs& in,
            const SsrView& view, gfx::GpuTimer* timer) {
    using namespace gfx;
    // The pass's scope, or with stepScopes one per step (bench/ssr.cpp).
    const PassScope scope(cmd, pass.stepScopes ? nullptr : timer, "ssr");
    gfx::GpuTimer* const stepTimer = pass.stepScopes ? timer : nullptr;
    if (pass.extent.width != gbuffer.extent.width || pass.extent.height != gbuffer.extent.height)
        fail("ssr: pass extent {}x{} differs from the G-buffer's {}x{} (call resize first)",
             pass.extent.width, pass.extent.height, gbuffer.extent.width, gbuffer.extent.height);
    if (!in.direct || !in.sky || !in.indirect) fail("ssr: the three lighting layers are required");
    if (!pass.settings.enabled) {
        Barriers(cmd)
            .use(pass.ssr, transferWrite(kGeneral).discarding())
            .use(pass.hit, transferWrite(kGeneral).discarding());
        clearImage(cmd, pass.ssr, 0.0f);
        clearImage(cmd, pass.hit, 0.0f);
        ++pass.frame;
        return;
    }
    pass.constants = makeSsrConstants(pass, view, in.ssao != nullptr);
    std::memcpy(pass.ubo.data, &pass.constants, sizeof(pass.constants));
    recordTiles(cmd, pass, gbuffer, in, stepTimer);
    recordMarch(cmd, pass, gbuffer, in, stepTimer);
    recordBlur(cmd, pass, gbuffer, stepTimer);
    recordUpsample(cmd, pass, gbuffer, in, stepTimer);
    ++pass.frame;
}

uint32_t readListedTiles(gfx::Context& ctx, const SsrPass& pass) {
    const std::vector<uint8_t> bytes = gfx::readBuffer(ctx, pass.tileList, 0, 4);
    uint32_t count = 0;
    std::memcpy(&count, bytes.data(), 4);
    return count;
}

uint32_t readMarchedPixels(gfx::Context& ctx, const SsrPass& pass) {
    const std::vector<uint8_t> bytes = gfx::readBuffer(ctx, pass.pixelList, 12, 4);
    uint32_t count = 0;
    std::memcpy(&count, bytes.data(), 4);
    return count;
}

void destroy(gfx::Context& ctx, SsrPass& pass) {
    destroyTargets(ctx, pass);
    gfx::destroyBuffer(ctx, pass.ubo);
    gfx::destroySampler(ctx, pass.pointSampler);
    gfx::destroyPipeline(ctx, pass.tiles);
    gfx::destroyPipeline(ctx, pass.march);
    gfx::destroyPipeline(ctx, pass.blur);
    gfx::destroyPipeline(ctx, pass.upsample);
    gfx::destroyShader(ctx, pass.tilesShader);
    gfx::destroyShader(ctx, pass.marchShader);
    gfx::destroyShader(ctx, pass.blurShader);
    gfx::destroyShader(ctx, pass.upsampleShader);
    pass = {};
}

} // namespace meridian::render
