// The baker's GPU path (docs/baker.md, "GPU bake"). Per batch of whole sectors the CPU has
// captured the cube G-buffers (Embree) and built the shadow maps; here they are uploaded in
// sub-batches of probes within the device-memory budget, relit time by time with that time's
// maps, and projected; the sums come back for the CPU's time-independent terms.
#include "tools/bake_gpu.h"

#include "core/error.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <initializer_list>

namespace meridian::tools {

using bake::detail::CaptureBatch;
using bake::detail::ShadingJob;
using bake::detail::ShadowMap;

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

constexpr VkPipelineStageFlags2 kCompute = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
constexpr size_t kSum = shared::kBakeSumStride;

// Device bytes per hit: six vec4 arrays, three uint arrays, and its shading at every time (hit and
// continuation point); per probe: its hit range and its sums.
// Both bake shaders read storage buffers bound at 0..R-1 and write those bound after them: the
// barriers, the bindings in that order and the dispatch.
void recordStorageDispatch(VkCommandBuffer cmd, const gfx::Pipeline& pipeline,
                           std::initializer_list<const gfx::Buffer*> reads,
                           std::initializer_list<const gfx::Buffer*> writes, uint32_t x,
                           uint32_t y = 1) {
    gfx::Bindings bindings;
    uint32_t binding = 0;
    for (const gfx::Buffer* b : reads) {
        gfx::use(cmd, *b, gfx::storageRead(kCompute));
        bindings.buffer(binding++, *b);
    }
    for (const gfx::Buffer* b : writes) {
        gfx::use(cmd, *b, gfx::storageWrite(kCompute));
        bindings.buffer(binding++, *b);
    }
    gfx::bindPipeline(cmd, pipeline);
    gfx::pushBindings(cmd, pipeline, bindings);
    gfx::dispatchThreads(cmd, pipeline, x, y);
}

size_t bytesPerHit(size_t times) {
    return 6 * sizeof(vec4) + 3 * sizeof(uint32_t) + 2 * times * sizeof(float);
}
size_t bytesPerProbe(size_t times) {
    return 2 * sizeof(uint32_t) + times * kSum * sizeof(float);
}

// Bytes held for the whole batch: the cube's tables, the lights and one parameter block.
size_t fixedBytes(const ShadingJob& job) {
    return job.cube->texelCount() * (sizeof(vec4) + sizeof(float) + sizeof(vec4)) +
           job.lights->size() * sizeof(vec4) + sizeof(shared::BakeGpuParams);
}

// The most bytes one time's map of a sector takes (over the times).
size_t sectorMapBytes(const ShadingJob& job, uint32_t sector) {
    size_t most = 0;
    for (const ShadowMap& m : (*job.maps)[sector])
        most = std::max(most, m.depth.size() * sizeof(float) + sizeof(shared::BakeShadowFrame));
    return most;
}

// A storage buffer holding `bytes` of `data` (at least 16 bytes: Vulkan has no empty buffer).
gfx::Buffer storageWith(gfx::Context& ctx, const void* data, size_t bytes, const char* name) {
    const size_t size = std::max<size_t>(bytes, 16);
    std::vector<uint8_t> padded;
    if (size != bytes || !data) {
        padded.assign(size, 0);
        if (data && bytes) std::memcpy(padded.data(), data, bytes);
        data = padded.data();
    }
    return gfx::createBufferWithData(
        ctx, {size, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gfx::MemoryUsage::GpuOnly, name}, data);
}
template <typename T>
gfx::Buffer storageOf(gfx::Context& ctx, const std::vector<T>& v, const char* name) {
    return storageWith(ctx, v.data(), v.size() * sizeof(T), name);
}
gfx::Buffer storageEmpty(gfx::Context& ctx, size_t bytes, const char* name) {
    return gfx::createBuffer(ctx, {std::max<size_t>(bytes, 16), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                   gfx::MemoryUsage::GpuOnly, name});
}

// One sub-batch's hits, compact (probe after probe, each in cube texel order), as uploaded.
struct HitArrays {
    std::vector<vec4> position, normal, nextPosition, nextNormal, albedo, nextAlbedo;
    std::vector<uint32_t> sector, nextKind, texel;
    std::vector<uvec2> probeHits; // per probe: first hit, count
    size_t count() const { return texel.size(); }
};

HitArrays gatherHits(const ShadingJob& job, size_t first, size_t end) {
    const CaptureBatch& b = *job.batch;
    const uint32_t firstSector = (*job.probeSector)[first];
    HitArrays h;
    size_t total = 0;
    for (size_t p = first; p < end; ++p) total += b.hitCount[p];
    for (auto* v :
         {&h.position, &h.normal, &h.nextPosition, &h.nextNormal, &h.albedo, &h.nextAlbedo})
        v->reserve(total);
    for (auto* v : {&h.sector, &h.nextKind, &h.texel}) v->reserve(total);
    for (size_t p = first; p < end; ++p) {
        const size_t base = p * b.texelsPerProbe;
        h.probeHits.push_back(uvec2(uint32_t(h.count()), b.hitCount[p]));
        for (size_t k = base; k < base + b.hitCount[p]; ++k) {
            const bool next = b.next[k] == bake::detail::kNextHit;
            h.position.push_back(vec4(b.position[k], 0.0f));
            h.normal.push_back(vec4(b.normal[k], 0.0f));
            h.albedo.push_back(vec4(b.albedo[k], 0.0f));
            h.nextPosition.push_back(next ? vec4(b.nextPosition[k], 0.0f) : vec4(0.0f));
            h.nextNormal.push_back(next ? vec4(b.nextNormal[k], 0.0f) : vec4(0.0f));
            h.nextAlbedo.push_back(next ? vec4(b.nextAlbedo[k], 0.0f) : vec4(0.0f));
            h.sector.push_back((*job.probeSector)[p] - firstSector);
            h.nextKind.push_back(next ? 1u : 0u);
            h.texel.push_back(b.texel[k]);
        }
    }
    return h;
}

// The maps of time t of the sectors [first, last], as frames and one depth array.
void gatherMaps(const ShadingJob& job, size_t t, uint32_t first, uint32_t last,
                std::vector<shared::BakeShadowFrame>& frames, std::vector<float>& depths) {
    frames.clear();
    depths.clear();
    for (uint32_t sector = first; sector <= last; ++sector) {
        const ShadowMap& m = (*job.maps)[sector][t];
        shared::BakeShadowFrame f = bake::detail::shadowFrame(m);
        f.offset = uint32_t(depths.size());
        frames.push_back(f);
        depths.insert(depths.end(), m.depth.begin(), m.depth.end());
    }
}

shared::BakeGpuParams paramsOf(const ShadingJob& job, const HitArrays& h, uint32_t time) {
    shared::BakeGpuParams p{};
    p.hits = uint32_t(h.count());
    p.probes = uint32_t(h.probeHits.size());
    p.times = uint32_t(job.lights->size());
    p.lightNext = job.bounces >= 2 ? 1u : 0u;
    p.ambient = job.settings->ambient;
    p.invPi = 1.0f / kPi; // as relight.cpp's gatherProbeTerms rounds it
    p.firstTime = time;
    return p;
}

// The device copies of one sub-batch's hits.
struct HitBuffers {
    gfx::Buffer position, normal, nextPosition, nextNormal, albedo, nextAlbedo, sector, nextKind,
        texel, probeHits, shade, shadeNext;
    std::vector<gfx::Buffer*> all() {
        return {&position, &normal,   &nextPosition, &nextNormal, &albedo, &nextAlbedo,
                &sector,   &nextKind, &texel,        &probeHits,  &shade,  &shadeNext};
    }
};

HitBuffers uploadHits(gfx::Context& ctx, const HitArrays& h, size_t times) {
    HitBuffers b;
    b.position = storageOf(ctx, h.position, "bake hit positions");
    b.normal = storageOf(ctx, h.normal, "bake hit normals");
    b.nextPosition = storageOf(ctx, h.nextPosition, "bake continuation positions");
    b.nextNormal = storageOf(ctx, h.nextNormal, "bake continuation normals");
    b.albedo = storageOf(ctx, h.albedo, "bake hit albedos");
    b.nextAlbedo = storageOf(ctx, h.nextAlbedo, "bake continuation albedos");
    b.sector = storageOf(ctx, h.sector, "bake hit sectors");
    b.nextKind = storageOf(ctx, h.nextKind, "bake continuation kinds");
    b.texel = storageOf(ctx, h.texel, "bake hit texels");
    b.probeHits = storageOf(ctx, h.probeHits, "bake probe hits");
    b.shade = storageEmpty(ctx, times * h.count() * sizeof(float), "bake shade");
    b.shadeNext = storageEmpty(ctx, times * h.count() * sizeof(float), "bake shade next");
    return b;
}

} // namespace

GpuShading::GpuShading(gfx::Context& ctx, size_t budgetBytes) : ctx_(ctx), budget_(budgetBytes) {
    relightShader_ = gfx::loadShader(ctx, "bake_relight.comp");
    projectShader_ = gfx::loadShader(ctx, "bake_project.comp");
    relight_ = gfx::createComputePipeline(ctx, relightShader_);
    project_ = gfx::createComputePipeline(ctx, projectShader_);
}

GpuShading::~GpuShading() {
    for (gfx::Buffer* b : {&cubeDirection_, &cubeSolidAngle_, &cubeBasisWeight_})
        if (b->buffer) gfx::destroyBuffer(ctx_, *b);
    gfx::destroyPipeline(ctx_, relight_);
    gfx::destroyPipeline(ctx_, project_);
    gfx::destroyShader(ctx_, relightShader_);
    gfx::destroyShader(ctx_, projectShader_);
}

void GpuShading::uploadCube(const bake::CubeLayout& cube) {
    if (cubeResolution_ == cube.resolution) return;
    for (gfx::Buffer* b : {&cubeDirection_, &cubeSolidAngle_, &cubeBasisWeight_})
        if (b->buffer) gfx::destroyBuffer(ctx_, *b);
    std::vector<vec4> direction;
    for (vec3 d : cube.direction) direction.push_back(vec4(d, 0.0f));
    cubeDirection_ = storageOf(ctx_, direction, "bake cube directions");
    cubeSolidAngle_ = storageOf(ctx_, cube.solidAngle, "bake cube solid angles");
    cubeBasisWeight_ = storageOf(ctx_, cube.basisWeight, "bake cube basis weights");
    cubeResolution_ = cube.resolution;
}

std::vector<GpuShading::Range> GpuShading::planSubBatches(const ShadingJob& job) const {
    // Probes come sector after sector; a sub-batch holds the maps of its sectors at one time.
    const size_t times = job.lights->size();
    const CaptureBatch& b = *job.batch;
    const std::vector<uint32_t>& sectorOf = *job.probeSector;
    std::vector<Range> ranges;
    for (size_t p = 0; p < b.hitCount.size();) {
        Range r{p, p};
        size_t bytes = fixedBytes(job);
        while (r.end < b.hitCount.size()) {
            size_t more = b.hitCount[r.end] * bytesPerHit(times) + bytesPerProbe(times);
            if (r.end == r.first || sectorOf[r.end] != sectorOf[r.end - 1])
                more += sectorMapBytes(job, sectorOf[r.end]);
            if (r.end > r.first && bytes + more > budget_) break; // at least one probe
            bytes += more;
            ++r.end;
        }
        ranges.push_back(r);
        p = r.end;
    }
    return ranges;
}

void GpuShading::relightAndSum(const ShadingJob& job, std::vector<float>& sums,
                               double& relightSeconds, double& projectionSeconds) {
    const size_t probes = job.batch->hitCount.size();
    sums.assign(probes * job.lights->size() * kSum, 0.0f);
    uploadCube(*job.cube);
    for (const Range& r : planSubBatches(job))
        runSubBatch(job, r, sums, relightSeconds, projectionSeconds);
}

void GpuShading::runSubBatch(const ShadingJob& job, Range range, std::vector<float>& sums,
                             double& relightSeconds, double& projectionSeconds) {
    const size_t times = job.lights->size();
    auto t0 = Clock::now();
    const HitArrays hits = gatherHits(job, range.first, range.end);
    HitBuffers hb = uploadHits(ctx_, hits, times);
    std::vector<vec4> lights;
    for (vec3 l : *job.lights) lights.push_back(vec4(l, 0.0f));
    gfx::Buffer lightBuf = storageOf(ctx_, lights, "bake lights");
    const size_t held = fixedBytes(job) + hits.count() * bytesPerHit(times) +
                        hits.probeHits.size() * bytesPerProbe(times);
    std::vector<shared::BakeShadowFrame> frames;
    std::vector<float> depths;
    for (size_t t = 0; t < times; ++t) {
        gatherMaps(job, t, (*job.probeSector)[range.first], (*job.probeSector)[range.end - 1],
                   frames, depths);
        const shared::BakeGpuParams params = paramsOf(job, hits, uint32_t(t));
        gfx::Buffer paramBuf = storageWith(ctx_, &params, sizeof(params), "bake relight params");
        gfx::Buffer frameBuf = storageOf(ctx_, frames, "bake shadow frames");
        gfx::Buffer depthBuf = storageOf(ctx_, depths, "bake shadow depths");
        peakBytes_ = std::max(peakBytes_, held + frameBuf.size + depthBuf.size);
        gfx::submitOnce(ctx_, [&](VkCommandBuffer cmd) {
            recordStorageDispatch(
                cmd, relight_,
                {&paramBuf, &lightBuf, &frameBuf, &depthBuf, &hb.sector, &hb.position, &hb.normal,
                 &hb.nextPosition, &hb.nextNormal, &hb.nextKind},
                {&hb.shade, &hb.shadeNext}, std::max<uint32_t>(1, uint32_t(hits.count())));
        });
        for (gfx::Buffer* b : {&paramBuf, &frameBuf, &depthBuf}) gfx::destroyBuffer(ctx_, *b);
    }
    gfx::destroyBuffer(ctx_, lightBuf);
    relightSeconds += secondsSince(t0);

    t0 = Clock::now();
    const shared::BakeGpuParams params = paramsOf(job, hits, 0);
    gfx::Buffer paramBuf = storageWith(ctx_, &params, sizeof(params), "bake projection params");
    gfx::Buffer sumBuf =
        storageEmpty(ctx_, hits.probeHits.size() * times * kSum * sizeof(float), "bake sums");
    gfx::submitOnce(ctx_, [&](VkCommandBuffer cmd) {
        recordStorageDispatch(cmd, project_,
                              {&paramBuf, &cubeDirection_, &cubeSolidAngle_, &cubeBasisWeight_,
                               &hb.probeHits, &hb.texel, &hb.albedo, &hb.nextAlbedo, &hb.nextKind,
                               &hb.shade, &hb.shadeNext},
                              {&sumBuf}, uint32_t(hits.probeHits.size()), uint32_t(times));
    });
    const std::vector<float> got = gfx::readBufferAs<float>(ctx_, sumBuf);
    std::copy(got.begin(), got.begin() + long(hits.probeHits.size() * times * kSum),
              sums.begin() + long(range.first * times * kSum));
    for (gfx::Buffer* b : hb.all()) gfx::destroyBuffer(ctx_, *b);
    gfx::destroyBuffer(ctx_, paramBuf);
    gfx::destroyBuffer(ctx_, sumBuf);
    ++subBatches_;
    projectionSeconds += secondsSince(t0);
}

std::optional<BakeDevice> parseBakeDevice(const std::string& text) {
    if (text == "cpu") return BakeDevice::Cpu;
    if (text == "gpu") return BakeDevice::Gpu;
    if (text == "auto") return BakeDevice::Auto;
    return std::nullopt;
}

BakeDeviceChoice chooseBakeDevice(BakeDevice requested) {
    if (requested == BakeDevice::Cpu) return {false, "bake: device cpu (--device cpu)"};
    if (requested == BakeDevice::Gpu) return {true, "bake: device gpu (--device gpu)"};
    try {
        const gfx::DeviceInfo d = gfx::chooseDevice(gfx::listDevices());
        const bool gpu = d.type == VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU ||
                         d.type == VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU;
        return {gpu, fmt::format("bake: device {} (auto: {} is a {} device)", gpu ? "gpu" : "cpu",
                                 d.name, gfx::deviceTypeName(d.type))};
    } catch (const std::exception& e) {
        return {false, fmt::format("bake: device cpu (auto: no Vulkan device: {})", e.what())};
    }
}

} // namespace meridian::tools
