// Background rebaking for the viewer (docs/viewer.md, "Background baking"): a worker thread
// rebakes one sector at a time with bake::updateBake on a copy of the bake, and the render thread
// swaps the new sector into the bake it streams from (EditableSectorSource) and re-uploads that
// one sector (SectorStreamer::reloadSector). The upload is recorded into the next frame's command
// buffer, so the frame after the swap shows the new probes and no frame shows none: no hitch.
//
// Threads: the worker owns its copy and the baking inputs (ray scene, navmesh), built on the
// worker the first time they are needed; the render thread only ever sees finished results
// (poll()), and only it touches the source, the streamer and the GPU.
#pragma once

#include "bake/baker.h"
#include "runtime/streamer.h"

#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

namespace meridian::tools {

// A bake in memory whose sectors the viewer replaces while the streamer reads from it.
class EditableSectorSource final : public runtime::SectorSource {
  public:
    explicit EditableSectorSource(std::shared_ptr<const probes::Bake> bake);
    const probes::BakeSettings& settings() const override { return bake_->settings; }
    const probes::SectorGrid& grid() const override { return bake_->grid; }
    const WorldIdentity& world() const override { return bake_->world; }
    const GeoLocation& location() const override { return bake_->location; }
    const std::vector<probes::BakedLight>& lights() const override { return bake_->lights; }
    int find(ivec2 sector) const override { return bake_->findSector(sector); }
    probes::Sector read(int entry) override { return bake_->sectors[size_t(entry)]; }
    probes::WorldMaps maps() const override { return bake_->maps; }

    const std::shared_ptr<const probes::Bake>& bake() const { return bake_; }
    // Stores `data` as sector `index` (nullopt: the sector no longer holds probes), copy on
    // write: earlier bake() pointers keep the old bake. Throws Error when `data` is not sized for
    // the bake's settings or names another sector.
    void replaceSector(ivec2 index, const std::optional<probes::Sector>& data);
    uint64_t edits() const { return edits_; } // replaceSector calls that changed bytes

  private:
    std::shared_ptr<const probes::Bake> bake_;
    uint64_t edits_ = 0;
};

// The XY rectangle of sector (i, j): exactly its probe columns' centres (bake/bakefile.h).
bake::Region sectorRegion(const probes::Bake& bake, ivec2 sector);

// Sector `index` of `bake` with the probes of its region rebaked against `scene` (updateBake on
// a copy); nullopt when the rebaked sector holds no probe.
std::optional<probes::Sector> rebakeSector(const probes::Bake& bake, const bake::BakeScene& scene,
                                           ivec2 index, const bake::BakeRunOptions& run,
                                           bake::BakeStats* stats = nullptr);

// What updateBake reads, built once from the world: flattened triangles, Embree scene, navmesh.
struct BakeInputs {
    std::shared_ptr<const World> world;
    std::unique_ptr<FlatScene> flat; // on the heap: the ray scene points into it
    std::unique_ptr<scene::RayScene> rays;
    std::unique_ptr<scene::NavMesh> navmesh;
    GeoLocation location; // the bake's: its light directions
    bake::BakeScene scene() const;
};
std::unique_ptr<BakeInputs> makeBakeInputs(std::shared_ptr<const World> world,
                                           const GeoLocation& location);

struct RebakeResult {
    ivec2 sector{0};
    std::optional<probes::Sector> data; // nullopt: the sector holds no probe now
    bool changed = false;               // differs from the bake the job started from
    double seconds = 0.0;
    std::string error; // non-empty: the job failed (data is then meaningless)
};

class RebakeWorker {
  public:
    // `threads` for oneTBB inside updateBake (the viewer keeps one core for rendering).
    RebakeWorker(std::shared_ptr<const World> world, const GeoLocation& location, int threads = 1);
    ~RebakeWorker(); // finishes the running job, drops queued ones, joins
    RebakeWorker(const RebakeWorker&) = delete;
    RebakeWorker& operator=(const RebakeWorker&) = delete;

    // Queues a rebake of `sector` against `base` (the bake as the render thread has it now). A
    // sector already queued is not queued twice.
    void request(std::shared_ptr<const probes::Bake> base, ivec2 sector);
    // A finished job, if any (never blocks).
    std::optional<RebakeResult> poll();
    // Blocks for the next finished job (tests); nullopt when nothing is queued or running.
    std::optional<RebakeResult> wait();
    // Queued + running jobs.
    size_t pending() const;
    // "idle", "building the ray scene and navmesh", "rebaking sector (1, 2)".
    std::string status() const;

  private:
    struct Job {
        std::shared_ptr<const probes::Bake> base;
        ivec2 sector;
    };
    void run();

    std::shared_ptr<const World> world_;
    GeoLocation location_;
    int threads_;
    std::unique_ptr<BakeInputs> inputs_; // worker thread only
    mutable std::mutex mutex_;
    std::condition_variable wake_, done_;
    std::deque<Job> queue_;
    std::deque<RebakeResult> results_;
    bool running_ = false;
    bool stop_ = false;
    std::string status_ = "idle";
    std::thread thread_;
};

} // namespace meridian::tools
