#include "render/probe_atlas.h"

#include "core/error.h"
#include "render/pass.h"

#include <algorithm>
#include <cstring>
#include <vector>

namespace meridian::render {

ProbeAtlasImage::ProbeAtlasImage(uint32_t n, uint32_t timeCount, uint32_t layerCount)
    : probesPerSide(n), times(timeCount), layers(layerCount) {
    irradiance.assign(size_t(irradianceWidth()) * irradianceHeight() * 4, 0);
    info.assign(size_t(infoSide()) * infoHeight() * kInfoChannels, 0.0f);
}

namespace {

// Writes one layer of a slot from `layer` (a sector or one of its layers), or zeroes it: the T
// times, the sky row and the info texels.
void writeLayer(ProbeAtlasImage& a, int slot, int l, const probes::Sector* layer) {
    const uint32_t n = a.probesPerSide;
    const uint32_t rowBytes = probes::sectorTextureWidth(n) * 4;
    for (uint32_t y = 0; y < probes::sectorTextureHeight(n, a.times); ++y) {
        // Row y of the sector texture is time * N + v: the atlas keeps the same order.
        ivec2 t = shared::probeAtlasLayerTexel(slot, l, 0, 0, 0, 0, int(n), int(a.times));
        size_t dst = (size_t(t.y) + y) * a.irradianceWidth() * 4 + size_t(t.x) * 4;
        if (layer)
            std::memcpy(&a.irradiance[dst], &layer->texture[size_t(y) * rowBytes], rowBytes);
        else
            std::memset(&a.irradiance[dst], 0, rowBytes);
    }
    // The sky set (SKYS) as time T; zero when there is none (its probes say so: sky scale -1).
    // Height layers have no sky set in the file (docs/bake-format.md, "LAYR").
    const bool sky = layer && layer->hasSky() &&
                     layer->skyTexture.size() == probes::skyTextureBytes(n) &&
                     layer->skyScales.size() == size_t(n) * n;
    for (uint32_t v = 0; v < n; ++v) {
        ivec2 t = shared::probeAtlasLayerSkyTexel(slot, l, 0, int(v), 0, int(n), int(a.times));
        uint8_t* dst = &a.irradiance[size_t(t.y) * a.irradianceWidth() * 4 + size_t(t.x) * 4];
        if (sky)
            std::memcpy(dst, &layer->skyTexture[size_t(v) * rowBytes], rowBytes);
        else
            std::memset(dst, 0, rowBytes);
    }
    for (uint32_t v = 0; v < n; ++v)
        for (uint32_t u = 0; u < n; ++u) {
            ivec2 t = shared::probeInfoLayerTexel(slot, l, int(u), int(v), int(n));
            float* dst = &a.info[(size_t(t.y) * a.infoSide() + size_t(t.x)) *
                                 ProbeAtlasImage::kInfoChannels];
            std::fill_n(dst, ProbeAtlasImage::kInfoChannels, 0.0f);
            if (!layer) continue;
            const probes::ProbeInfo& p = layer->probes[size_t(v) * n + u];
            dst[0] = p.z;
            dst[1] = p.state == probes::ProbeState::Empty ? 0.0f : 1.0f;
            dst[2] = layer->scales[size_t(v) * n + u];
            dst[3] = sky ? layer->skyScales[size_t(v) * n + u] : -1.0f;
        }
}

} // namespace

void ProbeAtlasImage::uploadSector(int slot, const probes::Sector& sector) {
    const uint32_t n = probesPerSide;
    if (slot < 0 || slot >= 25) fail("probe atlas: slot {} is outside 0..24", slot);
    auto sized = [&](const probes::Sector& s) {
        return s.texture.size() == probes::sectorTextureBytes(n, times) &&
               s.probes.size() == size_t(n) * n && s.scales.size() == size_t(n) * n;
    };
    bool ok = sized(sector) && sector.layers.size() < layers;
    for (const probes::Sector& l : sector.layers) ok = ok && sized(l);
    if (!ok)
        fail("probe atlas: sector ({}, {}) is not sized for {} probes per side, {} times and {} "
             "layers",
             sector.index.x, sector.index.y, n, times, layers);
    for (uint32_t l = 0; l < layers; ++l)
        writeLayer(*this, slot, int(l),
                   l == 0 ? &sector
                          : (l <= sector.layers.size() ? &sector.layers[l - 1] : nullptr));
}

void ProbeAtlasImage::clearSlot(int slot) {
    if (slot < 0 || slot >= 25) fail("probe atlas: slot {} is outside 0..24", slot);
    for (uint32_t l = 0; l < layers; ++l) writeLayer(*this, slot, int(l), nullptr);
}

shared::SharedTexture2D ProbeAtlasImage::irradianceTexture() const {
    return shared::sharedTextureUnorm8(irradiance.data(), int(irradianceWidth()),
                                       int(irradianceHeight()), 4);
}

shared::SharedTexture2D ProbeAtlasImage::infoTexture() const {
    return shared::sharedTextureFloat(info.data(), int(infoSide()), int(infoHeight()),
                                      int(kInfoChannels));
}

ProbeAtlas createProbeAtlas(gfx::Context& ctx, uint32_t n, uint32_t times, uint32_t layers) {
    if (n == 0 || times == 0 || layers == 0 || layers > uint32_t(shared::kMaxProbeLayers))
        fail("probe atlas: {} probes per side, {} times and {} layers", n, times, layers);
    ProbeAtlas atlas;
    atlas.cpu = ProbeAtlasImage(n, times, layers);
    atlas.irradiance = gfx::createImage(ctx, {.format = VK_FORMAT_R8G8B8A8_UNORM,
                                              .width = atlas.cpu.irradianceWidth(),
                                              .height = atlas.cpu.irradianceHeight(),
                                              .usage = VK_IMAGE_USAGE_SAMPLED_BIT,
                                              .name = "probe atlas"});
    atlas.info = gfx::createImage(ctx, {.format = VK_FORMAT_R32G32B32A32_SFLOAT,
                                        .width = atlas.cpu.infoSide(),
                                        .height = atlas.cpu.infoHeight(),
                                        .usage = VK_IMAGE_USAGE_SAMPLED_BIT,
                                        .name = "probe info"});
    atlas.staging = gfx::createBuffer(
        ctx, {.size = atlas.cpu.irradiance.size() + atlas.cpu.info.size() * sizeof(float),
              .usage = VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
              .memory = gfx::MemoryUsage::Upload,
              .name = "probe atlas staging"});
    atlas.dirty.fill(true); // the first frame uploads the (zeroed) whole atlas
    return atlas;
}

void uploadSector(ProbeAtlas& atlas, int slot, const probes::Sector& sector) {
    atlas.cpu.uploadSector(slot, sector);
    atlas.dirty[size_t(slot)] = true;
}

void clearSlot(ProbeAtlas& atlas, int slot) {
    atlas.cpu.clearSlot(slot);
    atlas.dirty[size_t(slot)] = true;
}

namespace {

// One layer of one slot: its texels copied into the staging buffer and the two copy regions.
void stageSlotLayer(ProbeAtlas& atlas, int slot, int l, StagedUploads& out) {
    const uint32_t n = atlas.cpu.probesPerSide;
    const uint32_t t = atlas.cpu.times;
    uint8_t* staging = static_cast<uint8_t*>(atlas.staging.data);
    const size_t infoOffset = atlas.cpu.irradiance.size();
    // The staging buffer holds both images whole, in their own row layout, so one slot's layer
    // is a sub-rectangle with bufferRowLength = the atlas width.
    const ivec2 o = shared::probeAtlasLayerTexel(slot, l, 0, 0, 0, 0, int(n), int(t));
    const uint32_t w = 3 * n, h = (t + 1) * n; // the sector texture and its sky set
    for (uint32_t y = 0; y < h; ++y) {
        size_t off = ((size_t(o.y) + y) * atlas.cpu.irradianceWidth() + size_t(o.x)) * 4;
        std::memcpy(staging + off, atlas.cpu.irradiance.data() + off, size_t(w) * 4);
    }
    VkBufferImageCopy c{};
    c.bufferOffset = (size_t(o.y) * atlas.cpu.irradianceWidth() + size_t(o.x)) * 4;
    c.bufferRowLength = atlas.cpu.irradianceWidth();
    c.bufferImageHeight = atlas.cpu.irradianceHeight();
    c.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    c.imageOffset = {o.x, o.y, 0};
    c.imageExtent = {w, h, 1};
    out.irradiance.push_back(c);

    const ivec2 io = shared::probeInfoLayerTexel(slot, l, 0, 0, int(n));
    for (uint32_t y = 0; y < n; ++y) {
        size_t off = ((size_t(io.y) + y) * atlas.cpu.infoSide() + size_t(io.x)) *
                     ProbeAtlasImage::kInfoChannels;
        std::memcpy(staging + infoOffset + off * sizeof(float), atlas.cpu.info.data() + off,
                    size_t(n) * ProbeAtlasImage::kInfoChannels * sizeof(float));
    }
    VkBufferImageCopy ci{};
    ci.bufferOffset = infoOffset + (size_t(io.y) * atlas.cpu.infoSide() + size_t(io.x)) *
                                       ProbeAtlasImage::kInfoChannels * sizeof(float);
    ci.bufferRowLength = atlas.cpu.infoSide();
    ci.bufferImageHeight = atlas.cpu.infoHeight();
    ci.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    ci.imageOffset = {io.x, io.y, 0};
    ci.imageExtent = {n, n, 1};
    out.info.push_back(ci);
}

} // namespace

StagedUploads stageUploads(ProbeAtlas& atlas) {
    StagedUploads out;
    for (int slot = 0; slot < 25; ++slot) {
        if (!atlas.dirty[size_t(slot)] && atlas.initialized) continue;
        for (uint32_t l = 0; l < atlas.cpu.layers; ++l) stageSlotLayer(atlas, slot, int(l), out);
    }
    return out;
}

void recordUploads(VkCommandBuffer cmd, ProbeAtlas& atlas, gfx::GpuTimer* timer) {
    using namespace gfx;
    const render::PassScope scope(cmd, timer, "upload");
    atlas.uploadsRecorded = 0;
    bool any = !atlas.initialized;
    for (bool d : atlas.dirty) any = any || d;
    if (!any) return;

    const StagedUploads staged = stageUploads(atlas);
    const std::vector<VkBufferImageCopy>& irradianceCopies = staged.irradiance;
    const std::vector<VkBufferImageCopy>& infoCopies = staged.info;
    atlas.uploadsRecorded = uint32_t(irradianceCopies.size()) / atlas.cpu.layers; // slots
    // Host writes to coherent mapped memory are made visible to the transfer by the submission
    // itself (Vulkan spec, "Host Write Ordering Guarantees"); the copies wait for the previous
    // frame's reads of the same images (their records). The first upload writes every slot, so
    // the (undefined) old contents are dropped.
    const Use write = atlas.initialized ? transferWrite() : transferWrite().discarding();
    Barriers(cmd).use(atlas.irradiance, write).use(atlas.info, write);
    vkCmdCopyBufferToImage(cmd, atlas.staging.buffer, atlas.irradiance.image,
                           VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, uint32_t(irradianceCopies.size()),
                           irradianceCopies.data());
    vkCmdCopyBufferToImage(cmd, atlas.staging.buffer, atlas.info.image,
                           VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, uint32_t(infoCopies.size()),
                           infoCopies.data());
    atlas.dirty.fill(false);
    atlas.initialized = true;
}

void destroy(gfx::Context& ctx, ProbeAtlas& atlas) {
    gfx::destroyImage(ctx, atlas.irradiance);
    gfx::destroyImage(ctx, atlas.info);
    gfx::destroyBuffer(ctx, atlas.staging);
    atlas = {};
}

} // namespace meridian::render
