// `meridian export --bake FILE --dir DIR [--format png|dds|ktx2] [--compress none|bc6h]`: the
// sector textures as images and a JSON manifest (docs/export.md) — what an engine imports.
#include "app/cli_checks.h"
#include "app/command.h"
#include "core/log.h"
#include "probes/export.h"

#include <fmt/format.h>

#include <memory>

namespace meridian::app {

namespace {

struct ExportOptions {
    std::string bake;
    std::string dir;
    std::string format = "png";
    std::string compress = "none";
};

int runExport(const ExportOptions& o) {
    checkOutputFolder(o.dir, "--dir");
    // Checked before the bake is read: a usage error, whatever the file.
    if (o.compress != "none" && o.format == "png")
        throw CLI::ValidationError("--compress",
                                   fmt::format("{} needs --format dds or ktx2 (PNG is lossless "
                                               "only)",
                                               o.compress));
    const probes::Bake b = probes::readBake(o.bake);
    const probes::ExportFormat format = o.format == "dds"    ? probes::ExportFormat::Dds
                                        : o.format == "ktx2" ? probes::ExportFormat::Ktx2
                                                             : probes::ExportFormat::Png;
    const probes::ExportCompression compression =
        o.compress == "bc6h" ? probes::ExportCompression::Bc6h : probes::ExportCompression::None;
    const probes::ExportResult r = probes::exportBake(b, o.dir, format, compression, o.bake);
    logInfo("exported {} sectors as {}{} and {}", r.images.size(), o.format,
            compression == probes::ExportCompression::Bc6h
                ? " (BC6H grey planes: 12 values, 4 scales, one per basis direction)"
                : " (RGBA8, lossless)",
            r.manifest.string());
    if (r.error)
        logInfo("BC6H relative error on {} values (>= 1 % of their probe's largest): median "
                "{:.2f} %, 95th percentile {:.2f} %, max {:.2f} %",
                r.error->values, 100.0 * r.error->median, 100.0 * r.error->p95,
                100.0 * r.error->max);
    return 0;
}

} // namespace

MERIDIAN_COMMAND(export, "Export a bake's sector textures (PNG, DDS or KTX2) and a JSON manifest",
                 [](CLI::App& cmd) {
                     auto o = std::make_shared<ExportOptions>();
                     cmd.add_option("--bake", o->bake, "The .mbake file")->required();
                     cmd.add_option("--dir", o->dir, "Output folder")->required();
                     cmd.add_option("--format", o->format,
                                    "png, dds (DX10 header) or ktx2; RGBA8, lossless, unless "
                                    "--compress")
                         ->capture_default_str()
                         ->check(CLI::IsMember({"png", "dds", "ktx2"}));
                     cmd.add_option("--compress", o->compress,
                                    "none, or bc6h (dds or ktx2 only; prints its error)")
                         ->capture_default_str()
                         ->check(CLI::IsMember({"none", "bc6h"}));
                     return [o] { return runExport(*o); };
                 });

} // namespace meridian::app
