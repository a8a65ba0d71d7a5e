// Sector streaming: a camera path across a world loads and drops the right sectors, reads each
// sector once while it stays resident, and reads nothing while the camera stays in its sector.
#include "runtime/streamer.h"
#include "runtime/world_runtime.h"

#include "support/cli.h"

#include <gtest/gtest.h>

#include <map>
#include <set>

using namespace meridian;
using namespace meridian::runtime;

namespace {

// A bake of 8 x 6 sectors (N = 4 probes of 2 m: sectors of 8 m) storing every sector except a
// few, so that missing sectors inside the grid are exercised too.
std::shared_ptr<probes::Bake> makeBake() {
    auto b = std::make_shared<probes::Bake>();
    b->settings.sectorProbes = 4;
    b->settings.spacing = 2.0f;
    b->grid.origin = vec2(-20.0f, -10.0f);
    b->grid.sectorsX = 8;
    b->grid.sectorsY = 6;
    const uint32_t n = b->settings.sectorProbes;
    for (int j = 0; j < 6; ++j)
        for (int i = 0; i < 8; ++i) {
            if ((i == 3 && j == 2) || (i == 6 && j == 0) || (i == 0 && j == 5)) continue;
            probes::Sector s;
            s.index = ivec2(i, j);
            s.texture.assign(probes::sectorTextureBytes(n, b->timeCount()), uint8_t(10 * i + j));
            s.probes.resize(size_t(n) * n);
            s.scales.assign(size_t(n) * n, 1.0f);
            for (auto& p : s.probes) {
                p.state = probes::ProbeState::Baked;
                p.z = 1.5f;
            }
            b->sectors.push_back(std::move(s));
        }
    return b;
}

// Counts reads per sector.
class CountingSource final : public SectorSource {
  public:
    explicit CountingSource(std::shared_ptr<const probes::Bake> b) : bake_(std::move(b)) {}
    const probes::BakeSettings& settings() const override { return bake_->settings; }
    const probes::SectorGrid& grid() const override { return bake_->grid; }
    const WorldIdentity& world() const override { return bake_->world; }
    const GeoLocation& location() const override { return bake_->location; }
    const std::vector<probes::BakedLight>& lights() const override { return bake_->lights; }
    int find(ivec2 sector) const override { return bake_->findSector(sector); }
    probes::Sector read(int entry) override {
        const probes::Sector& s = bake_->sectors[size_t(entry)];
        ++reads[{s.index.x, s.index.y}];
        return s;
    }
    probes::WorldMaps maps() const override { return bake_->maps; }
    std::map<std::pair<int, int>, int> reads;

  private:
    std::shared_ptr<const probes::Bake> bake_;
};

// Models the GPU atlas: what each slot holds.
class RecordingSink final : public SectorSink {
  public:
    void uploadSector(int slot, const probes::Sector& sector) override {
        ASSERT_GE(slot, 0);
        ASSERT_LT(slot, kWindowSlots);
        EXPECT_EQ(slot, slotOfSector(sector.index)) << "sector placed outside its toroidal slot";
        // Reading a sector again while it is still in the atlas is the bug the streamer must not
        // have.
        for (int s = 0; s < kWindowSlots; ++s)
            if (s != slot && held[s].has_value()) {
                EXPECT_FALSE(*held[s] == sector.index)
                    << "sector (" << sector.index.x << ", " << sector.index.y
                    << ") uploaded while resident in slot " << s;
            }
        if (held[slot].has_value()) {
            EXPECT_FALSE(*held[slot] == sector.index) << "sector re-uploaded into its own slot";
        }
        held[slot] = sector.index;
        firstByte[slot] = sector.texture.empty() ? 0 : sector.texture[0];
        ++uploads;
    }
    void clearSlot(int slot) override {
        held[slot].reset();
        ++clears;
    }
    std::array<std::optional<ivec2>, kWindowSlots> held;
    std::array<int, kWindowSlots> firstByte{};
    int uploads = 0;
    int clears = 0;
};

// The sectors that must be resident for a camera at xy.
std::set<std::pair<int, int>> expectedResident(const probes::Bake& b, vec2 xy) {
    ivec2 c = sectorOfPoint(b.settings, b.grid, xy);
    std::set<std::pair<int, int>> out;
    for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
            ivec2 s = c + ivec2(dx, dy);
            if (b.findSector(s) >= 0) out.insert({s.x, s.y});
        }
    return out;
}

std::set<std::pair<int, int>> heldSet(const RecordingSink& sink) {
    std::set<std::pair<int, int>> out;
    for (const auto& h : sink.held)
        if (h) out.insert({h->x, h->y});
    return out;
}

} // namespace

TEST(Streamer, SectorOfPointAndToroidalSlots) {
    auto b = makeBake();
    EXPECT_EQ(sectorOfPoint(b->settings, b->grid, vec2(-20.0f, -10.0f)), ivec2(0, 0));
    EXPECT_EQ(sectorOfPoint(b->settings, b->grid, vec2(-12.01f, -2.0f)), ivec2(0, 1));
    EXPECT_EQ(sectorOfPoint(b->settings, b->grid, vec2(-20.5f, -10.5f)), ivec2(-1, -1));
    // 25 consecutive sectors in a 5 x 5 block map to 25 distinct slots, wherever the block is.
    for (ivec2 base : {ivec2(0, 0), ivec2(-7, 3), ivec2(12, -13)}) {
        std::set<int> slots;
        for (int y = 0; y < 5; ++y)
            for (int x = 0; x < 5; ++x) slots.insert(slotOfSector(base + ivec2(x, y)));
        EXPECT_EQ(slots.size(), 25u);
    }
    EXPECT_EQ(slotOfSector(ivec2(-1, 0)), 4);
    EXPECT_EQ(slotOfSector(ivec2(0, -1)), 20);
}

TEST(Streamer, CameraPathLoadsAndDropsTheRightSectors) {
    auto b = makeBake();
    CountingSource source(b);
    RecordingSink sink;
    SectorStreamer streamer(source, sink, StreamerSettings{0}); // every entering sector at once

    // East along a row, north-east diagonally, then back west past the grid's edge, in steps of
    // 0.7 m (several frames per sector), starting outside the grid.
    std::vector<vec2> path;
    for (float x = -40.0f; x <= 60.0f; x += 0.7f) path.push_back({x, 2.0f});
    for (float t = 0.0f; t <= 30.0f; t += 0.7f) path.push_back({60.0f - t * 0.3f, 2.0f + t});
    for (float x = 51.0f; x >= -45.0f; x -= 0.7f) path.push_back({x, 32.0f});

    ivec2 lastCenter(1 << 20);
    uint64_t lastReads = 0;
    int centreChanges = 0;
    for (vec2 xy : path) {
        streamer.update(vec3(xy, 30.0f));
        ivec2 c = sectorOfPoint(b->settings, b->grid, xy);
        const auto expected = expectedResident(*b, xy);
        ASSERT_EQ(heldSet(sink), expected) << "at " << xy.x << ", " << xy.y;
        EXPECT_EQ(streamer.stats().resident, int(expected.size()));
        EXPECT_EQ(streamer.centerSector(), c);
        for (const Slot& slot : streamer.slots()) {
            // Every slot stands for a sector of the current window.
            ASSERT_NE(slot.state, SlotState::Unassigned);
            EXPECT_LE(std::abs(slot.sector.x - c.x), 2);
            EXPECT_LE(std::abs(slot.sector.y - c.y), 2);
            EXPECT_EQ(slot.state == SlotState::Loaded, b->findSector(slot.sector) >= 0);
        }
        // The data in each slot is that sector's data (first byte encodes (i, j)).
        for (int s = 0; s < kWindowSlots; ++s)
            if (sink.held[s]) {
                EXPECT_EQ(sink.firstByte[s], 10 * sink.held[s]->x + sink.held[s]->y);
            }
        if (c == lastCenter) {
            EXPECT_EQ(streamer.stats().totalReads, lastReads) << "read while in the same sector";
            EXPECT_EQ(streamer.stats().uploadedThisFrame, 0);
        } else {
            ++centreChanges;
        }
        lastCenter = c;
        lastReads = streamer.stats().totalReads;
    }
    EXPECT_GT(centreChanges, 20);
    // Every stored sector the path came near was read, and none more often than it entered the
    // window: along this path each sector enters at most twice (outbound row, return row).
    for (const auto& [sector, count] : source.reads) EXPECT_LE(count, 2);
    EXPECT_EQ(streamer.stats().totalReads, uint64_t(sink.uploads));
}

TEST(Streamer, OneSectorStepUploadsOnlyTheEnteringColumn) {
    auto b = makeBake();
    CountingSource source(b);
    RecordingSink sink;
    SectorStreamer streamer(source, sink, StreamerSettings{0});
    // Centre (3, 3): window i in 1..5, j in 1..5; (3, 2) is missing from the bake.
    streamer.update(vec3(-20.0f + 3.5f * 8.0f, -10.0f + 3.5f * 8.0f, 0.0f));
    EXPECT_EQ(streamer.stats().uploadedThisFrame, 24);
    EXPECT_EQ(streamer.stats().clearedThisFrame, 1);
    // One sector east: column i = 6 enters (j 1..5, all stored), column i = 1 leaves.
    streamer.update(vec3(-20.0f + 4.5f * 8.0f, -10.0f + 3.5f * 8.0f, 0.0f));
    EXPECT_EQ(streamer.stats().uploadedThisFrame, 5);
    EXPECT_EQ(streamer.stats().clearedThisFrame, 0);
    for (int j = 1; j <= 5; ++j) EXPECT_EQ((source.reads[{6, j}]), 1);
    EXPECT_EQ(streamer.stats().totalReads, 29u);
    // Many frames inside the same sector: nothing is read.
    for (int k = 0; k < 100; ++k)
        streamer.update(vec3(-20.0f + 4.1f * 8.0f + 0.07f * float(k), 18.0f, 0.0f));
    EXPECT_EQ(streamer.stats().totalReads, 29u);
    EXPECT_EQ(streamer.stats().totalUpdates, 102u);
}

TEST(Streamer, BudgetedStreamingReadsOneSectorPerFrameNearestFirst) {
    auto b = makeBake();
    CountingSource source(b);
    RecordingSink sink;
    SectorStreamer streamer(source, sink); // default: 1 read per update after a step
    const float s = 8.0f;
    // The first update loads the whole window at once (24 stored + the missing (3, 2)).
    streamer.update(vec3(-20.0f + 3.5f * s, -10.0f + 3.5f * s, 0.0f));
    EXPECT_EQ(streamer.stats().uploadedThisFrame, 24);
    EXPECT_EQ(streamer.stats().pending, 0);
    // One step east brings column i = 6 (5 stored sectors), read one per frame, the nearest
    // (6, 3) first.
    streamer.update(vec3(-20.0f + 4.5f * s, -10.0f + 3.5f * s, 0.0f));
    EXPECT_EQ(streamer.stats().uploadedThisFrame, 1);
    EXPECT_EQ(streamer.stats().pending, 4);
    EXPECT_EQ((source.reads[{6, 3}]), 1);
    EXPECT_EQ(streamer.stats().resident, 20);
    const Slot& waiting = streamer.slots()[size_t(slotOfSector(ivec2(6, 5)))];
    EXPECT_EQ(waiting.state, SlotState::Empty);
    EXPECT_TRUE(waiting.pending);
    for (int k = 0; k < 4; ++k) {
        streamer.update(vec3(-20.0f + 4.6f * s, -10.0f + 3.5f * s, 0.0f));
        EXPECT_EQ(streamer.stats().uploadedThisFrame, 1);
    }
    EXPECT_EQ(streamer.stats().pending, 0);
    EXPECT_EQ(streamer.stats().resident, 24);
    EXPECT_EQ(heldSet(sink), expectedResident(*b, vec2(-20.0f + 4.6f * s, -10.0f + 3.5f * s)));
    for (int j = 1; j <= 5; ++j) EXPECT_EQ((source.reads[{6, j}]), 1);
    // Settled: nothing more is read.
    const uint64_t reads = streamer.stats().totalReads;
    streamer.update(vec3(-20.0f + 4.7f * s, -10.0f + 3.5f * s, 0.0f));
    EXPECT_EQ(streamer.stats().totalReads, reads);
    // A jump of more than one sector reloads the window in one update.
    streamer.update(vec3(-20.0f + 1.5f * s, -10.0f + 1.5f * s, 0.0f));
    EXPECT_EQ(streamer.stats().pending, 0);
    EXPECT_EQ(heldSet(sink), expectedResident(*b, vec2(-20.0f + 1.5f * s, -10.0f + 1.5f * s)));
}

TEST(Streamer, OutsideTheGridEverythingIsEmpty) {
    auto b = makeBake();
    CountingSource source(b);
    RecordingSink sink;
    SectorStreamer streamer(source, sink);
    streamer.update(vec3(5000.0f, -3000.0f, 0.0f));
    EXPECT_EQ(streamer.stats().resident, 0);
    EXPECT_EQ(streamer.stats().totalReads, 0u);
    EXPECT_EQ(streamer.stats().clearedThisFrame, 25);
    for (const Slot& s : streamer.slots()) EXPECT_EQ(s.state, SlotState::Empty);
    // Teleporting back in loads the full window; reset() forgets it, so the same view reloads.
    streamer.update(vec3(0.0f, 5.0f, 0.0f));
    const int resident = streamer.stats().resident;
    EXPECT_EQ(resident, int(expectedResident(*b, vec2(0.0f, 5.0f)).size()));
    streamer.reset();
    sink.held = {};
    streamer.update(vec3(0.0f, 5.0f, 0.0f));
    EXPECT_EQ(streamer.stats().uploadedThisFrame, resident);
}

TEST(Streamer, StreamsFromABakeFile) {
    auto b = makeBake();
    auto dir = test::testOutDir("Streamer.StreamsFromABakeFile");
    const auto path = dir / "grid.mbake";
    probes::writeBake(path, *b);
    FileSectorSource source(path);
    RecordingSink sink;
    SectorStreamer streamer(source, sink);
    streamer.update(vec3(0.0f, 5.0f, 0.0f));
    EXPECT_EQ(heldSet(sink), expectedResident(*b, vec2(0.0f, 5.0f)));
    for (int s = 0; s < kWindowSlots; ++s)
        if (sink.held[s]) {
            EXPECT_EQ(sink.firstByte[s], 10 * sink.held[s]->x + sink.held[s]->y);
        }
}

TEST(WorldRuntime, TimeBlendAndConstants) {
    auto b = makeBake();
    MemorySectorSource source(b);
    RecordingSink sink;
    WorldRuntime runtime(source, sink);
    runtime.update(vec3(0.0f, 5.0f, 10.0f), 10.5, vec3(2.0f, 1.5f, 1.0f));
    // Baked at 0, 3, ..., 21: 10.5 h lies between 9 (index 3) and 12 (index 4), half way.
    EXPECT_EQ(runtime.timeBlend().lo, 3);
    EXPECT_EQ(runtime.timeBlend().hi, 4);
    EXPECT_NEAR(runtime.timeBlend().t, 0.5f, 1e-6f);
    const auto& c = runtime.constants();
    EXPECT_EQ(c.sizes.z, 3);
    EXPECT_EQ(c.sizes.w, 4);
    EXPECT_EQ(c.sizes.x, 4);
    EXPECT_EQ(c.sizes.y, 8);
    EXPECT_FLOAT_EQ(c.grid.w, 8.0f);
    EXPECT_FLOAT_EQ(c.light.x, 2.0f);
    // Slot tags match the streamer's slots.
    for (int s = 0; s < kWindowSlots; ++s) {
        EXPECT_EQ(c.slotTag[s].x, runtime.streamer().slots()[size_t(s)].sector.x);
        EXPECT_EQ(c.slotTag[s].z, int(runtime.streamer().slots()[size_t(s)].state));
    }
    // Through midnight: 22.5 h blends 21 (index 7) towards 0 (index 0), weight 0.5.
    runtime.update(vec3(0.0f, 5.0f, 10.0f), 22.5, vec3(1.0f));
    EXPECT_EQ(runtime.timeBlend().lo, 7);
    EXPECT_EQ(runtime.timeBlend().hi, 0);
    EXPECT_NEAR(runtime.timeBlend().t, 0.5f, 1e-6f);
    EXPECT_GE(runtime.stats().updateMs, 0.0);
}
