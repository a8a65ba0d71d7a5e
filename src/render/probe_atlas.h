// The probe atlas on the GPU: the 25 resident sectors' irradiance textures (RGBA8 UNORM) and
// their probe records (RG32F: z, valid), laid out as shaders/shared/probe_gi.h says. A CPU mirror
// (ProbeAtlasImage) is kept in a persistently mapped staging buffer's layout; uploadSector() and
// clearSlot() change the mirror and mark the slot, and recordUploads() copies only the marked
// slots' rectangles in the frame's command buffer — nothing is copied on a frame where no sector
// changed.
#pragma once

#include "gfx/gfx.h"
#include "render/probe_gi_reference.h"

#include <array>

namespace meridian::render {

struct ProbeAtlas {
    gfx::Image irradiance; // (5 * 3N) x (5 * T N), R8G8B8A8_UNORM
    gfx::Image info;       // (5N) x (5N), R32G32_SFLOAT
    gfx::Buffer staging;   // Upload memory: the irradiance image's bytes, then the info image's
    ProbeAtlasImage cpu;
    std::array<bool, 25> dirty{};
    bool initialized = false;     // images transitioned out of UNDEFINED
    uint32_t uploadsRecorded = 0; // slots copied by the last recordUploads()
};

ProbeAtlas createProbeAtlas(gfx::Context& ctx, uint32_t probesPerSide, uint32_t times);
void uploadSector(ProbeAtlas& atlas, int slot, const bake::Sector& sector);
void clearSlot(ProbeAtlas& atlas, int slot);
// Copies the changed slots (the readers of both images declare their use, gfx/sync.h). The staging
// buffer is rewritten here, so the previous frame using it must have finished (the renderer keeps
// one frame in flight).
// Timer scope "upload" (opened even when nothing is uploaded, so the frame's scopes do not vary).
void recordUploads(VkCommandBuffer cmd, ProbeAtlas& atlas, gfx::GpuTimer* timer = nullptr);
void destroy(gfx::Context& ctx, ProbeAtlas& atlas);

} // namespace meridian::render
