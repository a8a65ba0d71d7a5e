#include "tools/rebake.h"

#include "bake/maps.h"
#include "core/error.h"
#include "core/log.h"
#include "core/sun.h"

#include <algorithm>
#include <chrono>

namespace meridian::tools {

EditableSectorSource::EditableSectorSource(std::shared_ptr<const probes::Bake> bake)
    : bake_(std::move(bake)) {
    if (!bake_) fail("viewer: no bake to edit");
}

void EditableSectorSource::replaceSector(ivec2 index, const std::optional<probes::Sector>& data) {
    const probes::Bake& b = *bake_;
    const uint32_t n = b.settings.sectorProbes;
    if (data && (data->index != index ||
                 data->texture.size() != probes::sectorTextureBytes(n, b.timeCount()) ||
                 data->probes.size() != size_t(n) * n || data->scales.size() != size_t(n) * n))
        fail("viewer: rebaked sector ({}, {}) does not fit the bake ({} texture bytes, {} probes)",
             index.x, index.y, data->texture.size(), data->probes.size());
    const int at = b.findSector(index);
    if (at < 0 && !data) return;
    if (at >= 0 && data && b.sectors[size_t(at)].texture == data->texture &&
        b.sectors[size_t(at)].scales == data->scales &&
        std::equal(b.sectors[size_t(at)].probes.begin(), b.sectors[size_t(at)].probes.end(),
                   data->probes.begin(),
                   [](const probes::ProbeInfo& x, const probes::ProbeInfo& y) {
                       return x.z == y.z && x.state == y.state && x.linkDx == y.linkDx &&
                              x.linkDy == y.linkDy;
                   }))
        return; // same bytes: nothing to swap
    // Copy on write: the worker and earlier frames may still hold the old bake.
    auto next = std::make_shared<probes::Bake>(b);
    if (at >= 0 && data) {
        next->sectors[size_t(at)] = *data;
    } else if (at >= 0) {
        next->sectors.erase(next->sectors.begin() + at);
    } else {
        // Keep the (j, i) order the file format and findSector rely on.
        auto pos = std::lower_bound(next->sectors.begin(), next->sectors.end(), index,
                                    [](const probes::Sector& s, ivec2 k) {
                                        return s.index.y != k.y ? s.index.y < k.y : s.index.x < k.x;
                                    });
        next->sectors.insert(pos, *data);
    }
    bake_ = std::move(next);
    ++edits_;
}

bake::Region sectorRegion(const probes::Bake& bake, ivec2 sector) {
    const float size = bake.sectorSize();
    const vec2 min = bake.grid.origin + vec2(sector) * size;
    // Closed interval, but column centres lie half a spacing inside: no neighbour's column is in.
    return bake::Region{min, min + vec2(size)};
}

std::optional<probes::Sector> rebakeSector(const probes::Bake& bake, const bake::BakeScene& scene,
                                           ivec2 index, const bake::BakeRunOptions& run,
                                           bake::BakeStats* stats) {
    probes::Bake copy = bake;
    // Relit with the directions the rest of the bake has (its own when art-directed).
    bake::BakeScene lit = scene;
    lit.lightDirection = bake::lightDirections(bake.lights, bake.settings.times, bake.location);
    bake::BakeStats s = bake::updateBake(copy, lit, sectorRegion(bake, index), run);
    if (stats) *stats = s;
    const int at = copy.findSector(index);
    if (at < 0) return std::nullopt;
    return std::move(copy.sectors[size_t(at)]);
}

bake::BakeScene BakeInputs::scene() const {
    bake::BakeScene s;
    s.world = world.get();
    s.flat = flat.get();
    s.rays = rays.get();
    s.navmesh = navmesh.get();
    const GeoLocation where = location;
    s.lightDirection = [where](double hour) { return mainLight(where, hour).direction; };
    return s;
}

std::unique_ptr<BakeInputs> makeBakeInputs(std::shared_ptr<const World> world,
                                           const GeoLocation& location) {
    auto in = std::make_unique<BakeInputs>();
    in->world = std::move(world);
    in->flat = std::make_unique<FlatScene>(flatten(*in->world));
    in->rays = std::make_unique<scene::RayScene>(*in->flat, in->world.get());
    in->navmesh = std::make_unique<scene::NavMesh>(scene::NavMesh::build(*in->world));
    in->location = location;
    return in;
}

RebakeWorker::RebakeWorker(std::shared_ptr<const World> world, const GeoLocation& location,
                           int threads)
    : world_(std::move(world)), location_(location), threads_(threads) {
    thread_ = std::thread([this] { run(); });
}

RebakeWorker::~RebakeWorker() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stop_ = true;
        queue_.clear();
    }
    wake_.notify_all();
    thread_.join();
}

void RebakeWorker::request(std::shared_ptr<const probes::Bake> base, ivec2 sector) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        for (Job& j : queue_)
            if (j.sector == sector) {
                j.base = std::move(base); // the newest bake for a sector already waiting
                return;
            }
        queue_.push_back({std::move(base), sector});
    }
    wake_.notify_one();
}

std::optional<RebakeResult> RebakeWorker::poll() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (results_.empty()) return std::nullopt;
    RebakeResult r = std::move(results_.front());
    results_.pop_front();
    return r;
}

std::optional<RebakeResult> RebakeWorker::wait() {
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return !results_.empty() || (queue_.empty() && !running_); });
    if (results_.empty()) return std::nullopt;
    RebakeResult r = std::move(results_.front());
    results_.pop_front();
    return r;
}

size_t RebakeWorker::pending() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return queue_.size() + (running_ ? 1 : 0);
}

std::string RebakeWorker::status() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return status_;
}

void RebakeWorker::run() {
    for (;;) {
        Job job;
        {
            std::unique_lock<std::mutex> lock(mutex_);
            wake_.wait(lock, [this] { return stop_ || !queue_.empty(); });
            if (stop_) return;
            job = std::move(queue_.front());
            queue_.pop_front();
            running_ = true;
            status_ = inputs_ ? fmt::format("rebaking sector ({}, {})", job.sector.x, job.sector.y)
                              : "building the ray scene and navmesh";
        }
        RebakeResult result;
        result.sector = job.sector;
        const auto t0 = std::chrono::steady_clock::now();
        try {
            if (!inputs_) {
                inputs_ = makeBakeInputs(world_, location_);
                std::lock_guard<std::mutex> lock(mutex_);
                status_ = fmt::format("rebaking sector ({}, {})", job.sector.x, job.sector.y);
            }
            bake::BakeRunOptions run;
            run.threads = threads_;
            run.quiet = true;
            result.data = rebakeSector(*job.base, inputs_->scene(), job.sector, run);
            const int at = job.base->findSector(job.sector);
            result.changed = (at < 0) != !result.data ||
                             (at >= 0 && result.data &&
                              (job.base->sectors[size_t(at)].texture != result.data->texture ||
                               job.base->sectors[size_t(at)].scales != result.data->scales));
        } catch (const std::exception& e) {
            result.error = e.what();
            logWarn("viewer: rebaking sector ({}, {}) failed: {}", job.sector.x, job.sector.y,
                    e.what());
        }
        result.seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        {
            std::lock_guard<std::mutex> lock(mutex_);
            running_ = false;
            status_ = "idle";
            results_.push_back(std::move(result));
        }
        done_.notify_all();
    }
}

} // namespace meridian::tools
