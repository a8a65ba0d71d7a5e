// Bake benchmark (docs/baker.md): the generated town at a size that gives about
// 30,000 navmesh probes (spacing 2 m, 8 times of day), then a brute-force grid-placement bake of a
// town of about 110,000 probes. Prints probes, seconds per stage and the total.
// `--only bounces` bakes the navmesh town with 1 bounce and with --bounces N (default 6) and
// prints the ratio of their bake times (wall clock and process CPU time). `--only encoding` bakes
// the navmesh town and prints the 8-bit encoding error over all its probes for the seed's
// encoding and the file's scaled cube-root one (shaders/shared/encoding.h), read back from the
// bake. `--only far-field` bakes the navmesh town at --far metres (default 1000) and at each
// distance of --capture-distance (a comma-separated list; default: the default distance) and
// prints, per distance, the upper-direction energy it loses, the bake-time ratio far / it and
// its CPU time against the first distance of the list. `--only sky` bakes the navmesh town and
// prints the sky set's encoding error (read back from the bake) and, at --sky-points probes
// (default 24) and as many points midway between two probes, the sky term of each renderer
// combination (world AO alone, probe sky alone, probe sky x AO / AO at the probes) against the
// Monte Carlo reference's unit-sky irradiance with the same bounces (docs/renderer.md, "The sky in
// the probes").
// `--only basis` compares probe bases at a sample of the navmesh town's probes (--navmesh-size,
// default here 60 m) against the Monte Carlo reference for random normals (bench/bake_basis.h,
// docs/probe-basis.md): --probes N (16), --normals N (24), --samples N (2048), --sky-weight W
// (0.15).
// `--device both` bakes the navmesh town on the CPU and with the GPU path (docs/baker.md, "GPU
// bake": relight and projection sums as Vulkan compute) and prints the per-stage seconds of both,
// their ratio and how many file bytes differ; `--device gpu` bakes with the GPU path only.
// `--shards N` bakes the navmesh town (--navmesh-size, default here 120 m) with the `meridian`
// program as one process and as N shard processes plus the merge (bench/bake_shards.h).
//   bench_bake [--navmesh-size M] [--grid-size M] [--threads N] [--seed N] [--bounces N]
//              [--only navmesh|grid|bounces|encoding|far-field|sky|basis]
//              [--capture-distance M[,M...]] [--far M] [--sky-points N]
//              [--probes N] [--normals N] [--samples N] [--sky-weight W]
//              [--shards N [--meridian PATH]] [--device cpu|gpu|both] [--json]
#include "bake/baker.h"
#include "bake/reference.h"
#include "bench/bake_basis.h"
#include "bench/bake_shards.h"
#include "bench/bench_report.h"
#include "core/sun.h"
#include "render/world_ao.h"
#include "scene/navmesh.h"
#include "scene/scene.h"
#include "shaders/shared/basis.h"
#include "shaders/shared/probe_sky.h"
#include "tools/bake_gpu.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <functional>
#include <map>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

using namespace meridian;
using scene::generateTown;
using scene::NavMesh;
using scene::RayScene;
using scene::TownParams;

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct RunResult {
    double bakeSeconds = 0.0, cpuSeconds = 0.0;
    std::vector<bake::ProbeFloat> irradiance;
    probes::Bake bake;
    bake::BakeStats stats;
};

// What the file holds for a probe at baked time t: its sector's bytes decoded with its PSCL scale.
probes::ProbeIrradiance storedValue(const probes::Bake& bake, ivec2 column, uint32_t t) {
    const int n = int(bake.settings.sectorProbes);
    const ivec2 s(column.x / n, column.y / n);
    const probes::Sector& sec = bake.sectors[size_t(bake.findSector(s))];
    return probes::decodeProbe(sec, uint32_t(n), uint32_t(column.x - s.x * n),
                               uint32_t(column.y - s.y * n), t);
}

// Encoding error over every baked probe: per probe, the RMS of (decoded - true) over all its
// values relative to the probe's largest value M, and the largest relative error of any value
// >= 1 % of M. The seed's curve is encoded here for comparison; the scaled one is read back from
// the bake as written (probes::decodeProbe of its sectors and PSCL scales).
void encodingReport(const std::vector<bake::ProbeFloat>& probes, const probes::Bake& bake,
                    bench::Report& report) {
    struct Scheme {
        const char* name;
        double worstRms = 0.0, sumRms = 0.0, worstRel = 0.0;
    };
    Scheme schemes[2] = {{"seed: 2 (q/255)^2"}, {"file: M (q/255)^3, M per probe"}};
    size_t count = 0;
    for (const bake::ProbeFloat& p : probes) {
        if (p.state != probes::ProbeState::Baked) continue;
        float m = 0.0f;
        for (const probes::ProbeIrradiance& t : p.times)
            for (int b = 0; b < 4; ++b)
                for (int c = 0; c < 3; ++c) m = std::max(m, t.basis[b][c]);
        if (!(m > 0.0f)) continue;
        ++count;
        for (int s = 0; s < 2; ++s) {
            double sse = 0.0;
            size_t n = 0;
            for (size_t ti = 0; ti < p.times.size(); ++ti) {
                const probes::ProbeIrradiance& t = p.times[ti];
                const probes::ProbeIrradiance stored =
                    s == 1 ? storedValue(bake, p.column, uint32_t(ti)) : t;
                for (int b = 0; b < 4; ++b)
                    for (int c = 0; c < 3; ++c) {
                        const float e = t.basis[b][c];
                        const float back =
                            s == 0 ? shared::decodeIrradiance(shared::encodeIrradiance(e))
                                   : stored.basis[b][c];
                        const double err = double(back - e);
                        sse += err * err;
                        ++n;
                        if (e >= 0.01f * m)
                            schemes[s].worstRel =
                                std::max(schemes[s].worstRel, std::abs(err) / double(e));
                    }
            }
            const double rms = std::sqrt(sse / double(n)) / double(m);
            schemes[s].worstRms = std::max(schemes[s].worstRms, rms);
            schemes[s].sumRms += rms;
        }
    }
    fmt::print("encoding over {} baked probes (requirement: RMS <= 0.5 % of the probe's largest, "
               "<= 3 % for values >= 1 % of it):\n",
               count);
    for (const Scheme& s : schemes) {
        const double mean = 100.0 * s.sumRms / double(std::max<size_t>(1, count));
        fmt::print("  {:34s} RMS of the probe's largest: mean {:.3f} %, worst {:.3f} %; values "
                   ">= 1 %: worst {:.2f} %\n",
                   s.name, mean, 100.0 * s.worstRms, 100.0 * s.worstRel);
        const std::string l = s.name;
        report.add(l + ": RMS of the probe's largest, mean", mean, "%");
        report.add(l + ": RMS of the probe's largest, worst probe", 100.0 * s.worstRms, "%");
        report.add(l + ": worst relative error, values >= 1 %", 100.0 * s.worstRel, "%");
    }
}

// Called with the world while it is alive (the sky report traces the reference in it).
using AfterBake =
    std::function<void(const bake::BakeScene&, const probes::BakeSettings&, const RunResult&)>;

RunResult run(const char* label, float size, uint32_t seed, probes::Placement placement,
              int threads, bench::Report* report, uint32_t bounces = bake::kDefaultBounces,
              bool keepFloat = false, float captureDistance = 0.0f,
              bake::detail::ShadingDevice* device = nullptr, const AfterBake& after = nullptr) {
    auto t0 = Clock::now();
    World world = generateTown(TownParams{seed, size});
    const double generate = since(t0);
    t0 = Clock::now();
    auto flat = std::make_unique<FlatScene>(flatten(world));
    auto rays = std::make_unique<RayScene>(*flat);
    const double bvh = since(t0);
    std::unique_ptr<NavMesh> nav;
    double navSeconds = 0.0;
    if (placement == probes::Placement::Navmesh) {
        t0 = Clock::now();
        nav = std::make_unique<NavMesh>(NavMesh::build(world));
        navSeconds = since(t0);
    }
    bake::BakeScene scene;
    scene.world = &world;
    scene.flat = flat.get();
    scene.rays = rays.get();
    scene.navmesh = nav.get();
    const GeoLocation where = world.location;
    scene.lightDirection = [where](double h) { return mainLight(where, h).direction; };
    probes::BakeSettings settings;
    settings.placement = placement;
    if (captureDistance > 0.0f) settings.captureDistance = captureDistance;
    bake::BakeRunOptions opts;
    opts.threads = threads;
    opts.quiet = true;
    opts.bounces = bounces;
    opts.keepFloat = keepFloat;
    opts.device = device;
    const std::clock_t cpu0 = std::clock();
    bake::BakeResult r = bake::bakeWorld(scene, settings, opts);
    const double cpu = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
    t0 = Clock::now();
    const std::vector<uint8_t> bytes = probes::serializeBake(r.bake);
    const double serialize = since(t0);
    const bake::BakeStats& s = r.stats;
    const double total = generate + bvh + navSeconds + s.total + serialize;
    fmt::print("{}: town {} m, {} triangles, {} threads, {} bounces, capture distance {} m\n",
               label, size, flat->indices.size() / 3, s.threads, bounces, settings.captureDistance);
    fmt::print("  probes: {} placed (grid {}, navmesh {}, collided {}, replaced {}), {} sectors, "
               "{} bytes\n",
               s.probes, s.gridProbes, s.navmeshProbes, s.collided, s.replaced, s.sectors,
               bytes.size());
    fmt::print("  rays: placement {:.2f} M, capture {:.1f} M, shadows {:.1f} M ({} maps)\n",
               s.raysPlacement * 1e-6, s.raysCapture * 1e-6, s.raysShadow * 1e-6, s.shadowMaps);
    fmt::print("  shadow maps: {:.1f} M texels in all, peak {:.1f} MiB in one batch\n",
               s.shadowMapTexels * 1e-6, double(s.shadowMapPeakBytes) / (1024.0 * 1024.0));
    fmt::print("  seconds: generate {:.2f}, BVH {:.2f}, navmesh {:.2f} | placement {:.2f}, "
               "capture {:.2f}, shadows {:.2f}, relight {:.2f}, projection {:.2f}, pack {:.2f}, "
               "serialize {:.2f}\n",
               generate, bvh, navSeconds, s.placement, s.capture, s.shadows, s.relight,
               s.projection, s.pack, serialize);
    fmt::print("  bake {:.2f} s (placement to pack), total {:.2f} s (world included), "
               "{:.0f} probes/s\n",
               s.total, total, s.probes / std::max(1e-9, s.total));
    fmt::print("  bake CPU time {:.2f} s (all threads)\n", cpu);
    std::fflush(stdout);
    if (report) {
        const std::string l = label;
        report->add(l + ": probes", double(s.probes), "probes");
        report->add(l + ": bake", s.total, "s");
        report->add(l + ": total", total, "s");
        report->add(l + ": throughput", s.probes / std::max(1e-9, s.total), "probes/s");
        report->add(l + ": bake CPU", cpu, "s");
    }
    RunResult out{s.total, cpu, std::move(r.irradiance), std::move(r.bake), s};
    if (after) after(scene, settings, out);
    return out;
}

// The sky set as the file holds it (SKYS) for a probe column.
probes::ProbeIrradiance storedSky(const probes::Bake& bake, ivec2 column) {
    const int n = int(bake.settings.sectorProbes);
    const ivec2 s(column.x / n, column.y / n);
    const probes::Sector& sec = bake.sectors[size_t(bake.findSector(s))];
    return probes::decodeProbeSky(sec, uint32_t(n), uint32_t(column.x - s.x * n),
                                  uint32_t(column.y - s.y * n));
}

// The sky set's encoding error over every baked probe, as encodingReport measures the probes'
// (the file's per-probe scale, and one fixed scale kSkyScaleMax for comparison).
void skyEncodingReport(const std::vector<bake::ProbeFloat>& probes, const probes::Bake& bake,
                       bench::Report& report) {
    double sumRms[2] = {0, 0}, worstRms[2] = {0, 0}, worstRel[2] = {0, 0};
    size_t count = 0;
    for (const bake::ProbeFloat& p : probes) {
        if (p.state != probes::ProbeState::Baked) continue;
        float m = 0.0f;
        for (int b = 0; b < 4; ++b)
            for (int c = 0; c < 3; ++c) m = std::max(m, p.sky.basis[b][c]);
        if (!(m > 0.0f)) continue;
        ++count;
        const probes::ProbeIrradiance stored = storedSky(bake, p.column);
        for (int k = 0; k < 2; ++k) {
            double sse = 0.0;
            for (int b = 0; b < 4; ++b)
                for (int c = 0; c < 3; ++c) {
                    const float e = p.sky.basis[b][c];
                    const float back =
                        k == 0 ? stored.basis[b][c]
                               : shared::decodeIrradianceScaled(
                                     shared::encodeIrradianceScaled(e, shared::kSkyScaleMax),
                                     shared::kSkyScaleMax);
                    const double err = double(back - e);
                    sse += err * err;
                    if (e >= 0.01f * m) worstRel[k] = std::max(worstRel[k], std::abs(err) / e);
                }
            const double rms = std::sqrt(sse / 12.0) / double(m);
            sumRms[k] += rms;
            worstRms[k] = std::max(worstRms[k], rms);
        }
    }
    const char* names[2] = {"sky set, file: M (q/255)^3, M per probe",
                            "sky set, one fixed scale 4 (q/255)^3"};
    fmt::print("sky-set encoding over {} baked probes:\n", count);
    for (int k = 0; k < 2; ++k) {
        const double mean = 100.0 * sumRms[k] / double(std::max<size_t>(1, count));
        fmt::print("  {:40s} RMS of the probe's largest: mean {:.3f} %, worst {:.3f} %; values "
                   ">= 1 %: worst {:.2f} %\n",
                   names[k], mean, 100.0 * worstRms[k], 100.0 * worstRel[k]);
        report.add(std::string(names[k]) + ": RMS of the probe's largest, mean", mean, "%");
        report.add(std::string(names[k]) + ": worst relative error, values >= 1 %",
                   100.0 * worstRel[k], "%");
    }
}

// Squared error and reference sums of one renderer combination.
struct SkyScore {
    double sse = 0.0, model = 0.0, reference = 0.0;
    size_t n = 0;
    void add(vec3 m, vec3 r) {
        for (int c = 0; c < 3; ++c) {
            sse += double(m[c] - r[c]) * double(m[c] - r[c]);
            model += m[c];
            reference += r[c];
            ++n;
        }
    }
    double rms() const {
        return std::sqrt(sse / double(std::max<size_t>(1, n))) * double(n) /
               std::max(1e-12, reference);
    }
    double bias() const { return model / std::max(1e-12, reference) - 1.0; }
};

// The sky term's combinations against the reference's unit-sky irradiance per basis direction,
// at probes and midway between two neighbouring probes (where the AO refinement can act). The
// ambient cube of a uniform unit sky (per pi) is U = (1/2, 1/2, 1/2, 1/2, 1, 0) (docs/sky.md).
void skyCombinationReport(const bake::BakeScene& scene, const probes::BakeSettings& settings,
                          const RunResult& r, uint32_t bounces, uint32_t points,
                          bench::Report& report) {
    render::WorldAoTexture ao;
    ao.blurred = r.bake.maps.aoBlurred;
    ao.top = r.bake.maps.aoTop;
    const render::WorldAoSettings aoSettings;
    auto aoAt = [&](vec3 p, vec3 n) { return render::evaluateWorldAo(ao, aoSettings, p, n); };
    const vec3 h(0.5f);
    auto uniformCube = [&](vec3 n) {
        return shared::skyAmbientCube(n, h, h, h, h, vec3(1.0f), vec3(0.0f));
    };
    std::vector<const bake::ProbeFloat*> baked;
    std::map<std::pair<int, int>, const bake::ProbeFloat*> byColumn;
    for (const bake::ProbeFloat& p : r.irradiance)
        if (p.state == probes::ProbeState::Baked) {
            baked.push_back(&p);
            byColumn[{p.column.x, p.column.y}] = &p;
        }
    const char* names[3] = {"world AO x ambient cube (seed)", "probe sky",
                            "probe sky x AO/AO_probes"};
    SkyScore atProbe[3], between[3];
    const vec3 light = bake::bakeLightDirection(scene, 12.0);
    const uint32_t samples = 1024;
    uint32_t done = 0, mids = 0;
    for (size_t k = 0; k < baked.size() && done < points;
         k += std::max<size_t>(1, baked.size() / points)) {
        const bake::ProbeFloat& p = *baked[k];
        ++done;
        const bake::ReferenceResult ref =
            bake::referenceIrradiance(scene, settings, p.position, light, samples, 7, bounces);
        const probes::ProbeIrradiance sky = storedSky(r.bake, p.column);
        for (int i = 0; i < 4; ++i) {
            const vec3 b = shared::basisDirection(i);
            atProbe[0].add(aoAt(p.position, b) * uniformCube(b), ref.sky[size_t(i)]);
            atProbe[1].add(sky.basis[size_t(i)], ref.sky[size_t(i)]);
            atProbe[2].add(sky.basis[size_t(i)], ref.sky[size_t(i)]); // AO ratio 1 at the probe
        }
        // Midway to the east neighbour when its height is within 1 m (bilinear weights 1/2).
        auto it = byColumn.find({p.column.x + 1, p.column.y});
        if (it == byColumn.end() || std::abs(it->second->position.z - p.position.z) > 1.0f)
            continue;
        const bake::ProbeFloat& q = *it->second;
        const vec3 m = 0.5f * (p.position + q.position);
        const bake::ReferenceResult refM =
            bake::referenceIrradiance(scene, settings, m, light, samples, 7, bounces);
        const probes::ProbeIrradiance skyQ = storedSky(r.bake, q.column);
        ++mids;
        for (int i = 0; i < 4; ++i) {
            const vec3 b = shared::basisDirection(i);
            const vec3 s = 0.5f * (sky.basis[size_t(i)] + skyQ.basis[size_t(i)]);
            const float aoM = aoAt(m, b);
            const float aoProbes = 0.5f * (aoAt(p.position, b) + aoAt(q.position, b));
            between[0].add(aoM * uniformCube(b), refM.sky[size_t(i)]);
            between[1].add(s, refM.sky[size_t(i)]);
            between[2].add(s * std::min(aoM / std::max(aoProbes, 0.05f), 2.0f),
                           refM.sky[size_t(i)]);
        }
    }
    fmt::print("sky term vs the Monte Carlo reference ({} bounces, {} samples per direction), "
               "RMS of the error / mean reference, and bias:\n",
               bounces, samples);
    for (int c = 0; c < 3; ++c) {
        fmt::print("  {:34s} at {} probes: RMS {:.1f} %, bias {:+.1f} %; midway at {} points: "
                   "RMS {:.1f} %, bias {:+.1f} %\n",
                   names[c], done, 100.0 * atProbe[c].rms(), 100.0 * atProbe[c].bias(), mids,
                   100.0 * between[c].rms(), 100.0 * between[c].bias());
        report.add(std::string(names[c]) + ": RMS at probes", 100.0 * atProbe[c].rms(), "%");
        report.add(std::string(names[c]) + ": RMS midway", 100.0 * between[c].rms(), "%");
    }
}

// The far field (docs/baker.md, "Capture"): the upper-direction energy (basis directions 0..2,
// all times and channels) that a bake at the default capture distance loses against the same
// bake at `far` metres, over all baked probes (total, and per probe: mean, 95th percentile,
// worst), and the same for the sky set (which a short capture distance over-counts: geometry
// beyond it is taken as sky).
void farFieldReport(const RunResult& near, const RunResult& far, bench::Report& report,
                    const std::string& label) {
    auto upper = [](const probes::ProbeIrradiance& e) {
        double s = 0.0;
        for (int b = 0; b < 3; ++b) s += double(e.basis[b].x + e.basis[b].y + e.basis[b].z);
        return s;
    };
    double totalNear = 0.0, totalFar = 0.0, skyNear = 0.0, skyFar = 0.0;
    std::vector<double> loss;
    for (size_t i = 0; i < near.irradiance.size() && i < far.irradiance.size(); ++i) {
        const bake::ProbeFloat& a = near.irradiance[i];
        const bake::ProbeFloat& b = far.irradiance[i];
        if (a.state != probes::ProbeState::Baked || b.state != probes::ProbeState::Baked ||
            a.column != b.column)
            continue;
        double en = 0.0, ef = 0.0;
        for (size_t t = 0; t < a.times.size(); ++t)
            en += upper(a.times[t]), ef += upper(b.times[t]);
        totalNear += en;
        totalFar += ef;
        skyNear += upper(a.sky);
        skyFar += upper(b.sky);
        if (ef > 0.0) loss.push_back((ef - en) / ef);
    }
    std::sort(loss.begin(), loss.end());
    const double mean =
        loss.empty() ? 0.0 : std::accumulate(loss.begin(), loss.end(), 0.0) / double(loss.size());
    const double p95 = loss.empty() ? 0.0 : loss[std::min(loss.size() - 1, loss.size() * 95 / 100)];
    const double worst = loss.empty() ? 0.0 : loss.back();
    const double total = totalFar > 0.0 ? (totalFar - totalNear) / totalFar : 0.0;
    const double sky = skyFar > 0.0 ? (skyNear - skyFar) / skyFar : 0.0;
    fmt::print("far field over {} probes: upper-direction sun energy lost {:.2f} % in total; per "
               "probe mean {:.2f} %, 95th percentile {:.2f} %, worst {:.2f} %; sky set "
               "over-counted by {:.2f} %\n",
               loss.size(), 100.0 * total, 100.0 * mean, 100.0 * p95, 100.0 * worst, 100.0 * sky);
    fmt::print("bake time far / default: {:.3f} (wall clock), {:.3f} (CPU time)\n",
               far.bakeSeconds / std::max(1e-9, near.bakeSeconds),
               far.cpuSeconds / std::max(1e-9, near.cpuSeconds));
    report.add(label + ": far field: upper energy lost, total", 100.0 * total, "%");
    report.add(label + ": far field: upper energy lost, probe mean", 100.0 * mean, "%");
    report.add(label + ": far field: upper energy lost, probe p95", 100.0 * p95, "%");
    report.add(label + ": far field: upper energy lost, worst probe", 100.0 * worst, "%");
    report.add(label + ": far field: sky set over-counted", 100.0 * sky, "%");
    report.add(label + ": far field: CPU time ratio",
               far.cpuSeconds / std::max(1e-9, near.cpuSeconds), "x");
}

// "48,64": the capture distances of --capture-distance (0 for an empty or bad item: the default).
std::vector<float> parseDistances(const char* text) {
    std::vector<float> out;
    for (const char* p = text; *p;) {
        char* end = nullptr;
        out.push_back(std::max(0.0f, std::strtof(p, &end)));
        p = end == p ? p + 1 : end;
        while (*p == ',') ++p;
    }
    if (out.empty()) out.push_back(0.0f);
    return out;
}

// `--device both`: the same bake on the CPU and with the GPU path, stage by stage.
int compareDevices(float size, uint32_t seed, int threads, uint32_t bounces,
                   bench::Report& report) {
    gfx::ContextPtr ctx = gfx::createContext({});
    report.device(fmt::format("CPU (Embree + oneTBB) and {}", gfx::describeDevice(ctx->info)));
    tools::GpuShading gpu(*ctx);
    const RunResult c = run("navmesh placement, CPU", size, seed, probes::Placement::Navmesh,
                            threads, &report, bounces);
    const RunResult g = run("navmesh placement, GPU", size, seed, probes::Placement::Navmesh,
                            threads, &report, bounces, false, 0.0f, &gpu);
    const std::vector<uint8_t> a = probes::serializeBake(c.bake), b = probes::serializeBake(g.bake);
    size_t differ = a.size() == b.size() ? 0 : std::max(a.size(), b.size());
    for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) differ += a[i] != b[i];
    fmt::print("GPU: {} ({} sub-batches, peak {:.1f} MiB of device memory in one)\n",
               gfx::describeDevice(ctx->info), gpu.subBatches(),
               double(gpu.peakBytes()) / 1048576.0);
    fmt::print("{:12s} {:>10s} {:>10s} {:>8s}\n", "stage", "CPU s", "GPU path s", "CPU/GPU");
    const std::pair<const char*, double bake::BakeStats::*> stages[] = {
        {"capture", &bake::BakeStats::capture}, {"shadows", &bake::BakeStats::shadows},
        {"relight", &bake::BakeStats::relight}, {"projection", &bake::BakeStats::projection},
        {"pack", &bake::BakeStats::pack},       {"total", &bake::BakeStats::total}};
    for (const auto& [name, field] : stages) {
        const double x = c.stats.*field, y = g.stats.*field;
        fmt::print("{:12s} {:10.3f} {:10.3f} {:8.2f}\n", name, x, y, x / std::max(1e-9, y));
        report.add(fmt::format("{}: CPU", name), x, "s");
        report.add(fmt::format("{}: GPU path", name), y, "s");
    }
    const double rc = c.stats.relight + c.stats.projection,
                 rg = g.stats.relight + g.stats.projection;
    fmt::print("relight + projection: CPU {:.3f} s, GPU path {:.3f} s, speed-up {:.2f}\n", rc, rg,
               rc / std::max(1e-9, rg));
    fmt::print("file bytes that differ: {} of {}\n", differ, a.size());
    report.add("relight + projection speed-up", rc / std::max(1e-9, rg), "x");
    report.add("file bytes that differ", double(differ), "bytes");
    return differ == 0 ? 0 : 1;
}

// --only basis: the town's baked probe positions (a 1-bounce bake at noon: placement does not
// depend on either), then bench::basisReport on the same world.
int basisBench(float size, uint32_t seed, int threads, const bench::BasisBenchOptions& o,
               bench::Report& report) {
    World world = generateTown(TownParams{seed, size});
    const FlatScene flat = flatten(world);
    const RayScene rays(flat);
    const NavMesh nav = NavMesh::build(world);
    bake::BakeScene scene;
    scene.world = &world;
    scene.flat = &flat;
    scene.rays = &rays;
    scene.navmesh = &nav;
    const GeoLocation where = world.location;
    scene.lightDirection = [where](double h) { return mainLight(where, h).direction; };
    probes::BakeSettings settings;
    settings.times = {12.0f};
    bake::BakeRunOptions opts;
    opts.threads = threads;
    opts.quiet = true;
    opts.bounces = 1;
    opts.keepFloat = true;
    const bake::BakeResult r = bake::bakeWorld(scene, settings, opts);
    std::vector<vec3> positions;
    for (const bake::ProbeFloat& p : r.irradiance)
        if (p.state == probes::ProbeState::Baked) positions.push_back(p.position);
    fmt::print("basis: town {} m, {} baked probes\n", size, positions.size());
    bench::basisReport(scene, positions, o, report);
    return 0;
}

// --only far-field: every distance of the list against one bake at --far; CPU time against
// the first distance.
int farFieldBench(float navSize, uint32_t seed, int threads, uint32_t bounces,
                  const std::vector<float>& captureDistances, float farDistance,
                  bench::Report& report) {
    const RunResult far = run("navmesh placement, far", navSize, seed, probes::Placement::Navmesh,
                              threads, &report, bounces, true, farDistance);
    double firstCpu = 0.0;
    for (float d : captureDistances) {
        const std::string label = fmt::format("navmesh placement, {} m", d);
        const RunResult near = run(label.c_str(), navSize, seed, probes::Placement::Navmesh,
                                   threads, &report, bounces, true, d);
        if (firstCpu == 0.0) firstCpu = near.cpuSeconds;
        farFieldReport(near, far, report, label);
        fmt::print("CPU time {} m / {} m: {:.3f}\n", d, captureDistances.front(),
                   near.cpuSeconds / std::max(1e-9, firstCpu));
        report.add(label + ": CPU time / first distance", near.cpuSeconds / firstCpu, "x");
    }
    return 0;
}

// --only bounces: 1 bounce against --bounces N, wall clock and process CPU time.
int bouncesBench(float navSize, uint32_t seed, int threads, uint32_t bounces,
                 bench::Report& report) {
    const RunResult one =
        run("navmesh placement", navSize, seed, probes::Placement::Navmesh, threads, &report, 1);
    const RunResult many = run("navmesh placement", navSize, seed, probes::Placement::Navmesh,
                               threads, &report, bounces);
    fmt::print("bake time {} bounces / 1 bounce: {:.3f} (wall clock), {:.3f} (CPU time)\n", bounces,
               many.bakeSeconds / std::max(1e-9, one.bakeSeconds),
               many.cpuSeconds / std::max(1e-9, one.cpuSeconds));
    report.add("bounces/1 bounce: wall clock ratio",
               many.bakeSeconds / std::max(1e-9, one.bakeSeconds), "x");
    report.add("bounces/1 bounce: CPU time ratio", many.cpuSeconds / std::max(1e-9, one.cpuSeconds),
               "x");
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    bench::Report report("bench_bake", argc, argv);
    report.device("CPU (Embree + oneTBB)");
    float navSize = 500.0f, gridSize = 664.0f;
    uint32_t seed = 1;
    int threads = 0;
    uint32_t bounces = bake::kDefaultBounces;
    std::string only, device = "cpu", meridian = bench::meridianBeside(argv[0]);
    uint32_t shards = 0;
    bool haveSize = false;
    std::vector<float> captureDistances{0.0f}; // 0: the default
    float farDistance = 1000.0f;
    uint32_t skyPoints = 24;
    bench::BasisBenchOptions basis;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!std::strcmp(argv[i], "--navmesh-size"))
            navSize = std::strtof(argv[i + 1], nullptr), haveSize = true;
        else if (!std::strcmp(argv[i], "--shards"))
            shards = uint32_t(std::atoi(argv[i + 1]));
        else if (!std::strcmp(argv[i], "--meridian"))
            meridian = argv[i + 1];
        else if (!std::strcmp(argv[i], "--grid-size"))
            gridSize = std::strtof(argv[i + 1], nullptr);
        else if (!std::strcmp(argv[i], "--threads"))
            threads = std::atoi(argv[i + 1]);
        else if (!std::strcmp(argv[i], "--seed"))
            seed = uint32_t(std::atoi(argv[i + 1]));
        else if (!std::strcmp(argv[i], "--bounces"))
            bounces = uint32_t(std::atoi(argv[i + 1]));
        else if (!std::strcmp(argv[i], "--capture-distance"))
            captureDistances = parseDistances(argv[i + 1]);
        else if (!std::strcmp(argv[i], "--far"))
            farDistance = std::strtof(argv[i + 1], nullptr);
        else if (!std::strcmp(argv[i], "--sky-points"))
            skyPoints = uint32_t(std::atoi(argv[i + 1]));
        else if (!std::strcmp(argv[i], "--probes"))
            basis.probes = uint32_t(std::atoi(argv[i + 1]));
        else if (!std::strcmp(argv[i], "--normals"))
            basis.normals = uint32_t(std::atoi(argv[i + 1]));
        else if (!std::strcmp(argv[i], "--samples"))
            basis.samples = uint32_t(std::atoi(argv[i + 1]));
        else if (!std::strcmp(argv[i], "--sky-weight"))
            basis.skyWeight = std::strtof(argv[i + 1], nullptr);
        else if (!std::strcmp(argv[i], "--only"))
            only = argv[i + 1];
        else if (!std::strcmp(argv[i], "--device"))
            device = argv[i + 1];
        else {
            fmt::print(stderr, "bench_bake: unknown option {}\n", argv[i]);
            return report.finish(2);
        }
    }
    if (bounces < 1 || bounces > bake::kMaxBounces) {
        fmt::print(stderr, "bench_bake: --bounces {} is not in [1, {}]\n", bounces,
                   bake::kMaxBounces);
        return report.finish(2);
    }
    if (device != "cpu" && device != "gpu" && device != "both") {
        fmt::print(stderr, "bench_bake: --device {} is not cpu, gpu or both\n", device);
        return report.finish(2);
    }
    if (device == "both")
        return report.finish(compareDevices(navSize, seed, threads, bounces, report));
    if (device == "gpu") {
        gfx::ContextPtr ctx = gfx::createContext({});
        report.device(gfx::describeDevice(ctx->info));
        tools::GpuShading gpu(*ctx);
        run("navmesh placement, GPU", navSize, seed, probes::Placement::Navmesh, threads, &report,
            bounces, false, 0.0f, &gpu);
        return report.finish(0);
    }
    if (shards > 0)
        return report.finish(bench::benchShards(report, meridian, shards,
                                                haveSize ? navSize : 120.0f, seed, threads));
    if (only == "basis") {
        basis.bounces = bounces;
        return report.finish(basisBench(haveSize ? navSize : 60.0f, seed, threads, basis, report));
    }
    if (only == "encoding") {
        const RunResult r = run("navmesh placement", navSize, seed, probes::Placement::Navmesh,
                                threads, nullptr, bounces, true);
        encodingReport(r.irradiance, r.bake, report);
        return report.finish(0);
    }
    if (only == "sky") {
        run("navmesh placement", navSize, seed, probes::Placement::Navmesh, threads, nullptr,
            bounces, true, captureDistances.front(), nullptr,
            [&](const bake::BakeScene& scene, const probes::BakeSettings& settings,
                const RunResult& r) {
                skyEncodingReport(r.irradiance, r.bake, report);
                skyCombinationReport(scene, settings, r, bounces, skyPoints, report);
            });
        return report.finish(0);
    }
    if (only == "far-field")
        return report.finish(
            farFieldBench(navSize, seed, threads, bounces, captureDistances, farDistance, report));
    if (only == "bounces")
        return report.finish(bouncesBench(navSize, seed, threads, bounces, report));
    if (only != "grid")
        run("navmesh placement", navSize, seed, probes::Placement::Navmesh, threads, &report,
            bounces);
    if (only != "navmesh")
        run("grid placement", gridSize, seed, probes::Placement::Grid, threads, &report, bounces);
    return report.finish(0);
}
