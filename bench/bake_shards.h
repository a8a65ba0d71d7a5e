// bench_bake --shards N (docs/baker.md, "Shards"): the single-process bake of the town and the
// same bake as N shard processes plus the merge, all run one after the other by the `meridian`
// program beside this benchmark (or --meridian PATH), so that each has the machine to itself.
// Prints the overhead of sharding (sum of the shard times / the single time, wall clock and CPU
// time of the processes), the balance (slowest shard / mean shard), the merge time and what each
// shard recomputed (halo probes), and checks that the merged file is the single bake's bytes.
#pragma once

#include "bench/bench_report.h"
#include "core/file.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <sys/resource.h>
#include <unistd.h>
#include <vector>

namespace meridian::bench {

struct ProcessTime {
    double wall = 0.0, cpu = 0.0;
};

// Runs a shell command; wall clock and the CPU time (user + system) of the processes it ran.
inline ProcessTime timedCommand(const std::string& cmd) {
    auto cpuOfChildren = [] {
        rusage u{};
        getrusage(RUSAGE_CHILDREN, &u);
        return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
               1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
    };
    const double cpu0 = cpuOfChildren();
    const auto t0 = std::chrono::steady_clock::now();
    if (std::system(cmd.c_str()) != 0) {
        fmt::print(stderr, "bench_bake: failed: {}\n", cmd);
        std::exit(1);
    }
    return {std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
            cpuOfChildren() - cpu0};
}

inline nlohmann::json readJson(const std::filesystem::path& path) {
    const std::vector<uint8_t> bytes = readFile(path);
    return nlohmann::json::parse(std::string(bytes.begin(), bytes.end()));
}

inline std::string meridianBeside(const char* argv0) {
    std::error_code ec;
    std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec) self = argv0;
    return (self.parent_path() / "meridian").string();
}

inline int benchShards(Report& report, const std::string& meridian, uint32_t shards, float size,
                       uint32_t seed, int threads) {
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / fmt::format("bench-bake-shards-{}", getpid());
    std::filesystem::create_directories(dir);
    const std::string args = fmt::format(
        "bake --scene town --size {} --seed {} --threads {} --quiet", size, seed, threads);
    const std::string single = (dir / "single.mbake").string();
    const ProcessTime one = timedCommand(fmt::format("'{}' {} --out '{}' --stats '{}/single.json'",
                                                     meridian, args, single, dir.string()));
    const nlohmann::json oneStats = readJson(dir / "single.json");
    ProcessTime sum, slowest;
    uint64_t halo = 0;
    double fixedSum = 0.0; // world load + placement of the whole grid: what every shard repeats
    std::string parts;
    for (uint32_t i = 0; i < shards; ++i) {
        const std::string part = (dir / fmt::format("part-{}.mbake", i)).string();
        const std::string stats = (dir / fmt::format("part-{}.json", i)).string();
        const ProcessTime t =
            timedCommand(fmt::format("'{}' {} --shard {}/{} --out '{}' --stats '{}'", meridian,
                                     args, i, shards, part, stats));
        const nlohmann::json j = readJson(stats);
        halo += j["shard"]["halo_probes"].get<uint64_t>();
        fixedSum += j["seconds"]["world"].get<double>() + j["seconds"]["placement"].get<double>();
        sum.wall += t.wall;
        sum.cpu += t.cpu;
        slowest.wall = std::max(slowest.wall, t.wall);
        slowest.cpu = std::max(slowest.cpu, t.cpu);
        parts += " '" + part + "'";
    }
    const std::string merged = (dir / "merged.mbake").string();
    const ProcessTime merge =
        timedCommand(fmt::format("'{}' --quiet merge{} --out '{}'", meridian, parts, merged));
    const bool same = readFile(merged) == readFile(single);
    const uint64_t probes = oneStats["probes"]["placed"].get<uint64_t>();
    fmt::print("town {} m, {} probes, {} sectors, {} threads per process\n", size, probes,
               oneStats["sectors"].get<uint64_t>(), threads);
    fmt::print("single process: {:.2f} s wall, {:.2f} s CPU\n", one.wall, one.cpu);
    fmt::print("{} shards: sum {:.2f} s wall, {:.2f} s CPU; slowest {:.2f} s wall, {:.2f} s CPU; "
               "{} halo probes captured\n",
               shards, sum.wall, sum.cpu, slowest.wall, slowest.cpu, halo);
    fmt::print("sharding overhead (sum of shards / single): {:.3f} (wall), {:.3f} (CPU)\n",
               sum.wall / one.wall, sum.cpu / one.cpu);
    fmt::print("balance (slowest shard / mean shard, CPU): {:.3f}\n",
               slowest.cpu / (sum.cpu / shards));
    const double fixedOne =
        oneStats["seconds"]["world"].get<double>() + oneStats["seconds"]["placement"].get<double>();
    fmt::print("world load + whole-grid placement: {:.2f} s in the single bake, {:.2f} s mean per "
               "shard (wall)\n",
               fixedOne, fixedSum / shards);
    report.add("world + placement per shard, wall", fixedSum / shards, "s");
    fmt::print("merge: {:.3f} s wall, {:.3f} s CPU; merged file {} the single bake\n", merge.wall,
               merge.cpu, same ? "is byte-identical to" : "DIFFERS from");
    report.add("shards", shards, "");
    report.add("single bake wall", one.wall, "s");
    report.add("single bake CPU", one.cpu, "s");
    report.add("sum of shards / single, wall", sum.wall / one.wall, "x");
    report.add("sum of shards / single, CPU", sum.cpu / one.cpu, "x");
    report.add("slowest shard / mean shard, CPU", slowest.cpu / (sum.cpu / shards), "x");
    report.add("halo probes", double(halo), "probes");
    report.add("merge wall", merge.wall, "s");
    report.add("CPU per probe, single", one.cpu / double(std::max<uint64_t>(1, probes)), "s");
    std::filesystem::remove_all(dir);
    return same ? 0 : 1;
}

} // namespace meridian::bench
