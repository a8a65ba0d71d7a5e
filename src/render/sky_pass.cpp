#include "render/sky_pass.h"

#include "core/colour.h"
#include "core/error.h"
#include "render/atmosphere.h"
#include "render/pass.h"
#include "shaders/shared/sky.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace meridian::render {

namespace {

constexpr VkFormat kLutFormat = VK_FORMAT_R32G32B32A32_SFLOAT;
constexpr VkPipelineStageFlags2 kCs = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;

gfx::Image createLut(gfx::Context& ctx, uint32_t w, uint32_t h, const char* name) {
    return gfx::createImage(ctx, {.format = kLutFormat,
                                  .width = w,
                                  .height = h,
                                  .usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
                                  .name = name});
}

// The angle between two unit vectors, in degrees.
double angleDeg(vec3 a, vec3 b) {
    const double c = std::clamp(double(glm::dot(glm::normalize(a), glm::normalize(b))), -1.0, 1.0);
    return std::acos(c) * 180.0 / 3.14159265358979323846;
}

} // namespace

void validate(const SkySettings& settings) {
    if (!(settings.updateAngleDeg >= 0.0f && settings.updateAngleDeg <= 90.0f))
        fail("sky: update angle {} degrees is outside 0..90", settings.updateAngleDeg);
    if (!(settings.updateAltitudeM >= 0.0f && settings.updateAltitudeM <= 1.0e5f))
        fail("sky: update altitude {} m is outside 0..100000", settings.updateAltitudeM);
}

SkyPass createSkyPass(gfx::Context& ctx, const SkySettings& settings) {
    validate(settings);
    SkyPass pass;
    pass.settings = settings;
    pass.transmittanceCs = gfx::loadShader(ctx, "sky_transmittance.comp");
    pass.multiScatterCs = gfx::loadShader(ctx, "sky_multiscatter.comp");
    pass.viewCs = gfx::loadShader(ctx, "sky_view.comp");
    pass.ambientCs = gfx::loadShader(ctx, "sky_ambient.comp");
    pass.aerialCs = gfx::loadShader(ctx, "sky_aerial.comp");
    pass.transmittance = gfx::createComputePipeline(ctx, pass.transmittanceCs);
    pass.multiScatter = gfx::createComputePipeline(ctx, pass.multiScatterCs);
    pass.view = gfx::createComputePipeline(ctx, pass.viewCs);
    pass.ambient = gfx::createComputePipeline(ctx, pass.ambientCs);
    pass.aerial = gfx::createComputePipeline(ctx, pass.aerialCs);
    const uint32_t ap = uint32_t(shared::kAerialLutSize);
    pass.aerialVolume =
        gfx::createImage(ctx, {.kind = gfx::ImageKind::Image3D,
                               .format = kLutFormat,
                               .width = ap,
                               .height = ap,
                               .depth = ap,
                               .usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
                               .name = "sky aerial perspective"});
    using shared::kSkyViewLutHeight, shared::kSkyViewLutWidth;
    pass.transmittanceLut = createLut(ctx, shared::kTransmittanceLutWidth,
                                      shared::kTransmittanceLutHeight, "sky transmittance");
    pass.multiScatterLut = createLut(ctx, shared::kMultiScatterLutSize,
                                     shared::kMultiScatterLutSize, "sky multiple scattering");
    pass.skyViewLut[0] = createLut(ctx, kSkyViewLutWidth, kSkyViewLutHeight, "sky view (sun)");
    pass.skyViewLut[1] = createLut(ctx, kSkyViewLutWidth, kSkyViewLutHeight, "sky view (night)");
    for (int i = 0; i < 2; ++i) {
        pass.constantsUbo[size_t(i)] =
            // A read-only storage buffer in the shaders, not a uniform block: lavapipe recompiles
            // a shader whose uniform block steers branches on every frame and keeps each copy
            // (docs/gfx.md), and compose reads these every frame.
            gfx::createBuffer(ctx, {.size = sizeof(shared::AtmosphereConstants),
                                    .usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                    .memory = gfx::MemoryUsage::Upload,
                                    .name = "sky constants"});
        pass.cubeSsbo[size_t(i)] =
            gfx::createBuffer(ctx, {.size = sizeof(vec4) * 6,
                                    .usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                    .memory = gfx::MemoryUsage::Readback,
                                    .name = "sky ambient cube"});
    }
    pass.linearSampler = gfx::createSampler(ctx, {.filter = VK_FILTER_LINEAR,
                                                  .mipmap = VK_SAMPLER_MIPMAP_MODE_NEAREST,
                                                  .address = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE,
                                                  .maxLod = 0.0f,
                                                  .name = "sky linear"});
    pass.timer = gfx::createGpuTimer(ctx, 8);
    // Every LUT starts as zeros, ready to be sampled, so that compose may bind them before the
    // first update (a frame without the atmosphere never updates them).
    gfx::submitOnce(ctx, [&](VkCommandBuffer cmd) {
        const std::array<const gfx::Image*, 5> luts = {&pass.transmittanceLut,
                                                       &pass.multiScatterLut, &pass.skyViewLut[0],
                                                       &pass.skyViewLut[1], &pass.aerialVolume};
        {
            gfx::Barriers b(cmd);
            for (const gfx::Image* l : luts) b.use(*l, gfx::transferWrite().discarding());
        }
        const VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        const VkClearColorValue zero{{0.0f, 0.0f, 0.0f, 0.0f}};
        for (const gfx::Image* l : luts)
            vkCmdClearColorImage(cmd, l->image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &zero, 1,
                                 &range);
        for (const gfx::Image* l : luts)
            gfx::publish(cmd, *l, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    });
    for (int i = 0; i < 2; ++i) {
        pass.constants[size_t(i)] = makeAtmosphereConstants({}, vec3(0.0f, 0.0f, 1.0f), vec3(0.0f));
        std::memcpy(pass.constantsUbo[size_t(i)].data, &pass.constants[size_t(i)],
                    sizeof(shared::AtmosphereConstants));
    }
    return pass;
}

void configure(gfx::Context&, SkyPass& pass, const SkySettings& settings) {
    validate(settings);
    pass.settings = settings;
}

void resize(gfx::Context&, SkyPass&, VkExtent2D) {}

bool needsUpdate(const SkyPass& pass, const SkyInputs& in) {
    if (!pass.valid) return true;
    const SkyInputs& o = pass.last;
    if (!(o.atmosphere == in.atmosphere)) return true;
    const double limit = pass.settings.updateAngleDeg;
    if (angleDeg(o.sunDirection, in.sunDirection) > limit) return true;
    // The night light's direction matters only while it shines (the moon is up).
    const bool nightShines =
        glm::length(o.nightIrradiance) > 0.0f || glm::length(in.nightIrradiance) > 0.0f;
    if (nightShines && angleDeg(o.nightDirection, in.nightDirection) > limit) return true;
    // The irradiances scale the cubes, which are cheap to rescale but are read back as they
    // are: any relative change above 1 % recomputes.
    auto changed = [](vec3 a, vec3 b) {
        const vec3 d = glm::abs(a - b);
        const float m = std::max({a.x, a.y, a.z, b.x, b.y, b.z});
        return std::max({d.x, d.y, d.z}) > 0.01f * m;
    };
    if (changed(o.sunIrradiance, in.sunIrradiance) ||
        changed(o.nightIrradiance, in.nightIrradiance))
        return true;
    return std::abs(o.camera.z - in.camera.z) > pass.settings.updateAltitudeM;
}

void record(VkCommandBuffer cmd, SkyPass& pass, gfx::GpuTimer* timer, bool atmosphereLuts) {
    using namespace gfx;
    if (atmosphereLuts) {
        const PassScope scope(cmd, timer, "sky transmittance");
        use(cmd, pass.transmittanceLut, storageWrite(kCs).discarding());
        bindPipeline(cmd, pass.transmittance);
        pushBindings(cmd, pass.transmittance,
                     Bindings()
                         .image(0, pass.transmittanceLut.view, VK_IMAGE_LAYOUT_GENERAL)
                         .buffer(1, pass.constantsUbo[0]));
        dispatchThreads(cmd, pass.transmittance, shared::kTransmittanceLutWidth,
                        shared::kTransmittanceLutHeight);
    }
    if (atmosphereLuts) {
        const PassScope scope(cmd, timer, "sky multiscatter");
        Barriers(cmd)
            .use(pass.transmittanceLut, sampled(kCs))
            .use(pass.multiScatterLut, storageWrite(kCs).discarding());
        bindPipeline(cmd, pass.multiScatter);
        pushBindings(cmd, pass.multiScatter,
                     Bindings()
                         .image(0, pass.multiScatterLut.view, VK_IMAGE_LAYOUT_GENERAL)
                         .sampled(1, pass.transmittanceLut.view, pass.linearSampler)
                         .buffer(2, pass.constantsUbo[0]));
        dispatchThreads(cmd, pass.multiScatter, shared::kMultiScatterLutSize,
                        shared::kMultiScatterLutSize);
    }
    {
        const PassScope scope(cmd, timer, "sky view");
        Barriers(cmd)
            .use(pass.transmittanceLut, sampled(kCs))
            .use(pass.multiScatterLut, sampled(kCs))
            .use(pass.skyViewLut[0], storageWrite(kCs).discarding())
            .use(pass.skyViewLut[1], storageWrite(kCs).discarding());
        bindPipeline(cmd, pass.view);
        for (size_t i = 0; i < 2; ++i) {
            pushBindings(cmd, pass.view,
                         Bindings()
                             .image(0, pass.skyViewLut[i].view, VK_IMAGE_LAYOUT_GENERAL)
                             .sampled(1, pass.transmittanceLut.view, pass.linearSampler)
                             .sampled(2, pass.multiScatterLut.view, pass.linearSampler)
                             .buffer(3, pass.constantsUbo[i]));
            dispatchThreads(cmd, pass.view, shared::kSkyViewLutWidth, shared::kSkyViewLutHeight);
        }
    }
    {
        const PassScope scope(cmd, timer, "sky ambient");
        Barriers(cmd)
            .use(pass.skyViewLut[0], sampled(kCs))
            .use(pass.skyViewLut[1], sampled(kCs))
            .use(pass.cubeSsbo[0], storageWrite(kCs))
            .use(pass.cubeSsbo[1], storageWrite(kCs));
        bindPipeline(cmd, pass.ambient);
        for (size_t i = 0; i < 2; ++i) {
            pushBindings(cmd, pass.ambient,
                         Bindings()
                             .sampled(0, pass.skyViewLut[i].view, pass.linearSampler)
                             .buffer(1, pass.constantsUbo[i])
                             .buffer(2, pass.cubeSsbo[i]));
            dispatchThreads(cmd, pass.ambient, 6);
        }
    }
    // The cubes are read on the host after the submission (update).
    Barriers(cmd).use(pass.cubeSsbo[0], hostRead()).use(pass.cubeSsbo[1], hostRead());
}

bool update(gfx::Context& ctx, SkyPass& pass, const SkyInputs& in, bool force) {
    if (!force && !needsUpdate(pass, in)) return false;
    // Transmittance and multiple scattering are tabulated over every altitude and sun zenith
    // (Hillaire 2020, sections 5.1 and 5.5): they depend on the atmosphere alone, so a moving
    // sun, light or camera reuses them and only the sky view and the cubes are recomputed.
    const bool atmosphereLuts = force || !pass.valid || !(pass.last.atmosphere == in.atmosphere);
    const std::array<vec3, 2> dirs = {in.sunDirection, in.nightDirection};
    const std::array<vec3, 2> irr = {in.sunIrradiance, in.nightIrradiance};
    for (size_t i = 0; i < 2; ++i) {
        shared::AtmosphereConstants& c = pass.constants[i];
        c = makeAtmosphereConstants(in.atmosphere, dirs[i], in.camera);
        c.sunIrradiance = vec4(irr[i], 0.0f);
        std::memcpy(pass.constantsUbo[i].data, &c, sizeof(c));
    }
    // Their own submission: the frame's constants need the ambient cubes read back.
    gfx::submitOnce(ctx, [&](VkCommandBuffer cmd) {
        gfx::timerReset(cmd, pass.timer);
        record(cmd, pass, &pass.timer, atmosphereLuts);
    });
    for (size_t i = 0; i < 2; ++i) {
        vec4 faces[6];
        std::memcpy(faces, pass.cubeSsbo[i].data, sizeof(faces));
        for (size_t f = 0; f < 6; ++f) pass.cubes[i][f] = vec3(faces[f]);
    }
    pass.timings = gfx::timerResults(ctx, pass.timer);
    pass.last = in;
    pass.valid = true;
    ++pass.updates;
    return true;
}

std::array<vec3, 6> ambientCube(const SkyPass& pass) {
    std::array<vec3, 6> out{};
    for (size_t f = 0; f < 6; ++f) out[f] = pass.cubes[0][f] + pass.cubes[1][f];
    return out;
}

std::array<vec3, 6> applyClouds(SkyPass& pass, const CloudState& clouds) {
    const float cover = glm::clamp(clouds.cover, 0.0f, 1.0f);
    shared::AtmosphereConstants& a = pass.constants[0];
    const std::array<vec3, 6> clear = ambientCube(pass);
    // The light that reaches the cloud layer on a horizontal surface: the sun through the
    // clear atmosphere plus the clear sky's up face; the cloud passes kCloudDiffuse of it
    // on as a uniform grey sky (docs/sky.md "Clouds").
    const vec3 sunDir = glm::normalize(pass.last.sunDirection);
    const vec3 sunGround = vec3(a.sunIrradiance) *
                           atmosphereTransmittanceTowards(a, a.camera.w, sunDir) *
                           std::max(sunDir.z, 0.0f);
    const float overcast = kCloudDiffuse * luminance(sunGround + clear[shared::kSkyCubePosZ]) /
                           float(shared::kSharedPi);
    a.cloud = vec4(cover, 0.0f, 0.0f, 0.0f);
    a.overcast = vec4(vec3(overcast), 0.0f);
    a.skyFloor = vec4(kNightSkyFloorRadiance, 0.0f);
    std::memcpy(pass.constantsUbo[0].data, &a, sizeof(a));
    // A sky of uniform radiance L over the upper hemisphere gives pi L to a surface facing
    // up, pi L / 2 to a vertical one and nothing to one facing down.
    auto uniformCube = [](vec3 L) {
        std::array<vec3, 6> c{};
        const vec3 up = float(shared::kSharedPi) * L;
        for (int f = 0; f < 4; ++f) c[size_t(f)] = 0.5f * up;
        c[shared::kSkyCubePosZ] = up;
        return c;
    };
    const std::array<vec3, 6> cloud = uniformCube(vec3(overcast));
    const std::array<vec3, 6> floor = uniformCube(kNightSkyFloorRadiance);
    std::array<vec3, 6> ambient{};
    for (size_t f = 0; f < 6; ++f)
        ambient[f] = (1.0f - cover) * clear[f] + cover * cloud[f] + floor[f];
    return ambient;
}

void setMoonDisc(SkyPass& pass, const SkyInputs& in) {
    shared::AtmosphereConstants& a = pass.constants[0];
    const float len = glm::length(in.moonDirection);
    const bool shines = len > 0.0f && glm::length(in.moonRadiance) > 0.0f;
    a.moon = vec4(shines ? in.moonDirection / len : vec3(0.0f, 0.0f, -1.0f),
                  shines ? shared::kMoonAngularRadius : 0.0f);
    a.moonRadiance = vec4(shines ? in.moonRadiance : vec3(0.0f), 0.0f);
    std::memcpy(pass.constantsUbo[0].data, &a, sizeof(a));
}

void setAerialView(SkyPass& pass, const AerialView& view) {
    shared::AtmosphereConstants& a = pass.constants[0];
    a.invViewProj = view.invViewProj;
    a.camera = vec4(view.camera, a.camera.w); // the altitude stays the LUTs'
    a.view = vec4(glm::normalize(view.forward), std::max(view.start, 0.0f));
    a.aerial = vec4(a.aerial.x, a.aerial.y, 1.0f, 0.0f);
    std::memcpy(pass.constantsUbo[0].data, &a, sizeof(a));
}

void recordAerial(VkCommandBuffer cmd, SkyPass& pass, gfx::GpuTimer* timer) {
    using namespace gfx;
    const PassScope scope(cmd, timer, "sky aerial");
    Barriers(cmd)
        .use(pass.transmittanceLut, sampled(kCs))
        .use(pass.multiScatterLut, sampled(kCs))
        .use(pass.aerialVolume, storageWrite(kCs).discarding());
    bindPipeline(cmd, pass.aerial);
    pushBindings(cmd, pass.aerial,
                 Bindings()
                     .image(0, pass.aerialVolume.view, VK_IMAGE_LAYOUT_GENERAL)
                     .sampled(1, pass.transmittanceLut.view, pass.linearSampler)
                     .sampled(2, pass.multiScatterLut.view, pass.linearSampler)
                     .buffer(3, pass.constantsUbo[0])
                     .buffer(4, pass.constantsUbo[1]));
    dispatchThreads(cmd, pass.aerial, shared::kAerialLutSize, shared::kAerialLutSize);
}

std::vector<float> readSkyLut(gfx::Context& ctx, const SkyPass& pass, SkyLut lut) {
    const gfx::Image* image = nullptr;
    switch (lut) {
    case SkyLut::Transmittance:
        image = &pass.transmittanceLut;
        break;
    case SkyLut::MultiScatter:
        image = &pass.multiScatterLut;
        break;
    case SkyLut::SkyViewSun:
        image = &pass.skyViewLut[0];
        break;
    case SkyLut::SkyViewNight:
        image = &pass.skyViewLut[1];
        break;
    case SkyLut::Aerial:
        image = &pass.aerialVolume;
        break;
    }
    if (!image || !image->image) fail("sky: no such LUT (no sky pass created)");
    return gfx::readImageFloat(ctx, *image);
}

void destroy(gfx::Context& ctx, SkyPass& pass) {
    gfx::destroyImage(ctx, pass.transmittanceLut);
    gfx::destroyImage(ctx, pass.multiScatterLut);
    for (gfx::Image& i : pass.skyViewLut) gfx::destroyImage(ctx, i);
    gfx::destroyImage(ctx, pass.aerialVolume);
    for (gfx::Buffer& b : pass.constantsUbo) gfx::destroyBuffer(ctx, b);
    for (gfx::Buffer& b : pass.cubeSsbo) gfx::destroyBuffer(ctx, b);
    gfx::destroySampler(ctx, pass.linearSampler);
    gfx::destroyGpuTimer(ctx, pass.timer);
    for (gfx::Pipeline* p :
         {&pass.transmittance, &pass.multiScatter, &pass.view, &pass.ambient, &pass.aerial})
        gfx::destroyPipeline(ctx, *p);
    for (gfx::Shader* s : {&pass.transmittanceCs, &pass.multiScatterCs, &pass.viewCs,
                           &pass.ambientCs, &pass.aerialCs})
        gfx::destroyShader(ctx, *s);
    pass = {};
}

} // namespace meridian::render
