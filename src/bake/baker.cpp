// The bake pipeline (docs/baker.md): placement, then per batch of whole sectors capture ->
// shadow maps -> relight -> projection, then neighbour replacement of collided probes and packing.
#include "bake/baker.h"

#include "bake/maps.h"
#include "bake/stages.h"
#include "core/error.h"
#include "core/progress.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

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
};

ivec2 sectorOfColumn(ivec2 column, int n) {
    return ivec2(column.x / n, column.y / n); // columns are >= 0
}

bool sectorLess(ivec2 a, ivec2 b) {
    return a.y != b.y ? a.y < b.y : a.x < b.x;
}

// Capture, shadow maps, relight and projection for `probes`, batch by batch of whole sectors.
ProbeResults bakeProbes(const BakeScene& scene, const BakeSettings& settings,
                        const std::vector<PlacedProbe>& probes, uint32_t bounces, BakeStats& stats,
                        bool quiet) {
    const int n = int(settings.sectorProbes);
    const size_t times = settings.times.size();
    const CubeLayout cube = makeCubeLayout(settings.faceResolution);
    const uint32_t tpp = cube.texelCount();
    std::vector<vec3> lights(times);
    for (size_t t = 0; t < times; ++t) lights[t] = bakeLightDirection(scene, settings.times[t]);

    // Probes grouped by sector, sectors in (j, i) order.
    std::map<std::pair<int, int>, std::vector<uint32_t>> bySector;
    for (uint32_t i = 0; i < probes.size(); ++i) {
        ivec2 s = sectorOfColumn(probes[i].column, n);
        bySector[{s.y, s.x}].push_back(i);
    }
    std::vector<std::vector<uint32_t>> sectorProbes;
    for (auto& [key, list] : bySector) sectorProbes.push_back(std::move(list));

    ProbeResults out;
    out.irradiance.assign(probes.size() * times, ProbeIrradiance{});
    out.sky.assign(probes.size(), ProbeIrradiance{});
    out.collided.assign(probes.size(), 0);
    // Capture (texel, hit, continuation), shade of both per time, projection products.
    const size_t perProbeBytes = size_t(tpp) * (sizeof(uint32_t) + 6 * sizeof(vec3) + 1 +
                                                2 * times * sizeof(float) + 78 * sizeof(float));
    const size_t batchProbes = std::max<size_t>(1, kBatchBudgetBytes / perProbeBytes);
    const float collisionLimit = kCollisionBackfaceFraction * 4.0f * kPi;

    // Batches of whole sectors up to the memory budget (at least one sector each).
    struct BatchRange {
        size_t first = 0, end = 0;
    };
    std::vector<BatchRange> batches;
    for (size_t next = 0; next < sectorProbes.size();) {
        BatchRange br{next, next};
        size_t count = 0;
        while (br.end < sectorProbes.size() &&
               (count == 0 || count + sectorProbes[br.end].size() <= batchProbes))
            count += sectorProbes[br.end++].size();
        batches.push_back(br);
        next = br.end;
    }

    // One shared tile lattice per time; a tile is dropped after the last batch whose probes
    // could see it (their positions widened by the capture distance: a superset of their hits).
    std::vector<std::unique_ptr<ShadowTiles>> tiles(times);
    std::vector<std::map<std::pair<int64_t, int64_t>, size_t>> lastUse(times);
    for (size_t t = 0; t < times; ++t) {
        tiles[t] = std::make_unique<ShadowTiles>(*scene.rays, scene.flat->bounds, lights[t],
                                                 settings.shadowTexel);
        for (size_t bi = 0; bi < batches.size(); ++bi) {
            Aabb box;
            for (size_t s = batches[bi].first; s < batches[bi].end; ++s)
                for (uint32_t i : sectorProbes[s]) box.extend(probes[i].position);
            // Hits lie within the capture distance of a probe, their continuations within twice.
            const float reach = (bounces >= 2 ? 2.0f : 1.0f) * settings.captureDistance + 1.0f;
            box.min -= vec3(reach);
            box.max += vec3(reach);
            const ShadowTiles::Rect r = tiles[t]->cover(box);
            if (r.texels() > kMaxShadowMapTexels * 4) continue; // such maps are traced directly
            for (int64_t ty = ShadowTiles::tileOf(r.y0); ty <= ShadowTiles::tileOf(r.y1 - 1); ++ty)
                for (int64_t tx = ShadowTiles::tileOf(r.x0); tx <= ShadowTiles::tileOf(r.x1 - 1);
                     ++tx)
                    lastUse[t][{tx, ty}] = bi;
        }
    }

    Progress progress("bake", probes.size(), quiet);
    CaptureBatch batch;
    std::vector<float> shade, shadeNext;
    std::vector<ProbeIrradiance> projected, projectedSky;
    for (size_t bi = 0; bi < batches.size(); ++bi) {
        const size_t nextSector = batches[bi].first, endSector = batches[bi].end;
        std::vector<PlacedProbe> batchList;
        std::vector<uint32_t> batchIndex, probeSector;
        for (size_t s = nextSector; s < endSector; ++s)
            for (uint32_t i : sectorProbes[s]) {
                batchList.push_back(probes[i]);
                batchIndex.push_back(i);
                probeSector.push_back(uint32_t(s - nextSector));
            }
        const size_t sectorsInBatch = endSector - nextSector;

        auto t0 = Clock::now();
        captureProbes(scene, settings, bounces, cube, batchList, batch);
        stats.raysCapture += batch.rays;
        stats.capture += secondsSince(t0);

        // Shadow maps: one per sector and time over the hit points of its probes.
        t0 = Clock::now();
        std::vector<std::vector<vec3>> points(sectorsInBatch);
        for (size_t p = 0; p < batchList.size(); ++p) {
            const bool collided = batch.backfaceSolidAngle[p] > collisionLimit;
            out.collided[batchIndex[p]] = collided;
            if (collided) continue; // its hits are inside geometry and never used
            std::vector<vec3>& pts = points[probeSector[p]];
            pts.push_back(batchList[p].position);
            const size_t base = p * tpp;
            pts.insert(pts.end(), batch.position.begin() + long(base),
                       batch.position.begin() + long(base + batch.hitCount[p]));
            if (bounces >= 2) // the continuations are lit only from 2 bounces on
                for (size_t k = base; k < base + batch.hitCount[p]; ++k)
                    if (batch.next[k] == kNextHit) pts.push_back(batch.nextPosition[k]);
        }
        std::vector<std::vector<ShadowMap>> maps(sectorsInBatch, std::vector<ShadowMap>(times));
        std::vector<std::vector<ShadowTiles::Rect>> rects(
            times, std::vector<ShadowTiles::Rect>(sectorsInBatch));
        std::vector<uint8_t> direct(sectorsInBatch * times, 0);
        for (size_t t = 0; t < times; ++t) {
            std::vector<ShadowTiles::Rect> wanted;
            for (size_t s = 0; s < sectorsInBatch; ++s) {
                rects[t][s] = tiles[t]->cover(points[s]);
                if (rects[t][s].texels() > kMaxShadowMapTexels)
                    direct[s * times + t] = 1;
                else
                    wanted.push_back(rects[t][s]);
            }
            stats.raysShadow += tiles[t]->ensure(wanted);
        }
        std::vector<uint64_t> directRays(sectorsInBatch * times, 0);
        tbb::parallel_for(size_t(0), sectorsInBatch * times, [&](size_t m) {
            const size_t s = m / times, t = m % times;
            if (direct[m])
                directRays[m] = buildShadowMap(*scene.rays, scene.flat->bounds, lights[t],
                                               settings.shadowTexel, points[s], maps[s][t]);
            else
                tiles[t]->assemble(rects[t][s], maps[s][t]);
        });
        for (uint64_t r : directRays) stats.raysShadow += r;
        stats.shadowMaps += sectorsInBatch * times;
        for (size_t t = 0; t < times; ++t)
            tiles[t]->evict([&](int64_t tx, int64_t ty) {
                auto it = lastUse[t].find({tx, ty});
                return it != lastUse[t].end() && it->second > bi;
            });
        stats.shadows += secondsSince(t0);

        t0 = Clock::now();
        relightProbes(settings, bounces, batch, probeSector, maps, lights, shade, shadeNext);
        stats.relight += secondsSince(t0);

        t0 = Clock::now();
        projectProbes(settings, bounces, cube, batch, shade, shadeNext, projected, projectedSky);
        for (size_t p = 0; p < batchList.size(); ++p) {
            for (size_t t = 0; t < times; ++t)
                out.irradiance[batchIndex[p] * times + t] = projected[p * times + t];
            out.sky[batchIndex[p]] = projectedSky[p];
        }
        stats.projection += secondsSince(t0);
        progress.advance(batchList.size());
    }
    progress.finish();
    return out;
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

Sector emptySector(ivec2 index, const BakeSettings& s) {
    Sector sec;
    sec.index = index;
    sec.texture.assign(sectorTextureBytes(s.sectorProbes, uint32_t(s.times.size())), 0);
    sec.probes.assign(size_t(s.sectorProbes) * s.sectorProbes, ProbeInfo{});
    sec.scales.assign(size_t(s.sectorProbes) * s.sectorProbes, 0.0f);
    return sec;
}

void clearProbe(Sector& sec, const BakeSettings& s, uint32_t u, uint32_t v) {
    const uint32_t n = s.sectorProbes;
    sec.probes[v * n + u] = ProbeInfo{};
    sec.scales[v * n + u] = 0.0f;
    for (uint32_t t = 0; t < s.times.size(); ++t)
        for (uint32_t c = 0; c < 3; ++c)
            std::fill_n(&sec.texture[sectorTexelOffset(n, u, v, c, t)], 4, uint8_t(0));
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
    j["probes"] = {{"grid", gridProbes},   {"navmesh", navmeshProbes}, {"placed", probes},
                   {"collided", collided}, {"replaced", replaced},     {"unresolved", unresolved}};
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
    j["threads"] = threads;
    return j;
}

BakeResult bakeWorld(const BakeScene& scene, const BakeSettings& settings,
                     const BakeRunOptions& run) {
    if (!scene.world || !scene.flat || !scene.rays) fail("bake: no world to bake");
    validateSettings(settings, "bake");
    if (run.bounces < 1 || run.bounces > kMaxBounces)
        fail("bake: bounces {} is not in [1, {}]", run.bounces, kMaxBounces);
    const auto start = Clock::now();
    BakeResult result;
    BakeStats& stats = result.stats;
    Bake& bake = result.bake;
    bake.settings = settings;
    bake.settings.bounces = run.bounces; // recorded in the file (INFO)
    bake.world = scene.world->identity;
    bake.location = scene.world->location;
    bake.grid = makeSectorGrid(scene.flat->bounds, settings);
    const int n = int(settings.sectorProbes);
    const size_t times = settings.times.size();
    const int cols = int(bake.grid.sectorsX) * n;

    runWithThreads(run.threads, stats, [&] {
        auto t0 = Clock::now();
        PlacementResult placed =
            placeProbes(scene, settings, bake.grid, run.onlyRegion ? &*run.onlyRegion : nullptr);
        stats.placement = secondsSince(t0);
        stats.raysPlacement = placed.rays;
        stats.gridProbes = placed.gridProbes;
        stats.navmeshProbes = placed.navmeshProbes;
        stats.probes = placed.probes.size();

        ProbeResults res =
            bakeProbes(scene, settings, placed.probes, run.bounces, stats, run.quiet);

        t0 = Clock::now();
        // Column -> probe index, for neighbour lookups.
        const int rows = int(bake.grid.sectorsY) * n;
        std::vector<int32_t> probeAt(size_t(cols) * rows, -1);
        for (size_t i = 0; i < placed.probes.size(); ++i) {
            ivec2 c = placed.probes[i].column;
            probeAt[size_t(c.y) * cols + c.x] = int32_t(i);
        }
        auto indexAt = [&](ivec2 c) -> int32_t {
            if (c.x < 0 || c.y < 0 || c.x >= cols || c.y >= rows) return -1;
            return probeAt[size_t(c.y) * cols + c.x];
        };
        auto usable = [&](ivec2 c) {
            int32_t i = indexAt(c);
            return i >= 0 && !res.collided[size_t(i)];
        };
        auto positionOf = [&](ivec2 c) { return placed.probes[size_t(indexAt(c))].position; };

        std::vector<ProbeInfo> info(placed.probes.size());
        for (size_t i = 0; i < placed.probes.size(); ++i) {
            info[i].z = placed.probes[i].position.z;
            info[i].state = ProbeState::Baked;
            if (!res.collided[i]) continue;
            ++stats.collided;
            ivec2 link = chooseReplacement(placed.probes[i].column, placed.probes[i].position,
                                           usable, positionOf);
            if (link == ivec2(0)) {
                ++stats.unresolved;
                info[i] = ProbeInfo{};
                for (size_t t = 0; t < times; ++t)
                    res.irradiance[i * times + t] = ProbeIrradiance{};
                res.sky[i] = ProbeIrradiance{};
                continue;
            }
            ++stats.replaced;
            info[i].state = ProbeState::Replaced;
            info[i].linkDx = int8_t(link.x);
            info[i].linkDy = int8_t(link.y);
            const size_t src = size_t(indexAt(placed.probes[i].column + link));
            for (size_t t = 0; t < times; ++t)
                res.irradiance[i * times + t] = res.irradiance[src * times + t];
            res.sky[i] = res.sky[src];
        }

        // Pack: sectors in (j, i) order, probes encoded into their texels.
        std::map<std::pair<int, int>, size_t> sectorSlot;
        for (size_t i = 0; i < placed.probes.size(); ++i) {
            if (info[i].state == ProbeState::Empty) continue;
            ivec2 s = sectorOfColumn(placed.probes[i].column, n);
            sectorSlot.emplace(std::make_pair(s.y, s.x), 0);
        }
        for (auto& [key, slot] : sectorSlot) {
            slot = bake.sectors.size();
            bake.sectors.push_back(emptySector(ivec2(key.second, key.first), settings));
        }
        for (size_t i = 0; i < placed.probes.size(); ++i) {
            if (info[i].state == ProbeState::Empty) continue;
            ivec2 c = placed.probes[i].column;
            ivec2 s = sectorOfColumn(c, n);
            Sector& sec = bake.sectors[sectorSlot[{s.y, s.x}]];
            const uint32_t u = uint32_t(c.x - s.x * n), v = uint32_t(c.y - s.y * n);
            sec.probes[v * uint32_t(n) + u] = info[i];
            encodeProbe(sec, uint32_t(n), u, v, &res.irradiance[i * times], times);
        }
        stats.sectors = bake.sectors.size();
        if (run.keepFloat) {
            result.irradiance.resize(placed.probes.size());
            for (size_t i = 0; i < placed.probes.size(); ++i) {
                ProbeFloat& f = result.irradiance[i];
                f.column = placed.probes[i].column;
                f.position = placed.probes[i].position;
                f.state = info[i].state;
                f.times.assign(res.irradiance.begin() + long(i * times),
                               res.irradiance.begin() + long((i + 1) * times));
                f.sky = res.sky[i];
            }
        }
        stats.pack = secondsSince(t0);
    });
    bake.lights = bakedLights(scene, settings);
    bake.maps = buildWorldMaps(*scene.rays, scene.flat->bounds);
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
        const CubeLayout cube = makeCubeLayout(settings.faceResolution);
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

BakeStats updateBake(Bake& bake, const BakeScene& scene, const Region& region,
                     const BakeRunOptions& run) {
    if (!scene.world || !scene.flat || !scene.rays) fail("bake update: no world to bake");
    if (!(region.min.x <= region.max.x && region.min.y <= region.max.y))
        fail("bake update: region ({}, {}) - ({}, {}) is empty", region.min.x, region.min.y,
             region.max.x, region.max.y);
    const BakeSettings settings = bake.settings;
    validateSettings(settings, "bake update");
    // The file's bounce count, not the caller's: an update must give the full bake's bytes.
    const uint32_t bounces = bake.settings.bounces;
    if (bounces < 1 || bounces > kMaxBounces)
        fail("bake update: bounces {} is not in [1, {}]", bounces, kMaxBounces);
    const auto start = Clock::now();
    BakeStats stats;
    const int n = int(settings.sectorProbes);
    const size_t times = settings.times.size();
    const int cols = int(bake.grid.sectorsX) * n, rows = int(bake.grid.sectorsY) * n;
    const float sp = settings.spacing;

    runWithThreads(run.threads, stats, [&] {
        auto t0 = Clock::now();
        PlacementResult placed = placeProbes(scene, settings, bake.grid, &region);
        stats.placement = secondsSince(t0);
        stats.raysPlacement = placed.rays;
        stats.gridProbes = placed.gridProbes;
        stats.navmeshProbes = placed.navmeshProbes;
        stats.probes = placed.probes.size();

        ProbeResults res = bakeProbes(scene, settings, placed.probes, bounces, stats, run.quiet);

        t0 = Clock::now();
        auto inRegion = [&](ivec2 c) {
            vec2 p = bake.grid.origin + (vec2(c) + 0.5f) * sp;
            return p.x >= region.min.x && p.x <= region.max.x && p.y >= region.min.y &&
                   p.y <= region.max.y;
        };
        std::map<std::pair<int, int>, int32_t> newProbe; // column (gy, gx) -> index
        for (size_t i = 0; i < placed.probes.size(); ++i)
            newProbe[{placed.probes[i].column.y, placed.probes[i].column.x}] = int32_t(i);
        auto oldInfo = [&](ivec2 c) -> const ProbeInfo* {
            if (c.x < 0 || c.y < 0 || c.x >= cols || c.y >= rows) return nullptr;
            ivec2 s = sectorOfColumn(c, n);
            int idx = bake.findSector(s);
            if (idx < 0) return nullptr;
            const Sector& sec = bake.sectors[size_t(idx)];
            return &sec.probes[size_t(c.y - s.y * n) * n + size_t(c.x - s.x * n)];
        };
        auto usable = [&](ivec2 c) {
            if (c.x < 0 || c.y < 0 || c.x >= cols || c.y >= rows) return false;
            if (inRegion(c)) {
                auto it = newProbe.find({c.y, c.x});
                return it != newProbe.end() && !res.collided[size_t(it->second)];
            }
            const ProbeInfo* info = oldInfo(c);
            return info && info->state == ProbeState::Baked;
        };
        auto positionOf = [&](ivec2 c) {
            if (inRegion(c)) return placed.probes[size_t(newProbe[{c.y, c.x}])].position;
            return columnPosition(bake, c, oldInfo(c)->z);
        };
        // The data of a usable column: new (float) or old (decoded bytes, which re-encode to the
        // same bytes and scale: encode(decode(q)) == q, probes/bakefile.h encodeProbe).
        auto dataOf = [&](ivec2 c, size_t t) {
            if (inRegion(c)) return res.irradiance[size_t(newProbe[{c.y, c.x}]) * times + t];
            ivec2 s = sectorOfColumn(c, n);
            const Sector& sec = bake.sectors[size_t(bake.findSector(s))];
            return decodeProbe(sec, uint32_t(n), uint32_t(c.x - s.x * n), uint32_t(c.y - s.y * n),
                               uint32_t(t));
        };

        std::vector<ProbeInfo> info(placed.probes.size());
        std::vector<ProbeIrradiance> data(placed.probes.size() * times);
        for (size_t i = 0; i < placed.probes.size(); ++i) {
            info[i].z = placed.probes[i].position.z;
            info[i].state = ProbeState::Baked;
            for (size_t t = 0; t < times; ++t) data[i * times + t] = res.irradiance[i * times + t];
            if (!res.collided[i]) continue;
            ++stats.collided;
            ivec2 link = chooseReplacement(placed.probes[i].column, placed.probes[i].position,
                                           usable, positionOf);
            if (link == ivec2(0)) {
                ++stats.unresolved;
                info[i] = ProbeInfo{};
                for (size_t t = 0; t < times; ++t) data[i * times + t] = ProbeIrradiance{};
                continue;
            }
            ++stats.replaced;
            info[i].state = ProbeState::Replaced;
            info[i].linkDx = int8_t(link.x);
            info[i].linkDy = int8_t(link.y);
            for (size_t t = 0; t < times; ++t)
                data[i * times + t] = dataOf(placed.probes[i].column + link, t);
        }

        // Sectors with a column in the region: clear those columns, then write the new probes.
        std::vector<ivec2> touched;
        {
            std::map<std::pair<int, int>, bool> seen;
            for (int gy = 0; gy < rows; ++gy)
                for (int gx = 0; gx < cols; ++gx)
                    if (inRegion({gx, gy})) {
                        ivec2 s = sectorOfColumn({gx, gy}, n);
                        if (!seen[{s.y, s.x}]) touched.push_back(s);
                        seen[{s.y, s.x}] = true;
                    }
        }
        for (ivec2 s : touched) {
            int idx = bake.findSector(s);
            bool anyNew = false;
            for (size_t i = 0; i < placed.probes.size(); ++i)
                if (info[i].state != ProbeState::Empty &&
                    sectorOfColumn(placed.probes[i].column, n) == s)
                    anyNew = true;
            if (idx < 0) {
                if (!anyNew) continue;
                Sector sec = emptySector(s, settings);
                auto it = std::lower_bound(
                    bake.sectors.begin(), bake.sectors.end(), s,
                    [](const Sector& a, ivec2 b) { return sectorLess(a.index, b); });
                idx = int(bake.sectors.insert(it, std::move(sec)) - bake.sectors.begin());
            }
            Sector& sec = bake.sectors[size_t(idx)];
            for (int v = 0; v < n; ++v)
                for (int u = 0; u < n; ++u)
                    if (inRegion({s.x * n + u, s.y * n + v}))
                        clearProbe(sec, settings, uint32_t(u), uint32_t(v));
        }
        for (size_t i = 0; i < placed.probes.size(); ++i) {
            if (info[i].state == ProbeState::Empty) continue;
            ivec2 c = placed.probes[i].column;
            ivec2 s = sectorOfColumn(c, n);
            Sector& sec = bake.sectors[size_t(bake.findSector(s))];
            const uint32_t u = uint32_t(c.x - s.x * n), v = uint32_t(c.y - s.y * n);
            sec.probes[v * uint32_t(n) + u] = info[i];
            encodeProbe(sec, uint32_t(n), u, v, &data[i * times], times);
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
