// The bake pipeline (docs/baker.md): placement, then per batch of whole sectors capture ->
// shadow maps -> relight -> projection, then neighbour replacement of collided probes and packing.
// A shard (docs/baker.md, "Shards") bakes the probes of its sectors only, with the same stages.
#include "bake/baker.h"

#include "bake/maps.h"
#include "bake/stages.h"
#include "core/error.h"
#include "core/progress.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>

namespace meridian::bake {

using namespace detail;

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Memory for one batch of captured probes (capture + shade arrays), in bytes.
constexpr size_t kBatchBudgetBytes = size_t(256) << 20;

// What the per-probe stages give for a list of placed probes.
struct ProbeResults {
    std::vector<ProbeIrradiance> irradiance; // [probe * T + t]
    std::vector<ProbeIrradiance> sky;        // [probe]
    std::vector<uint8_t> collided;           // per probe
    // BakeRunOptions::keepOneBounce: what a one-bounce bake of the same capture gives (empty
    // otherwise).
    std::vector<ProbeIrradiance> irradiance1; // [probe * T + t]
    std::vector<ProbeIrradiance> sky1;        // [probe]
};

ivec2 sectorOfColumn(ivec2 column, int n) {
    return ivec2(column.x / n, column.y / n); // columns are >= 0
}

bool sectorLess(ivec2 a, ivec2 b) {
    return a.y != b.y ? a.y < b.y : a.x < b.x;
}

// Probes per batch within kBatchBudgetBytes: capture (texel, hit, continuation), shade of both
// per time, projection products.
size_t batchProbeLimit(uint32_t texelsPerProbe, size_t times) {
    const size_t perProbeBytes =
        size_t(texelsPerProbe) *
        (sizeof(uint32_t) + 6 * sizeof(vec3) + 1 + 2 * times * sizeof(float) + 78 * sizeof(float));
    return std::max<size_t>(1, kBatchBudgetBytes / perProbeBytes);
}

// Probes grouped by sector (sectors in (j, i) order) and cut into batches of whole sectors up to
// the memory budget (at least one sector each).
struct BatchPlan {
    struct Range {
        size_t first = 0, end = 0; // sectors [first, end)
    };
    std::vector<std::vector<uint32_t>> sectorProbes;
    std::vector<Range> batches;
};

BatchPlan planBatches(const std::vector<PlacedProbe>& probes, int n, size_t batchProbes) {
    BatchPlan plan;
    std::map<std::pair<int, int>, std::vector<uint32_t>> bySector;
    for (uint32_t i = 0; i < probes.size(); ++i) {
        ivec2 s = sectorOfColumn(probes[i].column, n);
        bySector[{s.y, s.x}].push_back(i);
    }
    for (auto& [key, list] : bySector) plan.sectorProbes.push_back(std::move(list));
    const auto& sp = plan.sectorProbes;
    for (size_t next = 0; next < sp.size();) {
        BatchPlan::Range br{next, next};
        size_t count = 0;
        while (br.end < sp.size() && (count == 0 || count + sp[br.end].size() <= batchProbes))
            count += sp[br.end++].size();
        plan.batches.push_back(br);
        next = br.end;
    }
    return plan;
}

// For one time's shadow lattice: each tile that a batch's probes could see (their positions
// widened by `reach`, a superset of their hits), mapped to the last batch that needs it, so that
// the tile is dropped after that batch.
using TileUse = std::map<std::pair<int64_t, int64_t>, size_t>;

TileUse planTileUse(const ShadowTiles& tiles, const BatchPlan& plan,
                    const std::vector<PlacedProbe>& probes, float reach) {
    TileUse lastUse;
    for (size_t bi = 0; bi < plan.batches.size(); ++bi) {
        Aabb box;
        for (size_t s = plan.batches[bi].first; s < plan.batches[bi].end; ++s)
            for (uint32_t i : plan.sectorProbes[s]) box.extend(probes[i].position);
        box.min -= vec3(reach);
        box.max += vec3(reach);
        const ShadowTiles::Rect r = tiles.cover(box);
        if (r.texels() > kMaxShadowMapTexels * 4) continue; // such maps are traced directly
        for (int64_t ty = ShadowTiles::tileOf(r.y0); ty <= ShadowTiles::tileOf(r.y1 - 1); ++ty)
            for (int64_t tx = ShadowTiles::tileOf(r.x0); tx <= ShadowTiles::tileOf(r.x1 - 1); ++tx)
                lastUse[{tx, ty}] = bi;
    }
    return lastUse;
}

// Capture, shadow maps, relight and projection for a list of probes, batch by batch of whole
// sectors. One shared tile lattice per time; a tile is dropped after the last batch that needs it.
class ProbeBaker {
  public:
    ProbeBaker(const BakeScene& scene, const BakeSettings& settings,
               const std::vector<PlacedProbe>& probes, uint32_t bounces, BakeStats& stats,
               ShadingDevice* device, bool keepOneBounce)
        : scene_(scene), settings_(settings), probes_(probes), bounces_(bounces), stats_(stats),
          cube_(makeCubeLayout(settings.faceResolution, basisProjection(settings.basis))),
          times_(settings.times.size()), device_(device), keepOne_(keepOneBounce) {
        tpp_ = cube_.texelCount();
        collisionLimit_ = kCollisionBackfaceFraction * 4.0f * kPi;
        lights_.resize(times_);
        for (size_t t = 0; t < times_; ++t)
            lights_[t] = bakeLightDirection(scene, settings.times[t]);
        plan_ = planBatches(probes, int(settings.sectorProbes), batchProbeLimit(tpp_, times_));
        // Hits lie within the capture distance of a probe, their continuations within twice.
        const float reach = (bounces >= 2 ? 2.0f : 1.0f) * settings.captureDistance + 1.0f;
        const std::shared_ptr<const TriangleGrid> grid = makeTriangleGrid(scene.rays->scene());
        for (size_t t = 0; t < times_; ++t) {
            tiles_.push_back(std::make_unique<ShadowTiles>(*scene.rays, scene.flat->bounds,
                                                           lights_[t], settings.shadowTexel, grid));
            lastUse_.push_back(planTileUse(*tiles_[t], plan_, probes, reach));
        }
        out_.irradiance.assign(probes.size() * times_, ProbeIrradiance{});
        out_.sky.assign(probes.size(), ProbeIrradiance{});
        out_.collided.assign(probes.size(), 0);
        if (keepOne_) {
            out_.irradiance1.assign(probes.size() * times_, ProbeIrradiance{});
            out_.sky1.assign(probes.size(), ProbeIrradiance{});
        }
    }

    ProbeResults run(bool quiet) {
        Progress progress("bake", probes_.size(), quiet);
        for (size_t bi = 0; bi < plan_.batches.size(); ++bi) progress.advance(bakeBatch(bi));
        progress.finish();
        return std::move(out_);
    }

  private:
    // Bakes batch `bi`; returns its probe count.
    size_t bakeBatch(size_t bi) {
        const BatchPlan::Range range = plan_.batches[bi];
        std::vector<PlacedProbe> list;
        std::vector<uint32_t> index, probeSector;
        for (size_t s = range.first; s < range.end; ++s)
            for (uint32_t i : plan_.sectorProbes[s]) {
                list.push_back(probes_[i]);
                index.push_back(i);
                probeSector.push_back(uint32_t(s - range.first));
            }

        auto t0 = Clock::now();
        captureProbes(scene_, settings_, bounces_, cube_, list, batch_);
        stats_.raysCapture += batch_.rays;
        stats_.capture += secondsSince(t0);

        t0 = Clock::now();
        const std::vector<std::vector<ShadowMap>> maps =
            shadowMaps(bi, sectorPoints(index, probeSector, range.end - range.first));
        stats_.shadows += secondsSince(t0);

        if (device_)
            shadeOnDevice(probeSector, maps);
        else
            shadeOnCpu(probeSector, maps);
        t0 = Clock::now();
        for (size_t p = 0; p < list.size(); ++p) {
            for (size_t t = 0; t < times_; ++t)
                out_.irradiance[index[p] * times_ + t] = projected_[p * times_ + t];
            out_.sky[index[p]] = projectedSky_[p];
            if (!keepOne_) continue;
            for (size_t t = 0; t < times_; ++t)
                out_.irradiance1[index[p] * times_ + t] = projected1_[p * times_ + t];
            out_.sky1[index[p]] = projectedSky1_[p];
        }
        stats_.projection += secondsSince(t0);
        return list.size();
    }

    // Relight and projection on the CPU.
    void shadeOnCpu(const std::vector<uint32_t>& probeSector,
                    const std::vector<std::vector<ShadowMap>>& maps) {
        auto t0 = Clock::now();
        relightProbes(settings_, bounces_, batch_, probeSector, maps, lights_, shade_, shadeNext_);
        stats_.relight += secondsSince(t0);
        t0 = Clock::now();
        projectProbes(settings_, bounces_, cube_, batch_, shade_, shadeNext_, projected_,
                      projectedSky_, oneBounceOut());
        stats_.projection += secondsSince(t0);
    }

    // The per-time relight and projection sums on the device, the rest of the projection here.
    void shadeOnDevice(const std::vector<uint32_t>& probeSector,
                       const std::vector<std::vector<ShadowMap>>& maps) {
        const ShadingJob job{&settings_,   bounces_, &cube_,   &batch_,
                             &probeSector, &maps,    &lights_, &rasters_};
        device_->relightAndSum(job, sums_, stats_.shadows, stats_.relight, stats_.projection);
        const auto t0 = Clock::now();
        finishProjection(settings_, bounces_, cube_, batch_, sums_, projected_, projectedSky_,
                         oneBounceOut());
        stats_.projection += secondsSince(t0);
    }

    OneBounceOut oneBounceOut() {
        return keepOne_ ? OneBounceOut{&projected1_, &projectedSky1_} : OneBounceOut{};
    }

    // The points each sector's shadow maps cover: its probes, their hits and (from 2 bounces on,
    // when the continuations are lit) the continuation points. Records which probes collided.
    std::vector<std::vector<vec3>> sectorPoints(const std::vector<uint32_t>& index,
                                                const std::vector<uint32_t>& probeSector,
                                                size_t sectors) {
        std::vector<std::vector<vec3>> points(sectors);
        for (size_t p = 0; p < index.size(); ++p) {
            const bool collided = batch_.backfaceSolidAngle[p] > collisionLimit_;
            out_.collided[index[p]] = collided;
            if (collided) continue; // its hits are inside geometry and never used
            std::vector<vec3>& pts = points[probeSector[p]];
            pts.push_back(probes_[index[p]].position);
            const size_t base = p * tpp_;
            pts.insert(pts.end(), batch_.position.begin() + long(base),
                       batch_.position.begin() + long(base + batch_.hitCount[p]));
            if (bounces_ >= 2)
                for (size_t k = base; k < base + batch_.hitCount[p]; ++k)
                    if (batch_.next[k] == kNextHit) pts.push_back(batch_.nextPosition[k]);
        }
        return points;
    }

    // One map per sector and time over `points`: assembled from the shared tiles, or traced
    // directly when it is too large for them. Then drops the tiles no later batch needs.
    std::vector<std::vector<ShadowMap>> shadowMaps(size_t bi,
                                                   const std::vector<std::vector<vec3>>& points) {
        const size_t sectors = points.size(), times = times_;
        std::vector<std::vector<ShadowMap>> maps(sectors, std::vector<ShadowMap>(times));
        std::vector<std::vector<ShadowTiles::Rect>> rects(times,
                                                          std::vector<ShadowTiles::Rect>(sectors));
        std::vector<uint8_t> direct(sectors * times, 0);
        const bool onDevice =
            device_ && device_->rendersShadows() && !tiles_.empty() && tiles_[0]->rasterized();
        rasters_.assign(onDevice ? times : 0, ShadowRaster{});
        for (size_t t = 0; t < times; ++t) {
            std::vector<ShadowTiles::Rect> wanted;
            for (size_t s = 0; s < sectors; ++s) {
                rects[t][s] = tiles_[t]->cover(points[s]);
                if (rects[t][s].texels() > kMaxShadowMapTexels)
                    direct[s * times + t] = 1;
                else
                    wanted.push_back(rects[t][s]);
            }
            if (onDevice) { // binned here, rendered and assembled by the device
                rasters_[t] = tiles_[t]->bin(ShadowTiles::tilesOf(wanted));
                stats_.raysShadow +=
                    uint64_t(rasters_[t].tiles.size()) * ShadowTiles::kTile * ShadowTiles::kTile;
            } else {
                stats_.raysShadow += tiles_[t]->ensure(wanted);
            }
        }
        std::vector<uint64_t> directRays(sectors * times, 0);
        tbb::parallel_for(size_t(0), sectors * times, [&](size_t m) {
            const size_t s = m / times, t = m % times;
            if (direct[m])
                directRays[m] = buildShadowMap(*scene_.rays, scene_.flat->bounds, lights_[t],
                                               settings_.shadowTexel, points[s], maps[s][t]);
            else if (onDevice)
                tiles_[t]->frame(rects[t][s], maps[s][t]);
            else
                tiles_[t]->assemble(rects[t][s], maps[s][t]);
        });
        for (uint64_t r : directRays) stats_.raysShadow += r;
        stats_.shadowMaps += sectors * times;
        uint64_t batchTexels = 0;
        for (const std::vector<ShadowMap>& sm : maps)
            for (const ShadowMap& m : sm) batchTexels += uint64_t(m.width) * m.height;
        stats_.shadowMapTexels += batchTexels;
        stats_.shadowMapPeakBytes =
            std::max(stats_.shadowMapPeakBytes, batchTexels * uint64_t(sizeof(float)));
        for (size_t t = 0; t < times; ++t)
            tiles_[t]->evict([&](int64_t tx, int64_t ty) {
                auto it = lastUse_[t].find({tx, ty});
                return it != lastUse_[t].end() && it->second > bi;
            });
        return maps;
    }

    const BakeScene& scene_;
    const BakeSettings& settings_;
    const std::vector<PlacedProbe>& probes_;
    const uint32_t bounces_;
    BakeStats& stats_;
    const CubeLayout cube_;
    const size_t times_;
    uint32_t tpp_ = 0;
    float collisionLimit_ = 0.0f;
    std::vector<vec3> lights_;
    BatchPlan plan_;
    std::vector<std::unique_ptr<ShadowTiles>> tiles_;
    std::vector<TileUse> lastUse_;
    ProbeResults out_;
    CaptureBatch batch_;
    std::vector<float> shade_, shadeNext_, sums_;
    std::vector<ShadowRaster> rasters_; // per time, when the device renders the lattice
    std::vector<ProbeIrradiance> projected_, projectedSky_, projected1_, projectedSky1_;
    ShadingDevice* device_ = nullptr;
    bool keepOne_ = false;
};

ProbeResults bakeProbes(const BakeScene& scene, const BakeSettings& settings,
                        const std::vector<PlacedProbe>& probes, uint32_t bounces, BakeStats& stats,
                        const BakeRunOptions& run) {
    return ProbeBaker(scene, settings, probes, bounces, stats, run.device, run.keepOneBounce)
        .run(run.quiet);
}

template <typename F>
void runWithThreads(int threads, BakeStats& stats, F&& f) {
    if (threads > 0) {
        tbb::task_arena arena(threads);
        stats.threads = arena.max_concurrency();
        arena.execute(f);
    } else {
        stats.threads = tbb::this_task_arena::max_concurrency();
        f();
    }
}

// A sector with no probe; with the sky-set arrays (SKYS) unless `withSky` is false (an update of
// a bake made without them).
Sector emptySector(ivec2 index, const BakeSettings& s, bool withSky = true) {
    Sector sec;
    sec.index = index;
    sec.texture.assign(sectorTextureBytes(s.sectorProbes, uint32_t(s.times.size())), 0);
    sec.probes.assign(size_t(s.sectorProbes) * s.sectorProbes, ProbeInfo{});
    sec.scales.assign(size_t(s.sectorProbes) * s.sectorProbes, 0.0f);
    if (withSky) {
        sec.skyScales.assign(size_t(s.sectorProbes) * s.sectorProbes, 0.0f);
        sec.skyTexture.assign(probes::skyTextureBytes(s.sectorProbes), 0);
    }
    return sec;
}

void clearProbe(Sector& sec, const BakeSettings& s, uint32_t u, uint32_t v) {
    const uint32_t n = s.sectorProbes;
    sec.probes[v * n + u] = ProbeInfo{};
    sec.scales[v * n + u] = 0.0f;
    for (uint32_t t = 0; t < s.times.size(); ++t)
        for (uint32_t c = 0; c < 3; ++c)
            std::fill_n(&sec.texture[sectorTexelOffset(n, u, v, c, t)], 4, uint8_t(0));
    encodeProbeSky(sec, n, u, v, ProbeIrradiance{}); // scale 0, zero texels (none: no-op)
}

void recordPlacement(const PlacementResult& placed, double seconds, BakeStats& stats) {
    stats.placement = seconds;
    stats.raysPlacement = placed.rays;
    stats.gridProbes = placed.gridProbes;
    stats.navmeshProbes = placed.navmeshProbes;
    stats.probes = placed.probes.size();
}

// Column (gx, gy) -> index into the placed probes, -1 where there is none or outside the grid.
class ColumnIndex {
  public:
    ColumnIndex(const SectorGrid& grid, int n, const std::vector<PlacedProbe>& probes)
        : cols_(int(grid.sectorsX) * n), rows_(int(grid.sectorsY) * n),
          at_(size_t(cols_) * size_t(rows_), -1) {
        for (size_t i = 0; i < probes.size(); ++i)
            at_[size_t(probes[i].column.y) * size_t(cols_) + size_t(probes[i].column.x)] =
                int32_t(i);
    }
    int32_t at(ivec2 c) const {
        if (c.x < 0 || c.y < 0 || c.x >= cols_ || c.y >= rows_) return -1;
        return at_[size_t(c.y) * size_t(cols_) + size_t(c.x)];
    }

  private:
    int cols_, rows_;
    std::vector<int32_t> at_;
};

// Which placed probes a bake computes: all of them, or a shard's (the probes of its sectors).
struct Selection {
    std::vector<PlacedProbe> probes; // the baked ones, in (gy, gx) order
    std::vector<int32_t> slot;       // per placed probe: index into `probes`, or -1
    std::vector<ivec2> sectors;      // a shard's sectors (stored or not), sorted by (j, i)
};

Selection selectProbes(const BakeSettings& settings, const Bake& bake,
                       const std::vector<PlacedProbe>& placed,
                       const std::optional<ShardSpec>& shard, const std::vector<uint32_t>& owner) {
    Selection sel;
    sel.slot.assign(placed.size(), -1);
    const int n = int(settings.sectorProbes);
    for (size_t i = 0; i < placed.size(); ++i) {
        const ivec2 s = sectorOfColumn(placed[i].column, n);
        if (shard && owner[size_t(s.y) * bake.grid.sectorsX + size_t(s.x)] != shard->index)
            continue;
        sel.slot[i] = int32_t(sel.probes.size());
        sel.probes.push_back(placed[i]);
    }
    if (shard)
        for (uint32_t j = 0; j < bake.grid.sectorsY; ++j)
            for (uint32_t i = 0; i < bake.grid.sectorsX; ++i)
                if (owner[size_t(j) * bake.grid.sectorsX + i] == shard->index)
                    sel.sectors.push_back(ivec2(int(i), int(j)));
    return sel;
}

// Per placed probe: 1 collided, 0 not, -1 not captured. The baked probes' come from their
// capture; a shard also captures (capture only: no shadow maps, relight or projection) the probes
// of other shards within 2 columns of its collided probes, the only ones the replacement looks at,
// so that its choice is the full bake's.
std::vector<int8_t> collisionOf(const BakeScene& scene, const BakeSettings& settings,
                                uint32_t bounces, const std::vector<PlacedProbe>& placed,
                                const Selection& sel, const ColumnIndex& columns,
                                const ProbeResults& res, BakeStats& stats) {
    std::vector<int8_t> collided(placed.size(), -1);
    std::vector<uint8_t> wanted(placed.size(), 0);
    for (size_t i = 0; i < placed.size(); ++i) {
        if (sel.slot[i] < 0) continue;
        collided[i] = int8_t(res.collided[size_t(sel.slot[i])]);
        if (!collided[i]) continue;
        for (int dy = -2; dy <= 2; ++dy)
            for (int dx = -2; dx <= 2; ++dx) {
                const int32_t k = columns.at(placed[i].column + ivec2(dx, dy));
                if (k >= 0 && sel.slot[size_t(k)] < 0) wanted[size_t(k)] = 1;
            }
    }
    std::vector<uint32_t> halo;
    for (uint32_t i = 0; i < placed.size(); ++i)
        if (wanted[i]) halo.push_back(i);
    stats.haloProbes = halo.size();
    if (halo.empty()) return collided;
    const CubeLayout cube = makeCubeLayout(settings.faceResolution);
    const size_t chunk = batchProbeLimit(cube.texelCount(), settings.times.size());
    const float limit = kCollisionBackfaceFraction * 4.0f * kPi;
    CaptureBatch batch;
    auto t0 = Clock::now();
    for (size_t first = 0; first < halo.size(); first += chunk) {
        std::vector<PlacedProbe> list;
        for (size_t k = first; k < std::min(halo.size(), first + chunk); ++k)
            list.push_back(placed[halo[k]]);
        captureProbes(scene, settings, bounces, cube, list, batch);
        stats.raysCapture += batch.rays;
        for (size_t p = 0; p < list.size(); ++p)
            collided[halo[first + p]] = batch.backfaceSolidAngle[p] > limit ? 1 : 0;
    }
    stats.capture += secondsSince(t0);
    return collided;
}

// The records of the baked probes, with the neighbour replacement of collided ones
// (docs/baker.md, "Collision and replacement"); a replaced probe's data is copied from its
// source. A shard's probe whose source another shard bakes keeps zero data: `meridian merge`
// copies the source's bytes, which are what encoding the copied values gives.
std::vector<ProbeInfo> replaceCollided(const std::vector<PlacedProbe>& placed, const Selection& sel,
                                       const std::vector<int8_t>& collided,
                                       const ColumnIndex& columns, size_t times, ProbeResults& res,
                                       BakeStats& stats) {
    auto usable = [&](ivec2 c) {
        const int32_t i = columns.at(c);
        if (i < 0) return false;
        if (collided[size_t(i)] < 0)
            fail("bake: internal error: column ({}, {}) was not captured", c.x, c.y);
        return collided[size_t(i)] == 0;
    };
    auto positionOf = [&](ivec2 c) { return placed[size_t(columns.at(c))].position; };
    std::vector<ProbeInfo> info(sel.probes.size());
    for (size_t i = 0; i < sel.probes.size(); ++i) {
        info[i].z = sel.probes[i].position.z;
        info[i].state = ProbeState::Baked;
        if (!res.collided[i]) continue;
        ++stats.collided;
        const ivec2 link =
            chooseReplacement(sel.probes[i].column, sel.probes[i].position, usable, positionOf);
        if (link == ivec2(0)) {
            ++stats.unresolved;
            info[i] = ProbeInfo{};
            for (size_t t = 0; t < times; ++t) res.irradiance[i * times + t] = ProbeIrradiance{};
            res.sky[i] = ProbeIrradiance{};
            if (!res.sky1.empty()) {
                for (size_t t = 0; t < times; ++t)
                    res.irradiance1[i * times + t] = ProbeIrradiance{};
                res.sky1[i] = ProbeIrradiance{};
            }
            continue;
        }
        ++stats.replaced;
        info[i].state = ProbeState::Replaced;
        info[i].linkDx = int8_t(link.x);
        info[i].linkDy = int8_t(link.y);
        const int32_t src = sel.slot[size_t(columns.at(sel.probes[i].column + link))];
        if (src < 0) {
            ++stats.crossLinks; // the source is another shard's: merge copies its bytes
            res.sky[i] = ProbeIrradiance{};
            if (!res.sky1.empty()) res.sky1[i] = ProbeIrradiance{};
            continue;
        }
        for (size_t t = 0; t < times; ++t)
            res.irradiance[i * times + t] = res.irradiance[size_t(src) * times + t];
        res.sky[i] = res.sky[size_t(src)];
        if (res.sky1.empty()) continue;
        for (size_t t = 0; t < times; ++t)
            res.irradiance1[i * times + t] = res.irradiance1[size_t(src) * times + t];
        res.sky1[i] = res.sky1[size_t(src)];
    }
    return info;
}

// Sectors in (j, i) order holding the non-empty probes, each probe encoded into its texels.
std::vector<Sector> packSectors(const std::vector<PlacedProbe>& probes,
                                const std::vector<ProbeInfo>& info, const ProbeResults& res,
                                const BakeSettings& settings) {
    const int n = int(settings.sectorProbes);
    const size_t times = settings.times.size();
    std::map<std::pair<int, int>, size_t> sectorSlot;
    for (size_t i = 0; i < probes.size(); ++i) {
        if (info[i].state == ProbeState::Empty) continue;
        ivec2 s = sectorOfColumn(probes[i].column, n);
        sectorSlot.emplace(std::make_pair(s.y, s.x), 0);
    }
    std::vector<Sector> sectors;
    for (auto& [key, slot] : sectorSlot) {
        slot = sectors.size();
        sectors.push_back(emptySector(ivec2(key.second, key.first), settings));
    }
    for (size_t i = 0; i < probes.size(); ++i) {
        if (info[i].state == ProbeState::Empty) continue;
        ivec2 c = probes[i].column;
        ivec2 s = sectorOfColumn(c, n);
        Sector& sec = sectors[sectorSlot[{s.y, s.x}]];
        const uint32_t u = uint32_t(c.x - s.x * n), v = uint32_t(c.y - s.y * n);
        sec.probes[v * uint32_t(n) + u] = info[i];
        encodeProbe(sec, uint32_t(n), u, v, &res.irradiance[i * times], times);
        encodeProbeSky(sec, uint32_t(n), u, v, res.sky[i]);
    }
    return sectors;
}

// Height layers (docs/baker.md, "Height layers"): writes the uncollided probes of `extra` (layers
// 1.. of their columns, by (gy, gx, layer)) into the sectors' layers, numbering each column's
// layers 1, 2, ... from the highest down (a collided one is left out: a replacement from another
// level's neighbour would light it wrongly). Sectors not stored yet are added; layers left empty
// at the end of a sector are dropped. Returns the probes written.
uint64_t addLayerProbes(std::vector<Sector>& sectors, const std::vector<PlacedProbe>& extra,
                        const ProbeResults& res, const BakeSettings& settings) {
    const int n = int(settings.sectorProbes);
    const size_t times = settings.times.size();
    uint64_t written = 0;
    for (size_t i = 0; i < extra.size(); ++i) {
        if (res.collided[i]) continue;
        const ivec2 c = extra[i].column, s = sectorOfColumn(c, n);
        auto it = std::lower_bound(sectors.begin(), sectors.end(), s,
                                   [](const Sector& a, ivec2 b) { return sectorLess(a.index, b); });
        if (it == sectors.end() || it->index != s)
            it = sectors.insert(
                it, emptySector(s, settings, sectors.empty() || sectors.front().hasSky()));
        const uint32_t u = uint32_t(c.x - s.x * n), v = uint32_t(c.y - s.y * n);
        const size_t p = size_t(v) * size_t(n) + u;
        // The column's next free layer (its layers above are written first: extra is sorted).
        size_t l = 0;
        while (l < it->layers.size() && it->layers[l].probes[p].state != ProbeState::Empty) ++l;
        // A layer has no sky set (docs/bake-format.md, "LAYR"): its probes get sky scale -1.
        if (l == it->layers.size()) it->layers.push_back(emptySector(s, settings, false));
        Sector& layer = it->layers[l];
        layer.probes[p] = ProbeInfo{extra[i].position.z, ProbeState::Baked, 0, 0};
        encodeProbe(layer, uint32_t(n), u, v, &res.irradiance[i * times], times);
        ++written;
    }
    for (Sector& sec : sectors)
        while (!sec.layers.empty() &&
               std::all_of(sec.layers.back().probes.begin(), sec.layers.back().probes.end(),
                           [](const ProbeInfo& p) { return p.state == ProbeState::Empty; }))
            sec.layers.pop_back();
    return written;
}

// The extra-layer probes a bake computes: those of the selected columns (a shard's sectors).
std::vector<PlacedProbe> selectLayers(const std::vector<PlacedProbe>& extra, const Selection& sel,
                                      const ColumnIndex& columns) {
    std::vector<PlacedProbe> out;
    for (const PlacedProbe& p : extra) {
        const int32_t i = columns.at(p.column);
        if (i >= 0 && sel.slot[size_t(i)] >= 0) out.push_back(p);
    }
    return out;
}

std::vector<ProbeFloat> floatResults(const std::vector<PlacedProbe>& probes,
                                     const std::vector<ProbeInfo>& info, const ProbeResults& res,
                                     size_t times) {
    std::vector<ProbeFloat> out(probes.size());
    for (size_t i = 0; i < probes.size(); ++i) {
        ProbeFloat& f = out[i];
        f.column = probes[i].column;
        f.position = probes[i].position;
        f.state = info[i].state;
        f.times.assign(res.irradiance.begin() + long(i * times),
                       res.irradiance.begin() + long((i + 1) * times));
        f.sky = res.sky[i];
    }
    return out;
}

// The one-bounce values of a run (BakeRunOptions::keepOneBounce) as the packing takes them.
ProbeResults oneBounceResults(const ProbeResults& r) {
    ProbeResults o;
    o.irradiance = r.irradiance1;
    o.sky = r.sky1;
    o.collided = r.collided;
    return o;
}

// The one-bounce bake beside `bake`: the same identity, grid, lights and maps, its own sectors,
// the bounce count a one-bounce bake records.
Bake oneBounceBake(const Bake& bake, std::vector<Sector> sectors) {
    Bake one;
    one.settings = bake.settings;
    one.settings.bounces = 1;
    one.world = bake.world;
    one.location = bake.location;
    one.grid = bake.grid;
    one.lights = bake.lights;
    one.sectors = std::move(sectors);
    one.maps = bake.maps;
    one.shard = bake.shard;
    return one;
}

void checkRun(const BakeScene& scene, const BakeRunOptions& run, const char* what) {
    if (!scene.world || !scene.flat || !scene.rays) fail("{}: no world to bake", what);
    if (run.bounces < 1 || run.bounces > kMaxBounces)
        fail("{}: bounces {} is not in [1, {}]", what, run.bounces, kMaxBounces);
    if (run.shard && !(run.shard->count >= 1 && run.shard->index < run.shard->count))
        fail("{}: shard {}/{} is not I/N with 0 <= I < N", what, run.shard->index,
             run.shard->count);
}

} // namespace

vec3 bakeLightDirection(const BakeScene& scene, double hour) {
    vec3 l = scene.lightDirection ? scene.lightDirection(hour) : vec3(0, 0, 1);
    float len = glm::length(l);
    if (!(len > 1e-6f) || !std::isfinite(len)) return vec3(0, 0, 1);
    return l / len;
}

nlohmann::json BakeStats::toJson() const {
    nlohmann::json j;
    j["probes"] = {{"grid", gridProbes},    {"navmesh", navmeshProbes},
                   {"placed", probes},      {"collided", collided},
                   {"replaced", replaced},  {"unresolved", unresolved},
                   {"layers", layerProbes}, {"layers_collided", layerCollided}};
    j["sectors"] = sectors;
    j["bytes"] = bytes;
    j["seconds"] = {{"placement", placement},   {"capture", capture},
                    {"shadows", shadows},       {"relight", relight},
                    {"projection", projection}, {"pack", pack},
                    {"write", write},           {"total", total}};
    j["rays"] = {{"placement", raysPlacement},
                 {"capture", raysCapture},
                 {"shadows", raysShadow},
                 {"total", raysPlacement + raysCapture + raysShadow}};
    j["shadow_maps"] = shadowMaps;
    j["shadow_map_texels"] = shadowMapTexels;
    j["shadow_map_peak_bytes"] = shadowMapPeakBytes;
    j["threads"] = threads;
    if (shardCount > 0)
        j["shard"] = {{"index", shardIndex},
                      {"count", shardCount},
                      {"sectors", shardSectors},
                      {"baked_probes", shardProbes},
                      {"halo_probes", haloProbes},
                      {"cross_links", crossLinks},
                      {"world_triangles", worldTriangles}};
    return j;
}

BakeResult bakeWorld(const BakeScene& scene, const BakeSettings& settings,
                     const BakeRunOptions& run) {
    checkRun(scene, run, "bake");
    validateSettings(settings, "bake");
    const auto start = Clock::now();
    BakeResult result;
    BakeStats& stats = result.stats;
    Bake& bake = result.bake;
    bake.settings = settings;
    bake.settings.bounces = run.bounces; // recorded in the file (INFO)
    bake.world = scene.world->identity;
    bake.location = scene.world->location;
    bake.grid = makeSectorGrid(scene.flat->bounds, settings);
    const size_t times = settings.times.size();

    // A shard of the whole world places every column (its work estimate counts the placed
    // probes); a shard of its own world (run.shardOwner planned on the whole world) places the
    // columns of its sectors and the 2 columns round them, the neighbours the replacement of a
    // collided probe looks at.
    std::vector<uint32_t> owner = run.shardOwner;
    std::optional<Region> columns = run.onlyRegion;
    if (run.shard && !owner.empty()) {
        if (owner.size() != size_t(bake.grid.sectorsX) * bake.grid.sectorsY)
            fail("bake: internal error: the shard plan has {} sectors, the grid {} x {}",
                 owner.size(), bake.grid.sectorsX, bake.grid.sectorsY);
        Region sectors, mine;
        shardBoxes(bake.grid, settings, owner, run.shard->index, &sectors, &mine);
        if (columns) {
            columns->min = glm::max(columns->min, mine.min);
            columns->max = glm::min(columns->max, mine.max);
        } else {
            columns = mine;
        }
    }
    stats.worldTriangles = scene.flat->indices.size() / 3;
    std::vector<Sector> oneSectors; // keepOneBounce

    runWithThreads(run.threads, stats, [&] {
        auto t0 = Clock::now();
        PlacementResult placed =
            placeProbes(scene, settings, bake.grid, columns ? &*columns : nullptr);
        recordPlacement(placed, secondsSince(t0), stats);
        if (run.shard && owner.empty())
            owner =
                assignShards(bake.grid, settings, *scene.flat, &placed.probes, run.shard->count);
        const Selection sel = selectProbes(settings, bake, placed.probes, run.shard, owner);

        ProbeResults res = bakeProbes(scene, settings, sel.probes, run.bounces, stats, run);

        t0 = Clock::now();
        const ColumnIndex columns(bake.grid, int(settings.sectorProbes), placed.probes);
        const std::vector<int8_t> collided =
            collisionOf(scene, settings, run.bounces, placed.probes, sel, columns, res, stats);
        const std::vector<ProbeInfo> info =
            replaceCollided(placed.probes, sel, collided, columns, times, res, stats);
        bake.sectors = packSectors(sel.probes, info, res, settings);
        if (run.keepOneBounce)
            oneSectors = packSectors(sel.probes, info, oneBounceResults(res), settings);
        if (!placed.layers.empty()) {
            const std::vector<PlacedProbe> extra = selectLayers(placed.layers, sel, columns);
            const ProbeResults layerRes =
                bakeProbes(scene, settings, extra, run.bounces, stats, run);
            stats.layerProbes = addLayerProbes(bake.sectors, extra, layerRes, settings);
            stats.layerCollided = extra.size() - stats.layerProbes;
            if (run.keepOneBounce)
                addLayerProbes(oneSectors, extra, oneBounceResults(layerRes), settings);
        }
        stats.sectors = bake.sectors.size();
        if (run.keepFloat) result.irradiance = floatResults(sel.probes, info, res, times);
        if (run.shard) {
            bake.shard = probes::ShardInfo{run.shard->index, run.shard->count, 0, 0, sel.sectors};
            stats.shardIndex = run.shard->index;
            stats.shardCount = run.shard->count;
            stats.shardSectors = sel.sectors.size();
            stats.shardProbes = sel.probes.size();
        }
        stats.pack = secondsSince(t0);
    });
    bake.lights = bakedLights(scene, settings);
    // A shard traces the map texels of its own sectors (its world may be only its region).
    bake.maps = run.shard ? buildShardMaps(*scene.rays, scene.flat->bounds, bake.grid,
                                           settings.spacing * float(settings.sectorProbes), owner,
                                           run.shard->index)
                          : buildWorldMaps(*scene.rays, scene.flat->bounds);
    if (run.keepOneBounce) result.oneBounce = oneBounceBake(bake, std::move(oneSectors));
    stats.total = secondsSince(start);
    return result;
}

ProbeFloat bakeProbeAt(const BakeScene& scene, const BakeSettings& settings, vec3 position,
                       const BakeRunOptions& run) {
    if (!scene.world || !scene.flat || !scene.rays) fail("bake: no world to bake");
    validateSettings(settings, "bake");
    if (run.bounces < 1 || run.bounces > kMaxBounces)
        fail("bake: bounces {} is not in [1, {}]", run.bounces, kMaxBounces);
    ProbeFloat out;
    BakeStats stats;
    runWithThreads(run.threads, stats, [&] {
        const CubeLayout cube =
            makeCubeLayout(settings.faceResolution,
                           run.projection ? *run.projection : basisProjection(settings.basis));
        const size_t times = settings.times.size();
        CaptureBatch batch;
        captureProbes(scene, settings, run.bounces, cube, {PlacedProbe{ivec2(0), position}}, batch);
        std::vector<vec3> points{position};
        points.insert(points.end(), batch.position.begin(),
                      batch.position.begin() + long(batch.hitCount[0]));
        if (run.bounces >= 2)
            for (size_t k = 0; k < batch.hitCount[0]; ++k)
                if (batch.next[k] == kNextHit) points.push_back(batch.nextPosition[k]);
        std::vector<std::vector<ShadowMap>> maps(1, std::vector<ShadowMap>(times));
        std::vector<vec3> lights(times);
        for (size_t t = 0; t < times; ++t) {
            lights[t] = bakeLightDirection(scene, settings.times[t]);
            buildShadowMap(*scene.rays, scene.flat->bounds, lights[t], settings.shadowTexel, points,
                           maps[0][t]);
        }
        std::vector<float> shade, shadeNext;
        relightProbes(settings, run.bounces, batch, {0u}, maps, lights, shade, shadeNext);
        std::vector<ProbeIrradiance> projected, sky;
        projectProbes(settings, run.bounces, cube, batch, shade, shadeNext, projected, sky);
        out.position = position;
        out.state = batch.backfaceSolidAngle[0] > kCollisionBackfaceFraction * 4.0f * kPi
                        ? ProbeState::Empty
                        : ProbeState::Baked;
        out.times = projected;
        out.sky = sky[0];
    });
    return out;
}

namespace {

// What an update sees of the grid: the new probes in the region, the file's records elsewhere.
class UpdateView {
  public:
    UpdateView(const Bake& bake, const Region& region, const PlacementResult& placed,
               const ProbeResults& res)
        : bake_(bake), region_(region), placed_(placed), res_(res),
          n_(int(bake.settings.sectorProbes)), cols_(int(bake.grid.sectorsX) * n_),
          rows_(int(bake.grid.sectorsY) * n_) {
        for (size_t i = 0; i < placed.probes.size(); ++i)
            newProbe_[{placed.probes[i].column.y, placed.probes[i].column.x}] = int32_t(i);
    }
    int cols() const { return cols_; }
    int rows() const { return rows_; }
    bool inRegion(ivec2 c) const {
        vec2 p = bake_.grid.origin + (vec2(c) + 0.5f) * bake_.settings.spacing;
        return p.x >= region_.min.x && p.x <= region_.max.x && p.y >= region_.min.y &&
               p.y <= region_.max.y;
    }
    bool usable(ivec2 c) const {
        if (c.x < 0 || c.y < 0 || c.x >= cols_ || c.y >= rows_) return false;
        if (inRegion(c)) {
            const int32_t i = newIndex(c);
            return i >= 0 && !res_.collided[size_t(i)];
        }
        const ProbeInfo* info = oldInfo(c);
        return info && info->state == ProbeState::Baked;
    }
    vec3 positionOf(ivec2 c) const {
        if (inRegion(c)) return placed_.probes[size_t(newIndex(c))].position;
        return columnPosition(bake_, c, oldInfo(c)->z);
    }
    // The data of a usable column: new (float) or old (decoded bytes, which re-encode to the
    // same bytes: encode(decode(q)) == q).
    ProbeIrradiance dataOf(ivec2 c, size_t t) const {
        if (inRegion(c)) return res_.irradiance[size_t(newIndex(c)) * bake_.timeCount() + t];
        ivec2 s = sectorOfColumn(c, n_);
        const Sector& sec = bake_.sectors[size_t(bake_.findSector(s))];
        return decodeProbe(sec, uint32_t(n_), uint32_t(c.x - s.x * n_), uint32_t(c.y - s.y * n_),
                           uint32_t(t));
    }
    // Its sky set, likewise (zero when the bake has none).
    ProbeIrradiance skyOf(ivec2 c) const {
        if (inRegion(c)) return res_.sky[size_t(newIndex(c))];
        ivec2 s = sectorOfColumn(c, n_);
        const Sector& sec = bake_.sectors[size_t(bake_.findSector(s))];
        return decodeProbeSky(sec, uint32_t(n_), uint32_t(c.x - s.x * n_),
                              uint32_t(c.y - s.y * n_));
    }

  private:
    int32_t newIndex(ivec2 c) const {
        auto it = newProbe_.find({c.y, c.x});
        return it == newProbe_.end() ? -1 : it->second;
    }
    const ProbeInfo* oldInfo(ivec2 c) const {
        if (c.x < 0 || c.y < 0 || c.x >= cols_ || c.y >= rows_) return nullptr;
        ivec2 s = sectorOfColumn(c, n_);
        int idx = bake_.findSector(s);
        if (idx < 0) return nullptr;
        const Sector& sec = bake_.sectors[size_t(idx)];
        return &sec.probes[size_t(c.y - s.y * n_) * size_t(n_) + size_t(c.x - s.x * n_)];
    }

    const Bake& bake_;
    Region region_;
    const PlacementResult& placed_;
    const ProbeResults& res_;
    int n_, cols_, rows_;
    std::map<std::pair<int, int>, int32_t> newProbe_; // column (gy, gx) -> index
};

// The rebaked probes' records and data, collided ones replaced by a neighbour (new or old).
struct UpdatedProbes {
    std::vector<ProbeInfo> info;
    std::vector<ProbeIrradiance> data; // [probe * T + t]
    std::vector<ProbeIrradiance> sky;  // [probe]
};

UpdatedProbes replaceInRegion(const UpdateView& view, const PlacementResult& placed,
                              const ProbeResults& res, size_t times, BakeStats& stats) {
    UpdatedProbes up;
    up.info.resize(placed.probes.size());
    up.data.resize(placed.probes.size() * times);
    up.sky = res.sky;
    auto usable = [&](ivec2 c) { return view.usable(c); };
    auto positionOf = [&](ivec2 c) { return view.positionOf(c); };
    for (size_t i = 0; i < placed.probes.size(); ++i) {
        ProbeInfo& info = up.info[i];
        info.z = placed.probes[i].position.z;
        info.state = ProbeState::Baked;
        for (size_t t = 0; t < times; ++t) up.data[i * times + t] = res.irradiance[i * times + t];
        if (!res.collided[i]) continue;
        ++stats.collided;
        ivec2 link = chooseReplacement(placed.probes[i].column, placed.probes[i].position, usable,
                                       positionOf);
        if (link == ivec2(0)) {
            ++stats.unresolved;
            info = ProbeInfo{};
            for (size_t t = 0; t < times; ++t) up.data[i * times + t] = ProbeIrradiance{};
            up.sky[i] = ProbeIrradiance{};
            continue;
        }
        ++stats.replaced;
        info.state = ProbeState::Replaced;
        info.linkDx = int8_t(link.x);
        info.linkDy = int8_t(link.y);
        for (size_t t = 0; t < times; ++t)
            up.data[i * times + t] = view.dataOf(placed.probes[i].column + link, t);
        up.sky[i] = view.skyOf(placed.probes[i].column + link);
    }
    return up;
}

// Sectors with a column in the region: stored when they get a new probe, those columns cleared,
// then the new probes written.
void writeRegion(Bake& bake, const UpdateView& view, const PlacementResult& placed,
                 const UpdatedProbes& up) {
    const BakeSettings& settings = bake.settings;
    const int n = int(settings.sectorProbes);
    const size_t times = settings.times.size();
    std::vector<ivec2> touched;
    std::map<std::pair<int, int>, bool> seen;
    for (int gy = 0; gy < view.rows(); ++gy)
        for (int gx = 0; gx < view.cols(); ++gx)
            if (view.inRegion({gx, gy})) {
                ivec2 s = sectorOfColumn({gx, gy}, n);
                if (!seen[{s.y, s.x}]) touched.push_back(s);
                seen[{s.y, s.x}] = true;
            }
    for (ivec2 s : touched) {
        int idx = bake.findSector(s);
        bool anyNew = false;
        for (size_t i = 0; i < placed.probes.size(); ++i)
            if (up.info[i].state != ProbeState::Empty &&
                sectorOfColumn(placed.probes[i].column, n) == s)
                anyNew = true;
        if (idx < 0) {
            if (!anyNew) continue;
            // A bake made without sky sets stays without (the writer wants all or none).
            const bool withSky = bake.sectors.empty() || bake.sectors.front().hasSky();
            Sector sec = emptySector(s, settings, withSky);
            auto it =
                std::lower_bound(bake.sectors.begin(), bake.sectors.end(), s,
                                 [](const Sector& a, ivec2 b) { return sectorLess(a.index, b); });
            idx = int(bake.sectors.insert(it, std::move(sec)) - bake.sectors.begin());
        }
        Sector& sec = bake.sectors[size_t(idx)];
        for (int v = 0; v < n; ++v)
            for (int u = 0; u < n; ++u)
                if (view.inRegion({s.x * n + u, s.y * n + v}))
                    clearProbe(sec, settings, uint32_t(u), uint32_t(v));
    }
    for (size_t i = 0; i < placed.probes.size(); ++i) {
        if (up.info[i].state == ProbeState::Empty) continue;
        ivec2 c = placed.probes[i].column;
        ivec2 s = sectorOfColumn(c, n);
        Sector& sec = bake.sectors[size_t(bake.findSector(s))];
        const uint32_t u = uint32_t(c.x - s.x * n), v = uint32_t(c.y - s.y * n);
        sec.probes[v * uint32_t(n) + u] = up.info[i];
        encodeProbe(sec, uint32_t(n), u, v, &up.data[i * times], times);
        encodeProbeSky(sec, uint32_t(n), u, v, up.sky[i]);
    }
}

// The height layers of the region's columns, cleared before an update writes them anew.
void clearRegionLayers(Bake& bake, const UpdateView& view) {
    const uint32_t n = bake.settings.sectorProbes;
    for (Sector& sec : bake.sectors)
        for (Sector& layer : sec.layers)
            for (uint32_t v = 0; v < n; ++v)
                for (uint32_t u = 0; u < n; ++u)
                    if (view.inRegion(
                            {sec.index.x * int(n) + int(u), sec.index.y * int(n) + int(v)}))
                        clearProbe(layer, bake.settings, u, v);
}

} // namespace

BakeStats updateBake(Bake& bake, const BakeScene& scene, const Region& region,
                     const BakeRunOptions& run) {
    if (!scene.world || !scene.flat || !scene.rays) fail("bake update: no world to bake");
    if (!(region.min.x <= region.max.x && region.min.y <= region.max.y))
        fail("bake update: region ({}, {}) - ({}, {}) is empty", region.min.x, region.min.y,
             region.max.x, region.max.y);
    if (bake.shard)
        fail("bake update: the bake is shard {} of {} (a partial bake): merge the parts first",
             bake.shard->index, bake.shard->count);
    const BakeSettings settings = bake.settings;
    validateSettings(settings, "bake update");
    // The file's bounce count, not the caller's: an update must give the full bake's bytes.
    const uint32_t bounces = bake.settings.bounces;
    if (bounces < 1 || bounces > kMaxBounces)
        fail("bake update: bounces {} is not in [1, {}]", bounces, kMaxBounces);
    const auto start = Clock::now();
    BakeStats stats;

    runWithThreads(run.threads, stats, [&] {
        auto t0 = Clock::now();
        PlacementResult placed = placeProbes(scene, settings, bake.grid, &region);
        recordPlacement(placed, secondsSince(t0), stats);

        ProbeResults res = bakeProbes(scene, settings, placed.probes, bounces, stats, run);

        t0 = Clock::now();
        const UpdateView view(bake, region, placed, res);
        const UpdatedProbes up = replaceInRegion(view, placed, res, settings.times.size(), stats);
        writeRegion(bake, view, placed, up);
        if (settings.layers > 1) {
            clearRegionLayers(bake, view);
            const ProbeResults layerRes =
                bakeProbes(scene, settings, placed.layers, bounces, stats, run);
            stats.layerProbes = addLayerProbes(bake.sectors, placed.layers, layerRes, settings);
            stats.layerCollided = placed.layers.size() - stats.layerProbes;
        }
        stats.sectors = bake.sectors.size();
        stats.pack = secondsSince(t0);
    });
    bake.world = scene.world->identity;
    // The world may have changed in the region: its maps and lights are made anew (a few rays
    // per square metre, a small part of a sector's rebake).
    bake.lights = bakedLights(scene, bake.settings);
    bake.maps = buildWorldMaps(*scene.rays, scene.flat->bounds);
    stats.total = secondsSince(start);
    return stats;
}

} // namespace meridian::bake
