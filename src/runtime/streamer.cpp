#include "runtime/streamer.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace meridian::runtime {

ivec2 sectorOfPoint(const probes::BakeSettings& settings, const probes::SectorGrid& grid, vec2 xy) {
    const float size = settings.spacing * float(settings.sectorProbes);
    vec2 s = (xy - grid.origin) / size;
    return ivec2(int(std::floor(s.x)), int(std::floor(s.y)));
}

SectorStreamer::SectorStreamer(SectorSource& source, SectorSink& sink, StreamerSettings settings)
    : source_(source), sink_(sink), settings_(settings) {}

void SectorStreamer::reset() {
    slots_ = {};
    hasCenter_ = false;
    stats_.resident = 0;
    stats_.pending = 0;
}

bool SectorStreamer::reloadSector(ivec2 sector) {
    Slot& slot = slots_[size_t(slotOfSector(sector))];
    if (slot.state == SlotState::Unassigned || slot.sector != sector) return false;
    const probes::SectorGrid& grid = source_.grid();
    const bool inGrid = sector.x >= 0 && sector.y >= 0 && sector.x < int(grid.sectorsX) &&
                        sector.y < int(grid.sectorsY);
    const int entry = inGrid ? source_.find(sector) : -1;
    if (slot.state == SlotState::Loaded) --stats_.resident;
    if (slot.pending) --stats_.pending;
    slot.pending = false;
    if (entry < 0) {
        slot.state = SlotState::Empty;
        sink_.clearSlot(slotOfSector(sector));
        ++stats_.clearedThisFrame;
        return true;
    }
    ++stats_.pending; // loadSlot counts it back down
    loadSlot(slot, entry);
    return true;
}

void SectorStreamer::loadSlot(Slot& slot, int entry) {
    probes::Sector data = source_.read(entry);
    ++stats_.totalReads;
    sink_.uploadSector(slotOfSector(slot.sector), data);
    slot.state = SlotState::Loaded;
    slot.pending = false;
    ++stats_.resident;
    ++stats_.uploadedThisFrame;
    --stats_.pending;
}

void SectorStreamer::update(vec3 cameraPosition) {
    ++stats_.totalUpdates;
    stats_.uploadedThisFrame = 0;
    stats_.clearedThisFrame = 0;
    const ivec2 center = sectorOfPoint(source_.settings(), source_.grid(), vec2(cameraPosition));
    if (hasCenter_ && center == center_ && stats_.pending == 0) return;
    const bool jump =
        !hasCenter_ || std::abs(center.x - center_.x) > 1 || std::abs(center.y - center_.y) > 1;
    center_ = center;
    hasCenter_ = true;

    const probes::SectorGrid& grid = source_.grid();
    const int half = kWindowSide / 2;
    for (int dy = -half; dy <= half; ++dy) {
        for (int dx = -half; dx <= half; ++dx) {
            const ivec2 sector = center + ivec2(dx, dy);
            Slot& slot = slots_[size_t(slotOfSector(sector))];
            if (slot.state != SlotState::Unassigned && slot.sector == sector) continue;
            const bool inGrid = sector.x >= 0 && sector.y >= 0 && sector.x < int(grid.sectorsX) &&
                                sector.y < int(grid.sectorsY);
            const int entry = inGrid ? source_.find(sector) : -1;
            if (slot.state == SlotState::Loaded) --stats_.resident;
            if (slot.pending) --stats_.pending;
            slot.sector = sector;
            // The slot stands for the new sector from now on; until its data is read the
            // shader sees it as empty (the tag names the new sector, so the old data is unused).
            slot.state = SlotState::Empty;
            slot.pending = entry >= 0;
            if (slot.pending) {
                ++stats_.pending;
            } else {
                sink_.clearSlot(slotOfSector(sector));
                ++stats_.clearedThisFrame;
            }
        }
    }
    // Read pending sectors, nearest to the centre first (squared distance in sectors, then
    // row-major order for ties, so the order is deterministic).
    int budget =
        (jump || settings_.maxReadsPerUpdate <= 0) ? kWindowSlots : settings_.maxReadsPerUpdate;
    std::array<std::pair<int, int>, kWindowSlots> order; // (distance^2, slot)
    int count = 0;
    for (int dy = -half; dy <= half; ++dy)
        for (int dx = -half; dx <= half; ++dx) {
            const int slot = slotOfSector(center + ivec2(dx, dy));
            if (slots_[size_t(slot)].pending) order[size_t(count++)] = {dx * dx + dy * dy, slot};
        }
    std::sort(order.begin(), order.begin() + count);
    for (int i = 0; i < count && i < budget; ++i) {
        Slot& slot = slots_[size_t(order[size_t(i)].second)];
        loadSlot(slot, source_.find(slot.sector));
    }
}

} // namespace meridian::runtime
