#include "render/rain_pass.h"

#include "core/error.h"
#include "render/fog_pass.h"
#include "render/gbuffer.h"
#include "render/pass.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

namespace meridian::render {

namespace sh = meridian::shared;

namespace {

constexpr VkFormat kRainFormat = kRainLayerFormat;
constexpr float kGravity = 9.81f;        // m/s^2
constexpr float kRainMapEpsilon = 0.05f; // m: a drop on a surface is not under it
constexpr float kSplashLift = 0.01f;     // m: droplets start just above the hit point

bool finiteIn(float v, float lo, float hi) {
    return std::isfinite(v) && v >= lo && v <= hi;
}

struct SidePush {
    uint32_t srcSide;
    uint32_t dstSide;
};
struct DstPush {
    uint32_t dstSide;
};

VkDeviceSize counterOffset(int word) {
    return VkDeviceSize(word) * sizeof(uint32_t);
}

} // namespace

const char* rainRenderPathName(RainRenderPath path) {
    return path == RainRenderPath::GeometryShader ? "gs" : "instanced";
}

RainRenderPath parseRainRenderPath(const std::string& text) {
    if (text == "gs" || text == "geometry") return RainRenderPath::GeometryShader;
    if (text == "instanced" || text == "instancing") return RainRenderPath::Instanced;
    fail("rain: render path '{}' is not 'gs' or 'instanced'", text);
}

void validate(const RainSettings& s) {
    if (s.capacity < 9 || s.capacity > (1u << 27))
        fail("rain: capacity {} is outside 9..{}", s.capacity, 1u << 27);
    if (!finiteIn(s.clusterSize, 1.0f, 1000.0f))
        fail("rain: cluster size {} m is outside 1..1000", s.clusterSize);
    if (!finiteIn(s.above, 0.1f, 1000.0f)) fail("rain: above {} m is outside 0.1..1000", s.above);
    if (!finiteIn(s.below, 0.1f, 1000.0f)) fail("rain: below {} m is outside 0.1..1000", s.below);
    if (!finiteIn(s.density, 0.0f, 1e4f))
        fail("rain: density {} /m^3 is outside 0..1e4", s.density);
    if (!finiteIn(s.minRadius, 0.05e-3f, 5e-3f) || !finiteIn(s.maxRadius, s.minRadius, 5e-3f))
        fail("rain: drop radii {}..{} m are outside 0.05..5 mm (min <= max)", s.minRadius,
             s.maxRadius);
    if (!finiteIn(s.splashUpSpeed, 0.0f, 20.0f) || !finiteIn(s.splashOutSpeed, 0.0f, 20.0f))
        fail("rain: splash speeds {}, {} m/s are outside 0..20", s.splashUpSpeed, s.splashOutSpeed);
    if (!finiteIn(s.splashLife, 1e-3f, 10.0f))
        fail("rain: splash life {} s is outside 0.001..10", s.splashLife);
    if (!finiteIn(s.splashMassFraction, 1e-3f, 1.0f))
        fail("rain: splash mass fraction {} is outside 0.001..1", s.splashMassFraction);
    if (!finiteIn(s.collisionThickness, 0.0f, 100.0f))
        fail("rain: collision thickness {} m is outside 0..100", s.collisionThickness);
    if (!finiteIn(s.dropWidth, 1e-4f, 1.0f) || !finiteIn(s.splashWidth, 1e-4f, 1.0f))
        fail("rain: widths {}, {} m are outside 0.0001..1", s.dropWidth, s.splashWidth);
    if (!finiteIn(s.exposure, 0.0f, 1.0f)) fail("rain: exposure {} s is outside 0..1", s.exposure);
    if (!finiteIn(s.minLength, 0.0f, 10.0f))
        fail("rain: min length {} m is outside 0..10", s.minLength);
    if (!finiteIn(s.opacity, 0.0f, 1.0f)) fail("rain: opacity {} is outside 0..1", s.opacity);
    if (!finiteIn(s.skyWeight, 0.0f, 100.0f) || !finiteIn(s.lightWeight, 0.0f, 100.0f))
        fail("rain: weights {}, {} are outside 0..100", s.skyWeight, s.lightWeight);
    if (!(s.timeStep > 0.0f && s.timeStep <= 0.1f))
        fail("rain: time step {} s is outside (0, 0.1]", s.timeStep);
    if (s.randomCount < 256 || s.randomCount > (1u << 22) ||
        (s.randomCount & (s.randomCount - 1)) != 0)
        fail("rain: random count {} is not a power of two in 256..{}", s.randomCount, 1u << 22);
}

RainRenderPath defaultRainRenderPath(const gfx::Context& ctx) {
    return ctx.features.geometryShader ? RainRenderPath::GeometryShader : RainRenderPath::Instanced;
}

namespace {

void uploadRainMap(gfx::Context& ctx, RainSimulatePass& pass, const HeightField* occlusion) {
    gfx::destroyBuffer(ctx, pass.rainMap);
    pass.occlusion = occlusion ? *occlusion : HeightField{};
    std::vector<float> heights = pass.occlusion.heights;
    if (heights.empty()) heights.push_back(0.0f); // bound, never read (size 0)
    pass.rainMap = gfx::createBufferWithData(ctx,
                                             {.size = heights.size() * sizeof(float),
                                              .usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                              .name = "rain map"},
                                             heights.data());
}

} // namespace

RainSimulatePass createRainSimulatePass(gfx::Context& ctx, const RainSettings& settings,
                                        const HeightField* occlusion) {
    validate(settings);
    RainSimulatePass p;
    p.settings = settings;
    p.segment = settings.capacity / 9;

    p.spawnCs = gfx::loadShader(ctx, "rain_spawn.comp");
    p.updateCs = gfx::loadShader(ctx, "rain_update.comp");
    p.finalizeCs = gfx::loadShader(ctx, "rain_finalize.comp");
    p.spawn = gfx::createComputePipeline(ctx, p.spawnCs);
    p.update = gfx::createComputePipeline(ctx, p.updateCs);
    p.finalize = gfx::createComputePipeline(ctx, p.finalizeCs);

    const VkDeviceSize dropBytes = VkDeviceSize(p.segment) * 9 * sizeof(sh::RainDrop);
    for (int i = 0; i < 2; ++i)
        p.drops[size_t(i)] =
            gfx::createBuffer(ctx, {.size = dropBytes,
                                    .usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                    .name = i == 0 ? "rain drops A" : "rain drops B"});
    const VkDeviceSize counterBytes = VkDeviceSize(sh::kRainCounterWords) * sizeof(uint32_t);
    std::vector<uint32_t> zeros(size_t(sh::kRainCounterWords), 0u);
    zeros[size_t(sh::kRainDispatchBase) + 1] = 9; // an empty dispatch (0 x 9 x 1) to start
    zeros[size_t(sh::kRainDispatchBase) + 2] = 1;
    p.counters = gfx::createBufferWithData(
        ctx,
        {.size = counterBytes,
         .usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT,
         .name = "rain counters"},
        zeros.data());
    p.statsReadback = gfx::createBuffer(
        ctx, {.size = counterBytes, .memory = gfx::MemoryUsage::Readback, .name = "rain stats"});
    std::memset(p.statsReadback.data, 0, counterBytes);

    // The random buffer: mt19937's output is fixed by the standard for a seed, so the same seed
    // gives the same buffer everywhere. 24 bits per value: exact floats in [0, 1).
    std::mt19937 rng(settings.seed);
    std::vector<vec4> randoms(settings.randomCount);
    for (vec4& r : randoms)
        for (int k = 0; k < 4; ++k) r[k] = float(rng() >> 8) / 16777216.0f;
    p.randoms = gfx::createBufferWithData(ctx,
                                          {.size = randoms.size() * sizeof(vec4),
                                           .usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                           .name = "rain randoms"},
                                          randoms.data());
    uploadRainMap(ctx, p, occlusion);
    // Storage too: the compute shaders read it as a read-only storage buffer (docs/gfx.md).
    p.constantsUbo = gfx::createBuffer(
        ctx, {.size = sizeof(sh::RainConstants),
              .usage = VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
              .memory = gfx::MemoryUsage::Upload,
              .name = "rain constants"});
    p.pointSampler = gfx::createSampler(ctx, {.filter = VK_FILTER_NEAREST,
                                              .mipmap = VK_SAMPLER_MIPMAP_MODE_NEAREST,
                                              .name = "rain point"});
    return p;
}

RainDrawPass createRainDrawPass(gfx::Context& ctx, const RainSettings& settings,
                                std::optional<RainRenderPath> path) {
    validate(settings);
    RainDrawPass p;
    p.enabled = settings.enabled;
    p.path = path.value_or(settings.path.value_or(defaultRainRenderPath(ctx)));
    if (p.path == RainRenderPath::GeometryShader && !ctx.features.geometryShader)
        p.path = RainRenderPath::Instanced; // the device has none: fall back
    // Only the pipeline of this path: the pass never draws with the other.
    p.fs = gfx::loadShader(ctx, "rain_streak.frag");
    gfx::GraphicsDesc g{.colorFormats = {kRainFormat},
                        .depthFormat = kDepthFormat,
                        .topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_STRIP,
                        .depthTest = true,
                        .depthWrite = false,
                        .depthCompare = VK_COMPARE_OP_LESS_OR_EQUAL,
                        .blend = {gfx::blendAlpha()}};
    if (p.path == RainRenderPath::Instanced) {
        p.vs = gfx::loadShader(ctx, "rain_streak_instanced.vert");
        g.shaders = {&p.vs, &p.fs};
        g.name = "rain streaks (instanced)";
    } else {
        p.vs = gfx::loadShader(ctx, "rain_streak_points.vert");
        p.gs = gfx::loadShader(ctx, "rain_streak.geom");
        g.shaders = {&p.vs, &p.gs, &p.fs};
        g.topology = VK_PRIMITIVE_TOPOLOGY_POINT_LIST;
        g.name = "rain streaks (geometry shader)";
    }
    p.pipeline = gfx::createGraphicsPipeline(ctx, g);
    p.noFog = gfx::createImage(ctx, {.kind = gfx::ImageKind::Image3D,
                                     .format = VK_FORMAT_R16G16B16A16_SFLOAT,
                                     .name = "rain no fog"});
    const float none[4] = {0.0f, 0.0f, 0.0f, 1.0f};
    const std::vector<uint8_t> texel = gfx::encodeTexels(VK_FORMAT_R16G16B16A16_SFLOAT, none);
    gfx::uploadImage(ctx, p.noFog, texel.data(), texel.size());
    p.linearSampler = gfx::createSampler(ctx, {.filter = VK_FILTER_LINEAR, .name = "rain linear"});
    // Without shadow maps the streak shaders still need a shadow map bound (they skip the
    // lookup, RainConstants::shadow.z = 0).
    p.noShadow = createUnshadowedMap(ctx, "rain no shadow");
    return p;
}

void configure(gfx::Context&, RainSimulatePass& pass, const RainSettings& settings) {
    pass.settings.enabled = settings.enabled;
}

void configure(gfx::Context&, RainDrawPass& pass, const RainSettings& settings) {
    pass.enabled = settings.enabled;
}

void setRainMap(gfx::Context& ctx, RainSimulatePass& pass, const HeightField& occlusion) {
    // No wait: the caller's last frame has finished (the frame waits once, before it changes
    // any pass).
    uploadRainMap(ctx, pass, &occlusion);
}

void resize(gfx::Context&, RainSimulatePass& pass, VkExtent2D extent) {
    pass.drawExtent = extent;
}

void resize(gfx::Context& ctx, RainDrawPass& pass, VkExtent2D extent) {
    if (pass.extent.width == extent.width && pass.extent.height == extent.height &&
        pass.target.image)
        return;
    // No wait: like every pass's resize, called once the previous frame has finished.
    gfx::destroyImage(ctx, pass.target);
    pass.target = gfx::createImage(
        ctx, {.format = kRainFormat,
              .width = extent.width,
              .height = extent.height,
              .usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
              .name = "rain layer"});
    pass.extent = extent;
}

void reset(RainSimulatePass& pass) {
    pass.clearCounters = true;
    pass.warm = false;
    pass.spawnCarry = 0.0;
}

RainSpawnPlan planRainSpawn(const RainSimulatePass& pass, const RainInputs& in) {
    const RainSettings& s = pass.settings;
    RainSpawnPlan plan;
    const float top = in.camera.position.z + s.above;
    const float bottom = in.camera.position.z - s.below;
    const float intensity = std::clamp(in.intensity, 0.0f, 1.0f);
    const float area = s.clusterSize * s.clusterSize;
    if (!s.enabled || intensity <= 0.0f || s.density <= 0.0f) {
        plan.slabLow = plan.slabHigh = top;
        return plan;
    }
    double count = 0.0;
    if (!pass.warm) {
        // The first frame fills the whole height at the steady-state density (rain that has been
        // falling for a while), later frames feed the top: flux = density * area * speed.
        count = double(s.density) * intensity * area * (top - bottom);
        plan.slabLow = bottom;
        plan.slabHigh = top;
    } else {
        const float meanRadius = 0.5f * (s.minRadius + s.maxRadius);
        const float speed = sh::rainTerminalSpeed(sh::rainMassOfRadius(meanRadius), kGravity);
        count = double(s.density) * intensity * area * speed * s.timeStep + pass.spawnCarry;
        plan.slabLow = top - speed * s.timeStep;
        plan.slabHigh = top;
    }
    const double whole = std::min(std::floor(count), double(pass.segment));
    plan.perCluster = uint32_t(whole);
    plan.carry = pass.warm && whole < double(pass.segment) ? count - whole : 0.0;
    return plan;
}

std::array<bool, 9> rainVisibleClusters(const sh::RainConstants& c) {
    // Frustum planes of the Vulkan clip volume (-w <= x, y <= w, 0 <= z <= w) from the rows of
    // viewProj (Gribb & Hartmann, "Fast Extraction of Viewing Frustum Planes from the
    // World-View-Projection Matrix", 2001): a box is outside when it is behind one plane.
    const mat4& m = c.viewProj;
    auto row = [&](int i) { return vec4(m[0][i], m[1][i], m[2][i], m[3][i]); };
    const vec4 planes[6] = {row(3) + row(0), row(3) - row(0), row(3) + row(1),
                            row(3) - row(1), row(2),          row(3) - row(2)};
    // Streaks reach a little past the drops: the longest one, plus the widest quad.
    const float margin = 0.5f;
    std::array<bool, 9> visible{};
    for (int k = 0; k < 9; ++k) {
        const vec2 lo2 = sh::rainClusterCorner(k, vec2(c.window), c.window.z);
        const vec3 lo(lo2.x - margin, lo2.y - margin, c.heights.x - margin);
        const vec3 hi(lo2.x + c.window.z + margin, lo2.y + c.window.z + margin,
                      std::max(c.heights.y, c.camera.z) + margin);
        bool inside = true;
        for (const vec4& p : planes) {
            const vec3 v(p.x >= 0.0f ? hi.x : lo.x, p.y >= 0.0f ? hi.y : lo.y,
                         p.z >= 0.0f ? hi.z : lo.z);
            if (glm::dot(vec3(p), v) + p.w < 0.0f) {
                inside = false;
                break;
            }
        }
        visible[size_t(k)] = inside;
    }
    return visible;
}

namespace {

// This step's constants (shaders/shared/rain.h RainConstants): the camera and its window of 9
// clusters, the slab `plan` spawns into, the rain map, the drops' and streaks' looks, the fog and
// the main light's shadow cascades.
sh::RainConstants makeRainConstants(const RainSimulatePass& pass, const RainInputs& in,
                                    const RainSpawnPlan& plan, const gfx::Image& positions) {
    const RainSettings& s = pass.settings;
    const float top = in.camera.position.z + s.above;
    const float bottom = in.camera.position.z - s.below;
    sh::RainConstants c{};
    c.viewProj = in.camera.projection(in.aspect) * in.camera.view();
    c.camera = vec4(in.camera.position, s.timeStep);
    c.forward = vec4(in.camera.forward(), s.collisionThickness);
    c.wind = vec4(in.wind, kGravity);
    const vec2 origin = sh::rainWindowOrigin(in.camera.position, s.clusterSize);
    c.window = vec4(origin, s.clusterSize, s.splashLife);
    c.heights = vec4(bottom, top, plan.slabLow, plan.slabHigh);
    c.counts = glm::ivec4(int(pass.segment), int(plan.perCluster), int(uint32_t(pass.spawnKey)),
                          int(sh::rainHash(s.seed * 0x9e3779b9u + 0x632be5abu)));
    const HeightField& map = pass.occlusion;
    c.rainMap = vec4(map.origin, map.texelSize, kRainMapEpsilon);
    c.rainMapSize =
        glm::ivec4(int(map.width), int(map.height), int(s.randomCount - 1), int(pass.frameIndex));
    c.splash = vec4(s.splashUpSpeed, s.splashOutSpeed, s.splashMassFraction, kSplashLift);
    c.drops = vec4(s.minRadius, s.maxRadius, 0.0f, 0.0f);
    const VkExtent2D draw = pass.drawExtent.width ? pass.drawExtent : VkExtent2D{1, 1};
    c.extent = vec4(float(positions.extent.width), float(positions.extent.height),
                    float(draw.width), float(draw.height));
    c.streak = vec4(s.dropWidth, s.splashWidth, s.exposure, s.minLength);
    c.lightDirection = vec4(glm::normalize(in.lightDirection), 0.0f);
    c.lightIrradiance = vec4(in.lightIrradiance, 0.0f);
    for (int i = 0; i < 6; ++i) c.sky[i] = vec4(in.sky[size_t(i)], 0.0f);
    if (in.fog) {
        const sh::FogConstants& f = in.fog->constants;
        c.fog =
            vec4(f.camera.w, f.forward.w, float(f.grid.z), in.fog->settings.enabled ? 1.0f : 0.0f);
    }
    const float pixelAngle =
        2.0f * std::tan(glm::radians(in.camera.fovYDegrees) * 0.5f) / float(draw.height);
    c.look = vec4(s.opacity, s.skyWeight, s.lightWeight, pixelAngle);
    // The main light's shadow, looked up as the fog's lighting pass does (no extra depth bias:
    // the shadow pass's rasterization bias already keeps lit surfaces out of their own shadow).
    const bool shadows = in.shadows && in.cascades;
    for (int i = 0; i < 4; ++i)
        c.cascade[i] = shadows ? (*in.cascades)[size_t(i)].worldToShadow : mat4(1.0f);
    c.shadow = vec4(shadows ? float(in.shadows->size) : 1.0f, 0.0f, shadows ? 1.0f : 0.0f, 0.0f);
    return c;
}

// The simulation's commands: clears the destination side's counters (all of them after a
// reset), then 1. update, 2. spawn, 3. finalize, and the statistics copy.
void recordSimulation(VkCommandBuffer cmd, RainSimulatePass& pass, const RainSpawnPlan& plan,
                      const gfx::Image& positions) {
    using namespace gfx;
    const uint32_t src = pass.current, dst = 1u - pass.current;
    // The counters are cleared after the previous step's readers (indirect draws and dispatches,
    // the streak shaders, the statistics copy): their record says which.
    use(cmd, pass.counters, transferWrite());
    if (pass.clearCounters) {
        // A reset: no drops on either side, an empty update dispatch.
        vkCmdFillBuffer(cmd, pass.counters.buffer, 0, counterOffset(sh::kRainDispatchBase), 0);
        pass.clearCounters = false;
    } else {
        vkCmdFillBuffer(cmd, pass.counters.buffer, counterOffset(sh::kRainLiveBase + int(dst) * 16),
                        16 * sizeof(uint32_t), 0);
        vkCmdFillBuffer(cmd, pass.counters.buffer, counterOffset(sh::kRainStatsBase),
                        16 * sizeof(uint32_t), 0);
    }
    // The update reads the source drops and the G-buffer's positions (this frame's), appends to
    // the destination drops (after last frame's streak reads of them) and counts in the counters,
    // which also hold its indirect dispatch arguments.
    const VkPipelineStageFlags2 cs = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
    Barriers(cmd)
        .use(pass.counters, storageReadWrite(cs) | indirectRead())
        .use(pass.drops[src], storageRead(cs))
        .use(pass.drops[dst], storageWrite(cs))
        .use(positions, sampled(cs));

    // 1. update: the source side's drops, indirect over its largest cluster.
    bindPipeline(cmd, pass.update);
    pushBindings(cmd, pass.update,
                 Bindings()
                     .buffer(0, pass.constantsUbo)
                     .buffer(1, pass.drops[src])
                     .buffer(2, pass.drops[dst])
                     .buffer(3, pass.counters)
                     .buffer(4, pass.rainMap)
                     .sampled(5, positions.view, pass.pointSampler));
    pushConstants(cmd, pass.update, SidePush{src, dst});
    vkCmdDispatchIndirect(cmd, pass.counters.buffer, counterOffset(sh::kRainDispatchBase));

    // 2. spawn on top of the 9 clusters.
    if (plan.perCluster > 0) {
        Barriers(cmd)
            .use(pass.counters, storageReadWrite(cs))
            .use(pass.drops[dst], storageWrite(cs));
        bindPipeline(cmd, pass.spawn);
        pushBindings(cmd, pass.spawn,
                     Bindings()
                         .buffer(0, pass.constantsUbo)
                         .buffer(1, pass.randoms)
                         .buffer(2, pass.drops[dst])
                         .buffer(3, pass.counters)
                         .buffer(4, pass.rainMap));
        pushConstants(cmd, pass.spawn, DstPush{dst});
        dispatchThreads(cmd, pass.spawn, plan.perCluster, 9);
    }

    // 3. finalize: clamp, indirect arguments.
    use(cmd, pass.counters, storageReadWrite(cs));
    bindPipeline(cmd, pass.finalize);
    pushBindings(cmd, pass.finalize,
                 Bindings().buffer(0, pass.constantsUbo).buffer(1, pass.counters));
    pushConstants(cmd, pass.finalize, DstPush{dst});
    vkCmdDispatch(cmd, 1, 1, 1);
    // Statistics only: a copy into mapped memory, read by rainStats() after the frame.
    Barriers(cmd).use(pass.counters, transferRead()).use(pass.statsReadback, transferWrite());
    const VkBufferCopy copy{0, 0, pass.counters.size};
    vkCmdCopyBuffer(cmd, pass.counters.buffer, pass.statsReadback.buffer, 1, &copy);
    use(cmd, pass.statsReadback, hostRead());
}

} // namespace

void record(VkCommandBuffer cmd, RainSimulatePass& pass, const RainInputs& in,
            const gfx::Image& positions, gfx::GpuTimer* timer) {
    const RainSpawnPlan plan = planRainSpawn(pass, in);
    pass.constants = makeRainConstants(pass, in, plan, positions);
    std::memcpy(pass.constantsUbo.data, &pass.constants, sizeof(pass.constants));
    const bool shadows = in.shadows && in.cascades;
    pass.fog = in.fog;
    pass.shadows = shadows ? in.shadows : nullptr;
    pass.visible = rainVisibleClusters(pass.constants);
    {
        const PassScope scope(cmd, timer, "rain simulate");
        recordSimulation(cmd, pass, plan, positions);
    }
    const uint32_t dst = 1u - pass.current;
    pass.current = dst;
    pass.spawnKey += uint64_t(plan.perCluster) * 9;
    pass.spawnCarry = plan.carry;
    if (plan.perCluster > 0) pass.warm = true;
    ++pass.frameIndex;
}

void record(VkCommandBuffer cmd, RainDrawPass& pass, const RainSimulatePass& sim,
            const gfx::Image& depth, gfx::GpuTimer* timer) {
    using namespace gfx;
    if (!pass.target.image) fail("rain: the draw pass is recorded before resize()");
    if (depth.extent.width != pass.extent.width || depth.extent.height != pass.extent.height)
        fail("rain: depth buffer {}x{} does not match the rain layer {}x{}", depth.extent.width,
             depth.extent.height, pass.extent.width, pass.extent.height);
    const PassScope scope(cmd, timer, "rain draw");
    const bool draw = pass.enabled && sim.settings.enabled;
    {
        // The layer is cleared and blended into; the G-buffer's depth is loaded and tested
        // (stored back unchanged: a store is a write). The drops are read and lit in the vertex
        // (instanced) or geometry stage, through the shadow maps; the fragments are fogged.
        const VkPipelineStageFlags2 preRaster = VK_PIPELINE_STAGE_2_PRE_RASTERIZATION_SHADERS_BIT;
        Barriers before(cmd);
        before.use(pass.target, colorAttachment(true).discarding()).use(depth, depthAttachment());
        if (draw) {
            before.use(sim.counters, indirectRead())
                .use(sim.drops[sim.current], storageRead(preRaster));
            if (sim.shadows) before.use(sim.shadows->maps, sampled(preRaster));
            if (sim.fog)
                before.use(sim.fog->integrated, sampled(VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT));
        }
    }
    beginRendering(cmd, pass.extent, {ColorTarget{.view = pass.target.view}},
                   DepthTarget{.view = depth.view,
                               .load = VK_ATTACHMENT_LOAD_OP_LOAD,
                               .store = VK_ATTACHMENT_STORE_OP_STORE});
    if (draw) {
        const bool gs = pass.path == RainRenderPath::GeometryShader;
        bindPipeline(cmd, pass.pipeline);
        const VkImageView fogView = sim.fog ? sim.fog->integrated.view : pass.noFog.view;
        const VkImageView shadowView =
            sim.shadows ? sim.shadows->maps.view : pass.noShadow.image.view;
        const VkSampler shadowSampler =
            sim.shadows ? sim.shadows->compareSampler : pass.noShadow.compareSampler;
        pushBindings(cmd, pass.pipeline,
                     Bindings()
                         .buffer(0, sim.constantsUbo)
                         .buffer(1, sim.drops[sim.current])
                         .sampled(2, fogView, pass.linearSampler)
                         .sampled(3, shadowView, shadowSampler));
        const int base = gs ? sh::kRainDrawPointBase : sh::kRainDrawInstBase;
        for (int k = 0; k < 9; ++k)
            if (sim.visible[size_t(k)])
                vkCmdDrawIndirect(cmd, sim.counters.buffer, counterOffset(base + 4 * k), 1,
                                  sizeof(VkDrawIndirectCommand));
    }
    endRendering(cmd);
}

RainStats rainStats(const RainSimulatePass& pass) {
    RainStats s;
    s.capacity = pass.segment * 9;
    const auto* w = static_cast<const uint32_t*>(pass.statsReadback.data);
    if (!w) return s;
    for (int k = 0; k < 9; ++k) {
        const uint32_t n =
            std::min(w[sh::kRainLiveBase + int(pass.current) * 16 + k], pass.segment);
        s.perCluster[size_t(k)] = n;
        s.simulated += n;
        if (pass.visible[size_t(k)]) {
            s.drawn += n;
            ++s.clustersDrawn;
        }
    }
    const uint32_t* st = w + sh::kRainStatsBase;
    s.spawned = st[sh::kRainStatSpawned];
    s.masked = st[sh::kRainStatMasked];
    s.collided = st[sh::kRainStatCollided];
    s.splashes = st[sh::kRainStatSplashes];
    s.covered = st[sh::kRainStatCovered];
    s.overflow = st[sh::kRainStatOverflow];
    return s;
}

std::vector<sh::RainDrop> readRainDrops(gfx::Context& ctx, const RainSimulatePass& pass) {
    const std::vector<uint32_t> words = gfx::readBufferAs<uint32_t>(ctx, pass.counters);
    const std::vector<uint8_t> bytes = gfx::readBuffer(ctx, pass.drops[pass.current]);
    std::vector<sh::RainDrop> out;
    for (int k = 0; k < 9; ++k) {
        const uint32_t n =
            std::min(words[size_t(sh::kRainLiveBase + int(pass.current) * 16 + k)], pass.segment);
        for (uint32_t i = 0; i < n; ++i) {
            sh::RainDrop d;
            std::memcpy(&d, bytes.data() + (size_t(k) * pass.segment + i) * sizeof(d), sizeof(d));
            out.push_back(d);
        }
    }
    return out;
}

void destroy(gfx::Context& ctx, RainSimulatePass& pass) {
    for (gfx::Buffer& b : pass.drops) gfx::destroyBuffer(ctx, b);
    gfx::destroyBuffer(ctx, pass.counters);
    gfx::destroyBuffer(ctx, pass.randoms);
    gfx::destroyBuffer(ctx, pass.rainMap);
    gfx::destroyBuffer(ctx, pass.constantsUbo);
    gfx::destroyBuffer(ctx, pass.statsReadback);
    gfx::destroySampler(ctx, pass.pointSampler);
    for (gfx::Pipeline* p : {&pass.spawn, &pass.update, &pass.finalize})
        gfx::destroyPipeline(ctx, *p);
    for (gfx::Shader* s : {&pass.spawnCs, &pass.updateCs, &pass.finalizeCs})
        gfx::destroyShader(ctx, *s);
    pass = {};
}

void destroy(gfx::Context& ctx, RainDrawPass& pass) {
    gfx::destroyImage(ctx, pass.target);
    gfx::destroyImage(ctx, pass.noFog);
    destroy(ctx, pass.noShadow);
    gfx::destroySampler(ctx, pass.linearSampler);
    gfx::destroyPipeline(ctx, pass.pipeline);
    for (gfx::Shader* s : {&pass.vs, &pass.gs, &pass.fs}) gfx::destroyShader(ctx, *s);
    pass = {};
}

} // namespace meridian::render
