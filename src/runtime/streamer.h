// Sector streaming: keeps the 5 x 5 sectors around the camera resident in 25 GPU slots, uploading a
// sector only when the camera moves into a new sector (docs/renderer.md, "Streaming").
//
// Slots are addressed toroidally, as a clipmap is: sector (i, j) lives in slot
// (i mod 5) + 5 * (j mod 5) (shaders/shared/probe_gi.h probeSlotOfSector). When the camera crosses
// into a neighbouring sector, the 5 sectors that leave the window free exactly the 5 slots that
// the entering ones need; the other 20 stay where they are and are neither read nor uploaded again.
// The shader finds a sector's slot by the same formula and checks the slot's tag (the sector it
// holds), so no indirection table has to be rebuilt on the GPU.
//
// Sectors outside the bake's grid or not stored in the bake (no probes) are "empty": their slot is
// cleared once (tagged empty), and the shader treats them as having no probes.
#pragma once

#include "core/math.h"
#include "probes/bakefile.h"
#include "shaders/shared/probe_gi.h"

#include <array>
#include <cstdint>
#include <memory>

namespace meridian::runtime {

inline constexpr int kWindowSide = 5;
inline constexpr int kWindowSlots = kWindowSide * kWindowSide;

// Where the streamer gets sectors: the bake file on disk (reads on demand) or a bake in memory.
class SectorSource {
  public:
    virtual ~SectorSource() = default;
    virtual const probes::BakeSettings& settings() const = 0;
    virtual const probes::SectorGrid& grid() const = 0;
    // The world the bake belongs to and the place and date its main light was computed for.
    virtual const WorldIdentity& world() const = 0;
    virtual const GeoLocation& location() const = 0;
    // The main light of each baked time (LITE; empty for a bake in memory that has none yet).
    virtual const std::vector<probes::BakedLight>& lights() const = 0;
    // Index of the stored sector (i, j), or -1 when the bake does not store it.
    virtual int find(ivec2 sector) const = 0;
    // Reads stored sector `entry` (an index find() returned). Counted by the streamer's stats.
    virtual probes::Sector read(int entry) = 0;
    // The bake's world maps (world AO, rain occlusion), read once when a renderer is made.
    virtual probes::WorldMaps maps() const = 0;
};

// Streams from a .mbake file: the header is read once, each sector's bytes when it is needed
// (bakefile.h BakeReader, CRC checked).
class FileSectorSource final : public SectorSource {
  public:
    explicit FileSectorSource(const std::filesystem::path& path) : reader_(path) {}
    const probes::BakeSettings& settings() const override { return reader_.header().settings; }
    const probes::SectorGrid& grid() const override { return reader_.header().grid; }
    const WorldIdentity& world() const override { return reader_.header().world; }
    const GeoLocation& location() const override { return reader_.header().location; }
    const std::vector<probes::BakedLight>& lights() const override {
        return reader_.header().lights;
    }
    int find(ivec2 sector) const override { return reader_.header().findSector(sector); }
    probes::Sector read(int entry) override { return reader_.readSector(size_t(entry)); }
    probes::WorldMaps maps() const override { return reader_.readMaps(); }
    const probes::BakeHeader& header() const { return reader_.header(); }

  private:
    probes::BakeReader reader_;
};

// Serves sectors from a bake already in memory (tests, and `demo` right after baking).
class MemorySectorSource final : public SectorSource {
  public:
    explicit MemorySectorSource(std::shared_ptr<const probes::Bake> bake)
        : bake_(std::move(bake)) {}
    const probes::BakeSettings& settings() const override { return bake_->settings; }
    const probes::SectorGrid& grid() const override { return bake_->grid; }
    const WorldIdentity& world() const override { return bake_->world; }
    const GeoLocation& location() const override { return bake_->location; }
    const std::vector<probes::BakedLight>& lights() const override { return bake_->lights; }
    int find(ivec2 sector) const override { return bake_->findSector(sector); }
    probes::Sector read(int entry) override { return bake_->sectors[size_t(entry)]; }
    probes::WorldMaps maps() const override { return bake_->maps; }

  private:
    std::shared_ptr<const probes::Bake> bake_;
};

// Where the streamer puts sectors: the renderer's probe atlas (render/probe_atlas.h), or a
// recorder in tests.
class SectorSink {
  public:
    virtual ~SectorSink() = default;
    // Copy `sector`'s texture and probe records into slot `slot` (0..24).
    virtual void uploadSector(int slot, const probes::Sector& sector) = 0;
    // Slot `slot` now stands for a sector without probes.
    virtual void clearSlot(int slot) = 0;
};

enum class SlotState : uint8_t {
    Unassigned = 0, // never used yet
    Empty = 1,      // stands for `sector`, which has no probes (outside the grid or not stored),
                    // or whose data is still waiting to be read (Slot::pending)
    Loaded = 2,     // holds `sector`'s data
};

struct Slot {
    ivec2 sector{0};
    SlotState state = SlotState::Unassigned;
    bool pending = false; // stored sector not read yet (the shader sees the slot as empty)
};

struct StreamerSettings {
    // Sectors read per update() when the camera steps into a neighbouring sector; the rest wait
    // for the next frames, nearest first. Entering sectors lie 2 sectors from the camera, where
    // probe GI has already faded to neutral (render/probe_gi.h), so the wait is invisible and the
    // per-frame cost stays flat. 0 = no limit. A first update or a jump of more than one sector
    // loads the whole window at once.
    int maxReadsPerUpdate = 1;
};

struct StreamerStats {
    int resident = 0;          // slots holding a stored sector
    int uploadedThisFrame = 0; // sectors read and uploaded by the last update()
    int clearedThisFrame = 0;  // slots that now stand for a sector without probes
    int pending = 0;           // stored sectors of the window still to be read
    uint64_t totalReads = 0;   // sectors read from the source since creation
    uint64_t totalUpdates = 0; // update() calls
};

// Sector (i, j) of the grid containing world point xy (may be outside the grid).
ivec2 sectorOfPoint(const probes::BakeSettings& settings, const probes::SectorGrid& grid, vec2 xy);
// Toroidal slot of a sector: (i mod 5) + 5 (j mod 5), mod taken non-negative — the very function
// the lighting shader uses to find a sector (shaders/shared/probe_gi.h probeSlotOfSector).
inline int slotOfSector(ivec2 sector) {
    return shared::probeSlotOfSector(sector);
}
static_assert(kWindowSide == shared::kProbeWindowSide && kWindowSlots == shared::kProbeWindowSlots);

class SectorStreamer {
  public:
    SectorStreamer(SectorSource& source, SectorSink& sink, StreamerSettings settings = {});

    // Once per frame. Cheap when the camera stays in its sector and nothing is pending (one
    // comparison); otherwise reads and uploads sectors that entered the window (all of them on a
    // first update or a jump, else at most settings.maxReadsPerUpdate, nearest first).
    void update(vec3 cameraPosition);

    // Drops everything: the next update() refills all 25 slots (e.g. after a device loss).
    void reset();

    // The source's data for `sector` changed (the viewer's background rebake swapped it in): if
    // the window holds that sector, reads it again now and uploads it (or clears the slot when
    // the source no longer stores it), so the next frame shows the new data with no frame
    // without probes in between. Returns whether a slot was touched.
    bool reloadSector(ivec2 sector);

    ivec2 centerSector() const { return center_; }
    bool hasCenter() const { return hasCenter_; }
    const std::array<Slot, kWindowSlots>& slots() const { return slots_; }
    const StreamerStats& stats() const { return stats_; }
    SectorSource& source() { return source_; }

  private:
    void loadSlot(Slot& slot, int entry);

    SectorSource& source_;
    SectorSink& sink_;
    StreamerSettings settings_;
    std::array<Slot, kWindowSlots> slots_{};
    ivec2 center_{0};
    bool hasCenter_ = false;
    StreamerStats stats_;
};

} // namespace meridian::runtime
