// The probe atlas on the GPU: the 25 resident sectors' irradiance textures (RGBA8 UNORM) and
// their probe records (RGBA32F: z, valid, encoding scale, 0), laid out as shaders/shared/probe_gi.h
// says. A CPU mirror (ProbeAtlasImage) is kept in a persistently mapped staging buffer's layout;
// uploadSector() and clearSlot() change the mirror and mark the slot, and recordUploads() copies
// only the marked slots' rectangles in the frame's command buffer — nothing is copied on a frame
// where no sector changed.
#pragma once

#include "gfx/gfx.h"
#include "probes/bakefile.h"
#include "shaders/shared/probe_gi.h"

#include <array>
#include <cstdint>
#include <vector>

namespace meridian::render {

// The CPU copy of the probe atlas and the info atlas (layout: shaders/shared/probe_gi.h): what
// the GPU images hold, byte for byte. The GPU atlas uploads from it; the CPU evaluation
// (render/probe_gi_reference.h) reads it through the same shared kernel as the shader.
struct ProbeAtlasImage {
    uint32_t probesPerSide = 16; // N
    uint32_t times = 8;          // T
    uint32_t layers = 1;         // K: height layers, stacked (layer l below layer l - 1)
    // (5 * 3N) x (5 * (T + 1) N * K) RGBA8, row y at y * width * 4: per layer and slot the
    // sector texture, then its sky texels (SKYS) as one more time
    std::vector<uint8_t> irradiance;
    static constexpr uint32_t kInfoChannels = 4;
    // (5N) x (5N * K) x 4 floats: probe z, valid, encoding scale, sky scale (-1: no sky set)
    std::vector<float> info;

    ProbeAtlasImage() = default;
    ProbeAtlasImage(uint32_t n, uint32_t times, uint32_t layers = 1);
    uint32_t irradianceWidth() const { return 5 * 3 * probesPerSide; }
    uint32_t irradianceHeight() const { return 5 * (times + 1) * probesPerSide * layers; }
    uint32_t infoSide() const { return 5 * probesPerSide; } // the info atlas's width
    uint32_t infoHeight() const { return infoSide() * layers; }

    // The same operations the GPU atlas performs (below).
    void uploadSector(int slot, const probes::Sector& sector);
    void clearSlot(int slot);

    // The two images as the shared kernel reads them (R8G8B8A8_UNORM, R32G32B32A32_SFLOAT).
    shared::SharedTexture2D irradianceTexture() const;
    shared::SharedTexture2D infoTexture() const;
};

struct ProbeAtlas {
    gfx::Image irradiance; // (5 * 3N) x (5 * (T + 1) N * K), R8G8B8A8_UNORM
    gfx::Image info;       // (5N) x (5N * K), R32G32B32A32_SFLOAT
    gfx::Buffer staging;   // Upload memory: the irradiance image's bytes, then the info image's
    ProbeAtlasImage cpu;
    std::array<bool, 25> dirty{}; // per slot, all its layers
    bool initialized = false;     // images transitioned out of UNDEFINED
    uint32_t uploadsRecorded = 0; // slots copied by the last recordUploads()
};

// `layers`: the bake's height layers K (settings.layers); the GPU images are K times layer 0's.
ProbeAtlas createProbeAtlas(gfx::Context& ctx, uint32_t probesPerSide, uint32_t times,
                            uint32_t layers = 1);
void uploadSector(ProbeAtlas& atlas, int slot, const probes::Sector& sector);
void clearSlot(ProbeAtlas& atlas, int slot);
// The CPU half of recordUploads: copies the changed slots' texels from the CPU copy into the
// staging buffer and returns the copy regions (irradiance image, info image) to record. The
// dirty marks stay set (recordUploads clears them once the copies are recorded).
struct StagedUploads {
    std::vector<VkBufferImageCopy> irradiance, info;
};
StagedUploads stageUploads(ProbeAtlas& atlas);
// Copies the changed slots (the readers of both images declare their use, gfx/sync.h). The staging
// buffer is rewritten here, so the previous frame using it must have finished (the renderer keeps
// one frame in flight).
// Timer scope "upload" (opened even when nothing is uploaded, so the frame's scopes do not vary).
void recordUploads(VkCommandBuffer cmd, ProbeAtlas& atlas, gfx::GpuTimer* timer = nullptr);
void destroy(gfx::Context& ctx, ProbeAtlas& atlas);

} // namespace meridian::render
