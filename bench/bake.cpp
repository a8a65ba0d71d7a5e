// Bake benchmark (docs/baker.md): the generated town at a size that gives about
// 30,000 navmesh probes (spacing 2 m, 8 times of day), then a brute-force grid-placement bake of a
// town of about 110,000 probes. Prints probes, seconds per stage and the total.
// `--only bounces` bakes the navmesh town with 1 bounce and with --bounces N (default 3) and
// prints the ratio of their bake times (wall clock and process CPU time). `--only encoding` bakes
// the navmesh town and prints the 8-bit encoding error over all its probes for the seed's
// encoding and the scaled cube-root one (shaders/shared/encoding.h).
// `--shards N` bakes the navmesh town (--navmesh-size, default here 120 m) with the `meridian`
// program as one process and as N shard processes plus the merge (bench/bake_shards.h).
//   bench_bake [--navmesh-size M] [--grid-size M] [--threads N] [--seed N] [--bounces N]
//              [--only navmesh|grid|bounces|encoding] [--shards N [--meridian PATH]] [--json]
#include "bake/baker.h"
#include "bench/bake_shards.h"
#include "bench/bench_report.h"
#include "core/sun.h"
#include "scene/navmesh.h"
#include "scene/scene.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

using namespace meridian;

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct RunResult {
    double bakeSeconds = 0.0, cpuSeconds = 0.0;
    std::vector<bake::ProbeFloat> irradiance;
};

// Encoding error over every baked probe: per probe, the RMS of (decoded - true) over all its
// values relative to the probe's largest value M, and the largest relative error of any value
// >= 1 % of M.
void encodingReport(const std::vector<bake::ProbeFloat>& probes) {
    struct Scheme {
        const char* name;
        double worstRms = 0.0, sumRms = 0.0, worstRel = 0.0;
    };
    Scheme schemes[2] = {{"seed: 2 (q/255)^2"}, {"scaled: M (q/255)^3, M per probe"}};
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
            for (const probes::ProbeIrradiance& t : p.times)
                for (int b = 0; b < 4; ++b)
                    for (int c = 0; c < 3; ++c) {
                        const float e = t.basis[b][c];
                        const float back =
                            s == 0 ? shared::decodeIrradiance(shared::encodeIrradiance(e))
                                   : shared::decodeIrradianceScaled(
                                         shared::encodeIrradianceScaled(e, m), m);
                        const double err = double(back - e);
                        sse += err * err;
                        ++n;
                        if (e >= 0.01f * m)
                            schemes[s].worstRel =
                                std::max(schemes[s].worstRel, std::abs(err) / double(e));
                    }
            const double rms = std::sqrt(sse / double(n)) / double(m);
            schemes[s].worstRms = std::max(schemes[s].worstRms, rms);
            schemes[s].sumRms += rms;
        }
    }
    fmt::print("encoding over {} baked probes (requirement: RMS <= 0.5 % of the probe's largest, "
               "<= 3 % for values >= 1 % of it):\n",
               count);
    for (const Scheme& s : schemes)
        fmt::print("  {:34s} RMS of the probe's largest: mean {:.3f} %, worst {:.3f} %; values "
                   ">= 1 %: worst {:.2f} %\n",
                   s.name, 100.0 * s.sumRms / double(std::max<size_t>(1, count)),
                   100.0 * s.worstRms, 100.0 * s.worstRel);
}

RunResult run(const char* label, float size, uint32_t seed, probes::Placement placement,
              int threads, bench::Report* report, uint32_t bounces = bake::kDefaultBounces,
              bool keepFloat = false) {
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
    bake::BakeRunOptions opts;
    opts.threads = threads;
    opts.quiet = true;
    opts.bounces = bounces;
    opts.keepFloat = keepFloat;
    const std::clock_t cpu0 = std::clock();
    bake::BakeResult r = bake::bakeWorld(scene, settings, opts);
    const double cpu = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
    t0 = Clock::now();
    const std::vector<uint8_t> bytes = probes::serializeBake(r.bake);
    const double serialize = since(t0);
    const bake::BakeStats& s = r.stats;
    const double total = generate + bvh + navSeconds + s.total + serialize;
    fmt::print("{}: town {} m, {} triangles, {} threads, {} bounces\n", label, size,
               flat->indices.size() / 3, s.threads, bounces);
    fmt::print("  probes: {} placed (grid {}, navmesh {}, collided {}, replaced {}), {} sectors, "
               "{} bytes\n",
               s.probes, s.gridProbes, s.navmeshProbes, s.collided, s.replaced, s.sectors,
               bytes.size());
    fmt::print("  rays: placement {:.2f} M, capture {:.1f} M, shadows {:.1f} M ({} maps)\n",
               s.raysPlacement * 1e-6, s.raysCapture * 1e-6, s.raysShadow * 1e-6, s.shadowMaps);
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
    return RunResult{s.total, cpu, std::move(r.irradiance)};
}

} // namespace

int main(int argc, char** argv) {
    bench::Report report("bench_bake", argc, argv);
    report.device("CPU (Embree + oneTBB)");
    float navSize = 500.0f, gridSize = 664.0f;
    uint32_t seed = 1;
    int threads = 0;
    uint32_t bounces = bake::kDefaultBounces;
    std::string only, meridian = bench::meridianBeside(argv[0]);
    uint32_t shards = 0;
    bool haveSize = false;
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
        else if (!std::strcmp(argv[i], "--only"))
            only = argv[i + 1];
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
    if (shards > 0)
        return report.finish(bench::benchShards(report, meridian, shards,
                                                haveSize ? navSize : 120.0f, seed, threads));
    if (only == "encoding") {
        const RunResult r = run("navmesh placement", navSize, seed, probes::Placement::Navmesh,
                                threads, nullptr, bounces, true);
        encodingReport(r.irradiance);
        return report.finish(0);
    }
    if (only == "bounces") {
        const RunResult one = run("navmesh placement", navSize, seed, probes::Placement::Navmesh,
                                  threads, &report, 1);
        const RunResult many = run("navmesh placement", navSize, seed, probes::Placement::Navmesh,
                                   threads, &report, bounces);
        fmt::print("bake time {} bounces / 1 bounce: {:.3f} (wall clock), {:.3f} (CPU time)\n",
                   bounces, many.bakeSeconds / std::max(1e-9, one.bakeSeconds),
                   many.cpuSeconds / std::max(1e-9, one.cpuSeconds));
        report.add("bounces/1 bounce: wall clock ratio",
                   many.bakeSeconds / std::max(1e-9, one.bakeSeconds), "x");
        report.add("bounces/1 bounce: CPU time ratio",
                   many.cpuSeconds / std::max(1e-9, one.cpuSeconds), "x");
        return report.finish(0);
    }
    if (only != "grid")
        run("navmesh placement", navSize, seed, probes::Placement::Navmesh, threads, &report,
            bounces);
    if (only != "navmesh")
        run("grid placement", gridSize, seed, probes::Placement::Grid, threads, &report, bounces);
    return report.finish(0);
}
