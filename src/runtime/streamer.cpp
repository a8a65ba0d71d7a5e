#include "runtime/streamer.h"

#include <cmath>

namespace meridian::runtime {

ivec2 sectorOfPoint(const bake::BakeSettings& settings, const bake::SectorGrid& grid, vec2 xy) {
    const float size = settings.spacing * float(settings.sectorProbes);
    vec2 s = (xy - grid.origin) / size;
    return ivec2(int(std::floor(s.x)), int(std::floor(s.y)));
}

int slotOfSector(ivec2 sector) {
    int x = ((sector.x % kWindowSide) + kWindowSide) % kWindowSide;
    int y = ((sector.y % kWindowSide) + kWindowSide) % kWindowSide;
    return x + kWindowSide * y;
}

SectorStreamer::SectorStreamer(SectorSource& source, SectorSink& sink)
    : source_(source), sink_(sink) {}

void SectorStreamer::reset() {
    slots_ = {};
    hasCenter_ = false;
    stats_.resident = 0;
}

void SectorStreamer::update(vec3 cameraPosition) {
    ++stats_.totalUpdates;
    stats_.uploadedThisFrame = 0;
    stats_.clearedThisFrame = 0;
    const ivec2 center = sectorOfPoint(source_.settings(), source_.grid(), vec2(cameraPosition));
    if (hasCenter_ && center == center_) return;
    center_ = center;
    hasCenter_ = true;

    const bake::SectorGrid& grid = source_.grid();
    const int half = kWindowSide / 2;
    for (int dy = -half; dy <= half; ++dy) {
        for (int dx = -half; dx <= half; ++dx) {
            const ivec2 sector = center + ivec2(dx, dy);
            Slot& slot = slots_[size_t(slotOfSector(sector))];
            if (slot.state != SlotState::Unassigned && slot.sector == sector) continue;
            const bool inGrid = sector.x >= 0 && sector.y >= 0 &&
                                sector.x < int(grid.sectorsX) && sector.y < int(grid.sectorsY);
            const int entry = inGrid ? source_.find(sector) : -1;
            if (slot.state == SlotState::Loaded) --stats_.resident;
            slot.sector = sector;
            if (entry < 0) {
                slot.state = SlotState::Empty;
                sink_.clearSlot(slotOfSector(sector));
                ++stats_.clearedThisFrame;
                continue;
            }
            bake::Sector data = source_.read(entry);
            ++stats_.totalReads;
            sink_.uploadSector(slotOfSector(sector), data);
            slot.state = SlotState::Loaded;
            ++stats_.resident;
            ++stats_.uploadedThisFrame;
        }
    }
}

} // namespace meridian::runtime
