// The baker's GPU path (docs/baker.md, "GPU bake"). Per batch of whole sectors the CPU has
// captured the cube G-buffers (Embree) and binned the world's triangles to the shadow lattice's
// tiles; here, in sub-batches of probes within the device-memory budget, the hits are uploaded,
// and time by time the tiles their sectors' maps need are rendered (bake_shadow.comp), the maps
// assembled from them (bake_shadow_assemble.comp) and the hits relit; then projected, and the
// sums come back for the CPU's time-independent terms.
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
                           uint32_t y = 1, uint32_t z = 1) {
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
    gfx::dispatchThreads(cmd, pipeline, x, y, z);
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

// A map the device assembles from its tiles (a frame without depths).
bool onDevice(const ShadowMap& m) {
    return m.depth.empty() && m.width > 0 && m.height > 0;
}

constexpr int64_t kTile = bake::detail::ShadowTiles::kTile;
constexpr size_t kTileBytes = size_t(kTile) * kTile * sizeof(float);

uint64_t tileKey(int64_t tx, int64_t ty) {
    return (uint64_t(uint32_t(int32_t(tx))) << 32) | uint64_t(uint32_t(int32_t(ty)));
}

// Calls f(tx, ty) for every lattice tile map m covers, row by row.
template <typename F>
void eachTile(const ShadowMap& m, F&& f) {
    using bake::detail::ShadowTiles;
    for (int64_t ty = ShadowTiles::tileOf(m.y0); ty <= ShadowTiles::tileOf(m.y0 + m.height - 1);
         ++ty)
        for (int64_t tx = ShadowTiles::tileOf(m.x0); tx <= ShadowTiles::tileOf(m.x0 + m.width - 1);
             ++tx)
            f(tx, ty);
}

// The most bytes one time's map of a sector takes (over the times): its depths and frame, and
// for a map the device renders, its tiles, their bins and (at most) one triangle and index per
// binned entry.
size_t sectorMapBytes(const ShadingJob& job, uint32_t sector,
                      const std::vector<std::unordered_map<uint64_t, uint32_t>>& rasterTiles) {
    size_t most = 0;
    for (size_t t = 0; t < (*job.maps)[sector].size(); ++t) {
        const ShadowMap& m = (*job.maps)[sector][t];
        size_t bytes = size_t(m.width) * m.height * sizeof(float) + sizeof(shared::BakeShadowFrame);
        if (onDevice(m)) {
            const bake::detail::ShadowRaster& r = (*job.rasters)[t];
            bytes += sizeof(shared::BakeShadowAssembly);
            eachTile(m, [&](int64_t tx, int64_t ty) {
                const uint32_t i = rasterTiles[t].at(tileKey(tx, ty));
                bytes += kTileBytes + sizeof(shared::BakeShadowBin) + sizeof(uint32_t) +
                         r.count[i] * (sizeof(uint32_t) + sizeof(shared::BakeLatticeTriangle));
            });
        }
        most = std::max(most, bytes);
    }
    return most;
}

// What one sub-batch's shadows at one time upload: the tiles its device maps need (one slot
// each), their bins and triangles (each triangle once), and where each map is assembled from.
struct ShadowUpload {
    std::vector<shared::BakeShadowBin> bins;
    std::vector<uint32_t> triangleIndex;
    std::vector<shared::BakeLatticeTriangle> triangles;
    std::vector<shared::BakeShadowAssembly> maps;
    std::vector<uint32_t> slots;
    uint32_t mostTexels = 0;
};

// Adds raster tile i to the upload as a new slot (its triangles remapped to the upload's).
uint32_t addSlot(const bake::detail::ShadowRaster& r, uint32_t i, std::vector<uint32_t>& remap,
                 ShadowUpload& u) {
    const uint32_t slot = uint32_t(u.bins.size());
    shared::BakeShadowBin bin;
    bin.tx = int(r.tiles[i].first);
    bin.ty = int(r.tiles[i].second);
    bin.first = uint32_t(u.triangleIndex.size());
    bin.count = r.count[i];
    u.bins.push_back(bin);
    for (uint32_t j = r.first[i]; j < r.first[i] + r.count[i]; ++j) {
        const uint32_t tri = r.triIndex[j];
        if (remap[tri] == UINT32_MAX) {
            remap[tri] = uint32_t(u.triangles.size());
            u.triangles.push_back(r.triangles[tri]);
        }
        u.triangleIndex.push_back(remap[tri]);
    }
    return slot;
}

ShadowUpload gatherShadows(const ShadingJob& job, size_t t, uint32_t first, uint32_t last,
                           const std::vector<shared::BakeShadowFrame>& frames,
                           const std::unordered_map<uint64_t, uint32_t>& rasterTiles) {
    ShadowUpload u;
    const bake::detail::ShadowRaster& r = (*job.rasters)[t];
    std::unordered_map<uint32_t, uint32_t> slotOf; // raster tile -> slot
    std::vector<uint32_t> remap(r.triangles.size(), UINT32_MAX);
    for (uint32_t sector = first; sector <= last; ++sector) {
        const ShadowMap& m = (*job.maps)[sector][t];
        if (!onDevice(m)) continue;
        shared::BakeShadowAssembly a{};
        a.x0 = int(m.x0);
        a.y0 = int(m.y0);
        a.tx0 = int(bake::detail::ShadowTiles::tileOf(m.x0));
        a.ty0 = int(bake::detail::ShadowTiles::tileOf(m.y0));
        a.tilesX = uint32_t(bake::detail::ShadowTiles::tileOf(m.x0 + m.width - 1) - a.tx0 + 1);
        a.slotOffset = uint32_t(u.slots.size());
        a.depthOffset = frames[sector - first].offset;
        a.width = m.width;
        a.height = m.height;
        eachTile(m, [&](int64_t tx, int64_t ty) {
            const uint32_t i = rasterTiles.at(tileKey(tx, ty));
            auto it = slotOf.find(i);
            if (it == slotOf.end()) it = slotOf.emplace(i, addSlot(r, i, remap, u)).first;
            u.slots.push_back(it->second);
        });
        u.maps.push_back(a);
        u.mostTexels = std::max(u.mostTexels, m.width * m.height);
    }
    return u;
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

// The maps of time t of the sectors [first, last], as frames and one depth array (room left,
// zeros, for the maps the device assembles); returns whether any map came with depths.
bool gatherMaps(const ShadingJob& job, size_t t, uint32_t first, uint32_t last,
                std::vector<shared::BakeShadowFrame>& frames, std::vector<float>& depths) {
    frames.clear();
    depths.clear();
    bool uploaded = false;
    for (uint32_t sector = first; sector <= last; ++sector) {
        const ShadowMap& m = (*job.maps)[sector][t];
        shared::BakeShadowFrame f = bake::detail::shadowFrame(m);
        f.offset = uint32_t(depths.size());
        frames.push_back(f);
        if (onDevice(m)) {
            depths.resize(depths.size() + size_t(m.width) * m.height, 0.0f);
        } else {
            depths.insert(depths.end(), m.depth.begin(), m.depth.end());
            uploaded = uploaded || !m.depth.empty();
        }
    }
    return uploaded;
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
    shadowShader_ = gfx::loadShader(ctx, "bake_shadow.comp");
    assembleShader_ = gfx::loadShader(ctx, "bake_shadow_assemble.comp");
    relight_ = gfx::createComputePipeline(ctx, relightShader_);
    project_ = gfx::createComputePipeline(ctx, projectShader_);
    shadow_ = gfx::createComputePipeline(ctx, shadowShader_);
    assemble_ = gfx::createComputePipeline(ctx, assembleShader_);
}

GpuShading::~GpuShading() {
    for (gfx::Buffer* b : {&cubeDirection_, &cubeSolidAngle_, &cubeBasisWeight_})
        if (b->buffer) gfx::destroyBuffer(ctx_, *b);
    for (gfx::Pipeline* p : {&relight_, &project_, &shadow_, &assemble_})
        gfx::destroyPipeline(ctx_, *p);
    for (gfx::Shader* sh : {&relightShader_, &projectShader_, &shadowShader_, &assembleShader_})
        gfx::destroyShader(ctx_, *sh);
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
                more += sectorMapBytes(job, sectorOf[r.end], rasterTiles_);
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
                               double& shadowSeconds, double& relightSeconds,
                               double& projectionSeconds) {
    const size_t probes = job.batch->hitCount.size();
    sums.assign(probes * job.lights->size() * kSum, 0.0f);
    uploadCube(*job.cube);
    rasterTiles_.assign(job.rasters ? job.rasters->size() : 0, {});
    for (size_t t = 0; t < rasterTiles_.size(); ++t)
        for (size_t i = 0; i < (*job.rasters)[t].tiles.size(); ++i)
            rasterTiles_[t][tileKey((*job.rasters)[t].tiles[i].first,
                                    (*job.rasters)[t].tiles[i].second)] = uint32_t(i);
    double seconds[3] = {0.0, 0.0, 0.0}; // shadows, relight, projection
    for (const Range& r : planSubBatches(job)) runSubBatch(job, r, sums, seconds);
    shadowSeconds += seconds[0];
    relightSeconds += seconds[1];
    projectionSeconds += seconds[2];
}

namespace {

// Records the lattice of `tiles` bins into tileDepths (dispatches of at most 65535 tiles: the
// workgroup count limit Vulkan guarantees).
void recordShadowTiles(VkCommandBuffer cmd, gfx::Context& ctx, const gfx::Pipeline& shadow,
                       float texel, uint32_t tiles, const gfx::Buffer& bins,
                       const gfx::Buffer& triangleIndex, const gfx::Buffer& triangles,
                       const gfx::Buffer& tileDepths, std::vector<gfx::Buffer>& params) {
    params.reserve(params.size() + tiles / 65535 + 1);
    for (uint32_t first = 0; first < tiles; first += 65535) {
        shared::BakeShadowParams p{};
        p.texel = texel;
        p.firstTile = first;
        p.tiles = tiles;
        params.push_back(storageWith(ctx, &p, sizeof(p), "bake shadow params"));
        // One workgroup per tile, along z.
        recordStorageDispatch(cmd, shadow, {&params.back(), &bins, &triangleIndex, &triangles},
                              {&tileDepths}, shadow.localSize.x, shadow.localSize.y,
                              std::min<uint32_t>(65535, tiles - first));
    }
}

} // namespace

size_t GpuShading::renderShadows(const ShadingJob& job, size_t t, uint32_t first, uint32_t last,
                                 const std::vector<shared::BakeShadowFrame>& frames,
                                 const gfx::Buffer& depths) {
    const ShadowUpload u = gatherShadows(job, t, first, last, frames, rasterTiles_[t]);
    if (u.maps.empty()) return 0;
    tilesRendered_ += u.bins.size();
    gfx::Buffer bins = storageOf(ctx_, u.bins, "bake shadow bins");
    gfx::Buffer index = storageOf(ctx_, u.triangleIndex, "bake shadow triangle index");
    gfx::Buffer tris = storageOf(ctx_, u.triangles, "bake shadow triangles");
    gfx::Buffer maps = storageOf(ctx_, u.maps, "bake shadow assembly");
    gfx::Buffer slots = storageOf(ctx_, u.slots, "bake shadow slots");
    gfx::Buffer tileDepths = storageEmpty(ctx_, u.bins.size() * kTileBytes, "bake shadow tiles");
    shared::BakeShadowParams ap{};
    ap.tiles = uint32_t(u.maps.size());
    gfx::Buffer assembleParams = storageWith(ctx_, &ap, sizeof(ap), "bake assembly params");
    std::vector<gfx::Buffer> params;
    gfx::submitOnce(ctx_, [&](VkCommandBuffer cmd) {
        recordShadowTiles(cmd, ctx_, shadow_, (*job.rasters)[t].texel, uint32_t(u.bins.size()),
                          bins, index, tris, tileDepths, params);
        recordStorageDispatch(cmd, assemble_, {&assembleParams, &maps, &slots, &tileDepths},
                              {&depths}, u.mostTexels, uint32_t(u.maps.size()));
    });
    size_t held = 0;
    for (gfx::Buffer* b : {&bins, &index, &tris, &maps, &slots, &tileDepths, &assembleParams}) {
        held += b->size;
        gfx::destroyBuffer(ctx_, *b);
    }
    for (gfx::Buffer& b : params) held += b.size, gfx::destroyBuffer(ctx_, b);
    return held;
}

std::vector<float> GpuShading::renderTiles(const bake::detail::ShadowRaster& raster) {
    if (raster.tiles.empty()) return {};
    std::vector<shared::BakeShadowBin> binList;
    for (size_t i = 0; i < raster.tiles.size(); ++i)
        binList.push_back({int(raster.tiles[i].first), int(raster.tiles[i].second), raster.first[i],
                           raster.count[i]});
    gfx::Buffer bins = storageOf(ctx_, binList, "bake shadow bins");
    gfx::Buffer index = storageOf(ctx_, raster.triIndex, "bake shadow triangle index");
    gfx::Buffer tris = storageOf(ctx_, raster.triangles, "bake shadow triangles");
    gfx::Buffer tileDepths =
        storageEmpty(ctx_, raster.tiles.size() * kTileBytes, "bake shadow tiles");
    std::vector<gfx::Buffer> params;
    gfx::submitOnce(ctx_, [&](VkCommandBuffer cmd) {
        recordShadowTiles(cmd, ctx_, shadow_, raster.texel, uint32_t(raster.tiles.size()), bins,
                          index, tris, tileDepths, params);
    });
    std::vector<float> out = gfx::readBufferAs<float>(ctx_, tileDepths);
    out.resize(raster.tiles.size() * kTileBytes / sizeof(float));
    for (gfx::Buffer* b : {&bins, &index, &tris, &tileDepths}) gfx::destroyBuffer(ctx_, *b);
    for (gfx::Buffer& b : params) gfx::destroyBuffer(ctx_, b);
    return out;
}

void GpuShading::runSubBatch(const ShadingJob& job, Range range, std::vector<float>& sums,
                             double* seconds) {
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
    const uint32_t firstSector = (*job.probeSector)[range.first],
                   lastSector = (*job.probeSector)[range.end - 1];
    double shadowSeconds = 0.0;
    for (size_t t = 0; t < times; ++t) {
        const auto ts = Clock::now();
        const bool uploaded = gatherMaps(job, t, firstSector, lastSector, frames, depths);
        const shared::BakeGpuParams params = paramsOf(job, hits, uint32_t(t));
        gfx::Buffer paramBuf = storageWith(ctx_, &params, sizeof(params), "bake relight params");
        gfx::Buffer frameBuf = storageOf(ctx_, frames, "bake shadow frames");
        gfx::Buffer depthBuf =
            uploaded ? storageOf(ctx_, depths, "bake shadow depths")
                     : storageEmpty(ctx_, depths.size() * sizeof(float), "bake shadow depths");
        const size_t shadowHeld =
            job.rasters && t < job.rasters->size()
                ? renderShadows(job, t, firstSector, lastSector, frames, depthBuf)
                : 0;
        shadowSeconds += secondsSince(ts);
        peakBytes_ = std::max(peakBytes_, held + frameBuf.size + depthBuf.size + shadowHeld);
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
    seconds[0] += shadowSeconds;
    seconds[1] += secondsSince(t0) - shadowSeconds;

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
    seconds[2] += secondsSince(t0);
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
