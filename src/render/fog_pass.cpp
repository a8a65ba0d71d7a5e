#include "render/fog_pass.h"

#include "core/error.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace meridian::render {

namespace {

constexpr VkFormat kDensityFormat = kFogDensityFormat;
constexpr VkFormat kVolumeFormat = kFogVolumeFormat;
constexpr VkFormat kVolumeFormat2D = VK_FORMAT_R16G16B16A16_SFLOAT; // the LUT stand-in
constexpr VkImageUsageFlags kVolumeUsage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
gfx::Image createVolume(gfx::Context& ctx, VkFormat format, const FogSettings& s,
                        const char* name) {
    return gfx::createImage(ctx, {.kind = gfx::ImageKind::Image3D,
                                  .format = format,
                                  .width = s.width,
                                  .height = s.height,
                                  .depth = s.slices,
                                  .usage = kVolumeUsage,
                                  .name = name});
}

void destroyVolumes(gfx::Context& ctx, FogPass& pass) {
    gfx::destroyImage(ctx, pass.densityVolume);
    for (gfx::Image& v : pass.lightVolumes) gfx::destroyImage(ctx, v);
    gfx::destroyImage(ctx, pass.integrated);
    gfx::destroyBuffer(ctx, pass.lightsSsbo);
    gfx::destroyBuffer(ctx, pass.boxesSsbo);
}

// Volumes, light and box buffers for the pass's settings. The integrated volume starts as "no fog"
// (in-scattering 0, transmittance 1), so a frame that applies it before any fog was computed (or
// with the fog disabled) sees clear air.
void createVolumes(gfx::Context& ctx, FogPass& pass) {
    const FogSettings& s = pass.settings;
    pass.densityVolume = createVolume(ctx, kDensityFormat, s, "fog density");
    pass.lightVolumes[0] = createVolume(ctx, kVolumeFormat, s, "fog lighting 0");
    pass.lightVolumes[1] = createVolume(ctx, kVolumeFormat, s, "fog lighting 1");
    pass.integrated = createVolume(ctx, kVolumeFormat, s, "fog integrated");
    pass.lightsSsbo =
        gfx::createBuffer(ctx, {.size = sizeof(shared::FogLight) * std::max<size_t>(s.maxLights, 1),
                                .usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                .memory = gfx::MemoryUsage::Upload,
                                .name = "fog lights"});
    pass.boxesSsbo = gfx::createBuffer(
        ctx, {.size = sizeof(shared::FogBox) * std::max<size_t>(s.boxes.size(), 1),
              .usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
              .memory = gfx::MemoryUsage::Upload,
              .name = "fog boxes"});
    auto* boxes = static_cast<shared::FogBox*>(pass.boxesSsbo.data);
    boxes[0] = {};
    for (size_t i = 0; i < s.boxes.size(); ++i) {
        const FogBoxSettings& b = s.boxes[i];
        boxes[i] = {vec4(b.bounds.min, b.density), vec4(b.bounds.max, b.edge)};
    }

    gfx::submitOnce(ctx, [&](VkCommandBuffer cmd) {
        using namespace gfx;
        const std::array<const Image*, 4> volumes = {&pass.densityVolume, &pass.lightVolumes[0],
                                                     &pass.lightVolumes[1], &pass.integrated};
        {
            Barriers before(cmd);
            for (const Image* v : volumes)
                before.use(*v, transferWrite(VK_IMAGE_LAYOUT_GENERAL).discarding());
        }
        const VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        const VkClearColorValue zero{{0.0f, 0.0f, 0.0f, 0.0f}};
        const VkClearColorValue clearAir{{0.0f, 0.0f, 0.0f, 1.0f}};
        for (const Image* v : volumes)
            vkCmdClearColorImage(cmd, v->image, VK_IMAGE_LAYOUT_GENERAL,
                                 v == &pass.integrated ? &clearAir : &zero, 1, &range);
        // The next uses (this pass's dispatches, compose's read) wait on the clears from the
        // volumes' records.
    });
    pass.historyValid = false;
    pass.frameIndex = 0;
    pass.current = 0;
}

void checkRange(double v, double lo, double hi, const char* name) {
    if (!(v >= lo && v <= hi)) fail("fog: {} {} is outside {}..{}", name, v, lo, hi);
}

// The lights that can reach the volume, nearest first, at most maxLights, in the GPU layout.
std::vector<shared::FogLight> gatherLights(const FogSettings& s, const FogInputs& in) {
    struct Candidate {
        float distance;
        const Light* light;
    };
    std::vector<Candidate> candidates;
    const float nightLights = std::clamp(in.nightLights, 0.0f, 1.0f);
    for (const Light& l : in.lights) {
        if (l.nightOnly && nightLights <= 0.0f) continue;
        if (l.intensity <= 0.0f) continue;
        const float d = glm::length(l.position - in.camera.position);
        // The volume lies within range / cos(half diagonal) of the camera; a light whose range
        // sphere misses a sphere of twice the range cannot light it.
        if (l.range > 0.0f && d - l.range > 2.0f * s.range) continue;
        candidates.push_back({d, &l});
    }
    std::sort(candidates.begin(), candidates.end(),
              [](const Candidate& a, const Candidate& b) { return a.distance < b.distance; });
    if (candidates.size() > s.maxLights) candidates.resize(s.maxLights);
    std::vector<shared::FogLight> out;
    out.reserve(candidates.size());
    for (const Candidate& c : candidates) {
        const Light& l = *c.light;
        const float scale = s.punctualScale * l.intensity * (l.nightOnly ? nightLights : 1.0f);
        const bool spot = l.type == Light::Type::Spot;
        const vec3 dir =
            glm::length(l.direction) > 0.0f ? glm::normalize(l.direction) : vec3(0.0f, 0.0f, -1.0f);
        const float cosOuter = std::cos(l.outerConeAngle);
        const float cosInner = std::cos(std::min(l.innerConeAngle, l.outerConeAngle));
        out.push_back({vec4(l.position, l.range), vec4(l.color * scale, spot ? 1.0f : 0.0f),
                       vec4(dir, cosOuter), vec4(cosInner, 0.0f, 0.0f, 0.0f)});
    }
    return out;
}

// The atmosphere's air in the fog's units: its coefficients are per km and its heights in km
// (shaders/shared/atmosphere.h), the fog's per metre and in metres.
void setAir(shared::FogConstants& c, const shared::AtmosphereConstants& a) {
    const float perM = 1e-3f;
    c.airRayleigh = vec4(vec3(a.rayleighScatter) * perM, a.rayleighScatter.w * 1000.0f);
    c.airMie = vec4(vec3(a.mieScatter) * perM, a.mieScatter.w * 1000.0f);
    c.airExtinction = vec4(vec3(a.mieExtinction) * perM, a.radii.z);
    const float ozone =
        shared::atmosphereOzoneDensity(a.camera.w, a.mieExtinction.w, a.ozoneAbsorption.w);
    c.airAbsorption = vec4(vec3(a.ozoneAbsorption) * (ozone * perM), 0.0f);
}

// The air's multiply-scattered light (docs/fog.md "Air"): the sky pass's lights at the top of
// the atmosphere under the overcast layer, as its visible sky is (docs/sky.md "Clouds").
void setAirMultiScatter(shared::FogConstants& c, const SkyPass& sky) {
    const shared::AtmosphereConstants& sun = sky.constants[0];
    const shared::AtmosphereConstants& night = sky.constants[1];
    const float clear = 1.0f - std::clamp(sun.cloud.x, 0.0f, 1.0f);
    c.airSun = vec4(vec3(sun.sunDirection), 1.0f);
    c.airSunMs = vec4(vec3(sun.sunIrradiance) * clear, sun.radii.x);
    c.airNight = vec4(vec3(night.sunDirection), sun.radii.y);
    c.airNightMs = vec4(vec3(night.sunIrradiance) * clear, 0.0f);
    c.airSkyMs = vec4(vec3(sun.overcast) * sun.cloud.x + vec3(sun.skyFloor), 0.0f);
}

} // namespace

void validate(const FogSettings& s) {
    checkRange(s.width, 1, 512, "width (froxels)");
    checkRange(s.height, 1, 512, "height (froxels)");
    checkRange(s.slices, 1, 512, "slices");
    checkRange(s.range, 1.0, 5000.0, "range (m)");
    checkRange(s.depthCurve, 0.01, 1000.0, "depth curve (m)");
    if (s.anisotropy) {
        const float g = *s.anisotropy;
        if (!(g > -1.0f && g < 1.0f)) fail("fog: anisotropy {} is outside (-1, 1)", g);
    }
    checkRange(s.historyWeight, 0.0, 0.99, "history weight");
    checkRange(s.historyMaxGap, 0.0, 3600.0, "history max gap (s)");
    checkRange(s.punctualScale, 0.0, 1e6, "punctual light scale");
    // fog_lighting.comp.glsl culls the lights into a 1024-bit mask per workgroup.
    checkRange(s.maxLights, 0, 1024, "max lights");
    for (size_t i = 0; i < s.boxes.size(); ++i) {
        const FogBoxSettings& b = s.boxes[i];
        if (!glm::all(glm::lessThan(b.bounds.min, b.bounds.max)))
            fail("fog: box {}: minimum corner is not below the maximum corner on every axis", i);
        if (!(b.density >= 0.0f) || !(b.edge >= 0.0f))
            fail("fog: box {}: density {} and edge {} must be >= 0", i, b.density, b.edge);
    }
}

FogPass createFogPass(gfx::Context& ctx, const FogSettings& settings) {
    validate(settings);
    FogPass pass;
    pass.settings = settings;
    pass.densityCs = gfx::loadShader(ctx, "fog_density.comp");
    pass.lightingCs = gfx::loadShader(ctx, "fog_lighting.comp");
    pass.accumulateCs = gfx::loadShader(ctx, "fog_accumulate.comp");
    pass.density = gfx::createComputePipeline(ctx, pass.densityCs);
    pass.lighting = gfx::createComputePipeline(ctx, pass.lightingCs);
    pass.accumulate = gfx::createComputePipeline(ctx, pass.accumulateCs);
    // Storage too: the compute shaders read it as a read-only storage buffer (docs/gfx.md).
    pass.constantsUbo = gfx::createBuffer(
        ctx, {.size = sizeof(shared::FogConstants),
              .usage = VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
              .memory = gfx::MemoryUsage::Upload,
              .name = "fog constants"});
    // Defined constants before the first frame (a default camera; the volume is clear air).
    pass.constants = makeFogConstants(settings, FogInputs{}, 0);
    std::memcpy(pass.constantsUbo.data, &pass.constants, sizeof(pass.constants));
    pass.linearSampler = gfx::createSampler(ctx, {.filter = VK_FILTER_LINEAR,
                                                  .mipmap = VK_SAMPLER_MIPMAP_MODE_NEAREST,
                                                  .address = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE,
                                                  .maxLod = 0.0f,
                                                  .name = "fog linear"});
    pass.noShadow = createUnshadowedMap(ctx, "fog no shadow");
    pass.noMultiScatter = gfx::createImage(
        ctx, {.format = kVolumeFormat2D,
              .width = 1,
              .height = 1,
              .usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
              .name = "fog no multiple scattering"});
    gfx::submitOnce(ctx, [&](VkCommandBuffer cmd) {
        gfx::use(cmd, pass.noMultiScatter, gfx::transferWrite().discarding());
        const VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        const VkClearColorValue zero{{0.0f, 0.0f, 0.0f, 0.0f}};
        vkCmdClearColorImage(cmd, pass.noMultiScatter.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                             &zero, 1, &range);
        gfx::publish(cmd, pass.noMultiScatter, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    });
    createVolumes(ctx, pass);
    return pass;
}

void resize(gfx::Context&, FogPass&, VkExtent2D) {}

void enableFogApply(gfx::Context& ctx, FogPass& pass) {
    if (pass.apply.pipeline) return;
    pass.applyCs = gfx::loadShader(ctx, "fog_apply.comp");
    pass.apply = gfx::createComputePipeline(ctx, pass.applyCs);
}

void configure(gfx::Context& ctx, FogPass& pass, const FogSettings& settings) {
    validate(settings);
    const FogSettings& old = pass.settings;
    const bool rebuild = old.width != settings.width || old.height != settings.height ||
                         old.slices != settings.slices || old.maxLights != settings.maxLights ||
                         old.boxes.size() != settings.boxes.size() || !pass.integrated.image ||
                         // Turned off: the rebuilt volume holds clear air for the readers.
                         (old.enabled && !settings.enabled);
    // No wait here: the caller's frame has finished (FrameRenderer::render waits for its frame
    // once, before it configures or resizes any pass), so nothing submitted still reads them.
    pass.settings = settings;
    if (rebuild) {
        destroyVolumes(ctx, pass);
        createVolumes(ctx, pass);
        return;
    }
    auto* boxes = static_cast<shared::FogBox*>(pass.boxesSsbo.data);
    for (size_t i = 0; i < settings.boxes.size(); ++i) {
        const FogBoxSettings& b = settings.boxes[i];
        boxes[i] = {vec4(b.bounds.min, b.density), vec4(b.bounds.max, b.edge)};
    }
    pass.historyValid = false;
}

shared::FogConstants makeFogConstants(const FogSettings& s, const FogInputs& in,
                                      uint32_t frameIndex) {
    shared::FogConstants c{};
    const mat4 viewProj = in.camera.projection(in.aspect) * in.camera.view();
    c.invViewProj = glm::inverse(viewProj);
    c.prevViewProj = viewProj;
    const vec3 forward = in.camera.forward();
    c.camera = vec4(in.camera.position, s.range);
    c.forward = vec4(forward, s.depthCurve);
    c.prevCamera = vec4(in.camera.position, 0.0f);
    c.prevForward = vec4(forward, 0.0f);
    c.grid = glm::ivec4(int(s.width), int(s.height), int(s.slices), int(frameIndex));
    const float g = std::clamp(s.anisotropy.value_or(in.fog.anisotropy), -0.99f, 0.99f);
    c.scattering = vec4(in.fog.scattering, in.fog.heightFalloff);
    c.absorption = vec4(in.fog.absorption, g);
    // Jittered slices: with the temporal blend on, each frame samples a different depth inside
    // every slice (the additive recurrence of the golden ratio, a low-discrepancy sequence), so
    // that the blended history averages the slice rather than point-sampling its centre.
    const float jitter =
        s.temporal ? float(std::fmod(0.5 + double(frameIndex) * 0.6180339887498949, 1.0)) : 0.5f;
    const float noiseScale = std::max(in.fog.noiseScale, 0.01f);
    c.noise = vec4(std::clamp(in.fog.noise, 0.0f, 1.0f), 1.0f / noiseScale, jitter, 0.0f);
    // The lattice hash takes any integer cell, so the offset needs no wrapping; a float keeps
    // about 1 cm of precision after a whole day of 1 m/s wind (86 km).
    c.windOffset = vec4(in.fog.wind * float(in.time), 0.0f);
    const bool shadows = s.shadows && in.shadows && in.cascades;
    c.lightDirection = vec4(glm::normalize(in.lightDirection), shadows ? 1.0f : 0.0f);
    c.lightIrradiance = vec4(in.lightIrradiance, 0.0f);
    // The sky as an ambient cube of irradiance colours C_f; the radiance it sends along d is
    // E_sky(d) / pi (docs/renderer.md). Scattered isotropically, the mean of that radiance over
    // the sphere: the weights n_i^2 average to 1/3 per axis, split evenly between the two faces,
    // so the mean is sum(C_f) / 6 / pi. (The phase function's anisotropy is not applied to the
    // sky: it is broad enough that the isotropic mean is within a few percent for g < 0.7.)
    vec3 skySum(0.0f);
    for (const vec3& f : in.sky) skySum += f;
    c.ambient = vec4(skySum / (6.0f * float(shared::kSharedPi)), 0.0f);
    if (shadows) {
        for (int i = 0; i < 4; ++i) c.cascade[i] = (*in.cascades)[size_t(i)].worldToShadow;
        c.shadow = vec4(float(in.shadows->size), 0.0f, 0.0f, 0.0f);
    } else {
        for (int i = 0; i < 4; ++i) c.cascade[i] = mat4(1.0f);
        c.shadow = vec4(1.0f, 0.0f, 0.0f, 0.0f);
    }
    c.counts = glm::ivec4(0, int(s.boxes.size()), 0, 0);
    if (in.atmosphere && s.air) {
        setAir(c, *in.atmosphere);
        if (in.skyPass && in.skyPass->valid) setAirMultiScatter(c, *in.skyPass);
    }
    return c;
}

void record(VkCommandBuffer cmd, FogPass& pass, const FogInputs& in, gfx::GpuTimer* timer) {
    using namespace gfx;
    const FogSettings& s = pass.settings;
    if (!s.enabled) {
        // The volume holds clear air; the constants still give apply a defined coordinate, and
        // no air (compose must not take the air of the range out of the sky).
        shared::FogConstants c = makeFogConstants(s, in, 0);
        c.airRayleigh = c.airMie = c.airExtinction = c.airAbsorption = vec4(0.0f);
        std::memcpy(pass.constantsUbo.data, &c, sizeof(c));
        pass.constants = c;
        return;
    }

    if (pass.historyValid && !(std::abs(in.time - pass.lastTime) <= double(s.historyMaxGap)))
        resetHistory(pass);
    pass.lastTime = in.time;
    shared::FogConstants c = makeFogConstants(s, in, pass.frameIndex);
    const std::vector<shared::FogLight> lights = gatherLights(s, in);
    if (!lights.empty())
        std::memcpy(pass.lightsSsbo.data, lights.data(), lights.size() * sizeof(lights[0]));
    c.counts.x = int(lights.size());
    const mat4 viewProj = c.prevViewProj; // this frame's, kept for the next frame
    if (s.temporal && pass.historyValid) {
        c.prevViewProj = pass.constants.prevViewProj;
        c.prevCamera = vec4(vec3(pass.constants.camera), 1.0f);
        c.prevForward = vec4(vec3(pass.constants.forward), s.historyWeight);
    }
    std::memcpy(pass.constantsUbo.data, &c, sizeof(c));
    c.prevViewProj = viewProj;
    pass.constants = c;
    pass.lightCount = uint32_t(lights.size());

    const uint32_t cur = pass.historyValid ? 1u - pass.current : pass.current;
    const Image& lightOut = pass.lightVolumes[cur];
    const Image& history = pass.lightVolumes[1u - cur];
    const bool shadows = c.lightDirection.w > 0.5f;

    // Each volume after its previous use (last frame's reads, the history's writes, compose's
    // read of the integrated volume, the clears of createVolumes): their records say which.
    const VkPipelineStageFlags2 cs = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
    {
        Barriers before(cmd);
        before.use(pass.densityVolume, storageWrite(cs))
            .use(lightOut, storageWrite(cs))
            .use(history, sampled(cs, VK_IMAGE_LAYOUT_GENERAL))
            .use(pass.integrated, storageWrite(cs));
        if (shadows) before.use(in.shadows->maps, sampled(cs));
    }

    // Pass 1: density.
    if (timer) timerBegin(cmd, *timer, "fog density");
    bindPipeline(cmd, pass.density);
    pushBindings(cmd, pass.density,
                 Bindings()
                     .image(0, pass.densityVolume.view, VK_IMAGE_LAYOUT_GENERAL)
                     .buffer(1, pass.constantsUbo)
                     .buffer(2, pass.boxesSsbo));
    dispatchThreads(cmd, pass.density, s.width, s.height, s.slices);
    if (timer) timerEnd(cmd, *timer);
    use(cmd, pass.densityVolume, storageRead(cs));

    // Pass 2: lighting (+ temporal blend with the other light volume).
    if (timer) timerBegin(cmd, *timer, "fog lighting");
    bindPipeline(cmd, pass.lighting);
    const VkImageView shadowView = shadows ? in.shadows->maps.view : pass.noShadow.image.view;
    const VkSampler shadowSampler =
        shadows ? in.shadows->compareSampler : pass.noShadow.compareSampler;
    const gfx::Image& multiScatter =
        c.airSun.w > 0.5f && in.skyPass ? in.skyPass->multiScatterLut : pass.noMultiScatter;
    use(cmd, multiScatter, sampled(cs));
    pushBindings(cmd, pass.lighting,
                 Bindings()
                     .image(0, pass.densityVolume.view, VK_IMAGE_LAYOUT_GENERAL)
                     .image(1, lightOut.view, VK_IMAGE_LAYOUT_GENERAL)
                     .sampled(2, history.view, pass.linearSampler, VK_IMAGE_LAYOUT_GENERAL)
                     .sampled(3, shadowView, shadowSampler)
                     .buffer(4, pass.constantsUbo)
                     .buffer(5, pass.lightsSsbo)
                     .sampled(6, multiScatter.view, pass.linearSampler));
    dispatchThreads(cmd, pass.lighting, s.width, s.height, s.slices);
    if (timer) timerEnd(cmd, *timer);
    use(cmd, lightOut, storageRead(cs));

    // Pass 3: front-to-back accumulation, one thread per froxel column.
    if (timer) timerBegin(cmd, *timer, "fog accumulate");
    bindPipeline(cmd, pass.accumulate);
    pushBindings(cmd, pass.accumulate,
                 Bindings()
                     .image(0, lightOut.view, VK_IMAGE_LAYOUT_GENERAL)
                     .image(1, pass.integrated.view, VK_IMAGE_LAYOUT_GENERAL)
                     .buffer(2, pass.constantsUbo));
    dispatchThreads(cmd, pass.accumulate, s.width, s.height);
    if (timer) timerEnd(cmd, *timer);

    pass.current = cur;
    pass.historyValid = s.temporal;
    ++pass.frameIndex;
}

void recordApply(VkCommandBuffer cmd, const FogPass& pass, const gfx::Image& positions,
                 const gfx::Image& colours, const gfx::Image& result, const gfx::Image& fogOut) {
    using namespace gfx;
    if (!pass.apply.pipeline) fail("fog: recordApply without enableFogApply");
    const VkPipelineStageFlags2 cs = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
    Barriers(cmd)
        .use(positions, storageRead(cs))
        .use(colours, storageRead(cs))
        .use(result, storageWrite(cs))
        .use(fogOut, storageWrite(cs))
        .use(pass.integrated, sampled(cs));
    bindPipeline(cmd, pass.apply);
    pushBindings(cmd, pass.apply,
                 Bindings()
                     .image(0, positions.view, VK_IMAGE_LAYOUT_GENERAL)
                     .image(1, colours.view, VK_IMAGE_LAYOUT_GENERAL)
                     .image(2, result.view, VK_IMAGE_LAYOUT_GENERAL)
                     .image(3, fogOut.view, VK_IMAGE_LAYOUT_GENERAL)
                     .sampled(4, pass.integrated.view, pass.linearSampler)
                     .buffer(5, pass.constantsUbo));
    dispatchThreads(cmd, pass.apply, positions.extent.width, positions.extent.height);
}

void resetHistory(FogPass& pass) {
    pass.historyValid = false;
    pass.frameIndex = 0;
}

std::vector<float> readFogVolume(gfx::Context& ctx, const FogPass& pass, FogVolume volume) {
    switch (volume) {
    case FogVolume::Density:
        return gfx::readImageFloat(ctx, pass.densityVolume);
    case FogVolume::Lighting:
        return gfx::readImageFloat(ctx, pass.lightVolumes[pass.current]);
    case FogVolume::Integrated:
        return gfx::readImageFloat(ctx, pass.integrated);
    }
    fail("fog: unknown volume");
}

ImageF readFogSlice(gfx::Context& ctx, const FogPass& pass, FogVolume volume, uint32_t slice) {
    const gfx::Image* image = nullptr;
    switch (volume) {
    case FogVolume::Density:
        image = &pass.densityVolume;
        break;
    case FogVolume::Lighting:
        image = &pass.lightVolumes[pass.current];
        break;
    case FogVolume::Integrated:
        image = &pass.integrated;
        break;
    }
    if (!image || !image->image) fail("fog: the volume does not exist (no fog pass created)");
    const VkExtent3D e = image->extent;
    const uint32_t z = std::min(slice, e.depth - 1);
    const size_t texelBytes = gfx::formatInfo(image->format).texelBytes();
    const size_t size = size_t(e.width) * e.height * texelBytes;
    gfx::Buffer staging = gfx::createBuffer(
        ctx, {.size = size, .memory = gfx::MemoryUsage::Readback, .name = "fog slice readback"});
    std::vector<uint8_t> bytes(size);
    try {
        gfx::submitOnce(ctx, [&](VkCommandBuffer cmd) {
            // After the volume's last use (its record), and back in the layout it was in.
            const VkImageLayout layout = image->sync.layout;
            gfx::use(cmd, *image, gfx::transferRead());
            gfx::use(cmd, staging, gfx::transferWrite());
            VkBufferImageCopy region{};
            region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
            region.imageOffset = {0, 0, int32_t(z)};
            region.imageExtent = {e.width, e.height, 1};
            vkCmdCopyImageToBuffer(cmd, image->image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                                   staging.buffer, 1, &region);
            gfx::publish(cmd, *image, layout);
            gfx::use(cmd, staging, gfx::hostRead());
        });
        std::memcpy(bytes.data(), staging.data, size);
    } catch (...) {
        gfx::destroyBuffer(ctx, staging);
        throw;
    }
    gfx::destroyBuffer(ctx, staging);
    const std::vector<float> values = gfx::decodeTexels(image->format, bytes);
    const size_t channels = values.size() / (size_t(e.width) * e.height);
    ImageF out = makeImageF(e.width, e.height, vec4(0.0f, 0.0f, 0.0f, 1.0f));
    for (size_t i = 0; i < size_t(e.width) * e.height; ++i)
        for (size_t c = 0; c < channels && c < 4; ++c)
            out.rgba[i * 4 + c] = values[i * channels + c];
    return out;
}

void destroy(gfx::Context& ctx, FogPass& pass) {
    destroyVolumes(ctx, pass);
    destroy(ctx, pass.noShadow);
    gfx::destroyImage(ctx, pass.noMultiScatter);
    gfx::destroyBuffer(ctx, pass.constantsUbo);
    gfx::destroySampler(ctx, pass.linearSampler);
    for (gfx::Pipeline* p : {&pass.density, &pass.lighting, &pass.accumulate, &pass.apply})
        gfx::destroyPipeline(ctx, *p);
    for (gfx::Shader* sh : {&pass.densityCs, &pass.lightingCs, &pass.accumulateCs, &pass.applyCs})
        gfx::destroyShader(ctx, *sh);
    pass = {};
}

} // namespace meridian::render
