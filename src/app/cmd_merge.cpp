// `meridian merge PARTS... --out X`: the parts of a sharded bake (`bake --shard I/N`) combined
// into the file the single-process bake writes, byte for byte (docs/baker.md, "Shards").
#include "app/cli_checks.h"
#include "app/command.h"
#include "core/file.h"
#include "core/lock.h"
#include "core/log.h"
#include "probes/merge.h"

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <memory>

namespace meridian::app {

namespace {

struct MergeOptions {
    std::vector<std::string> parts;
    std::string out;
    double lockWait = 600.0;
};

int runMerge(const MergeOptions& o) {
    if (o.parts.empty()) throw CLI::ValidationError("PARTS", "at least one part is required");
    if (o.out.empty()) throw CLI::ValidationError("--out", "is required (FILE.mbake)");
    checkOutputFile(o.out, "--out");
    std::error_code ec;
    for (const std::string& p : o.parts)
        if (std::filesystem::equivalent(p, o.out, ec))
            throw CLI::ValidationError("--out", fmt::format("'{}' is one of the parts", o.out));
    const auto t0 = std::chrono::steady_clock::now();
    // One writer at a time (docs/baker.md, "One writer at a time"); the parts are checked and
    // merged in memory before anything is written, and the file is renamed into place whole.
    WriterLock lock(o.out, o.lockWait);
    removeStaleTemporaries(o.out);
    std::vector<std::filesystem::path> paths(o.parts.begin(), o.parts.end());
    probes::MergeStats stats;
    const probes::Bake merged = probes::mergeParts(paths, &stats);
    const std::vector<uint8_t> bytes = probes::serializeBake(merged);
    writeFileAtomic(o.out, bytes);
    logInfo("merged {} parts: {} sectors, {} replaced probes linked across parts; {} bytes -> {} "
            "({:.2f} s)",
            stats.parts, stats.sectors, stats.crossLinks, bytes.size(), o.out,
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    return 0;
}

} // namespace

MERIDIAN_COMMAND(merge, "Merge the parts of a sharded bake (bake --shard I/N) into one .mbake",
                 [](CLI::App& cmd) {
                     auto o = std::make_shared<MergeOptions>();
                     cmd.add_option("PARTS", o->parts, "The N partial bakes, in any order");
                     cmd.add_option("--out", o->out, "The .mbake file to write");
                     cmd.add_option("--lock-wait", o->lockWait,
                                    "Seconds to wait while another process writes the same file "
                                    "(0: fail at once)")
                         ->capture_default_str()
                         ->check(CLI::Range(0.0, 86400.0));
                     return [o] { return runMerge(*o); };
                 });

} // namespace meridian::app
