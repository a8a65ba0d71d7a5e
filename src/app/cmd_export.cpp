// `meridian export --bake FILE --dir DIR [--format png|dds]`: the sector textures as images and a
// JSON manifest (docs/bake-format.md, "Export") — what an engine imports.
#include "app/cli_checks.h"
#include "app/command.h"
#include "probes/export.h"
#include "core/log.h"

#include <fmt/format.h>

#include <memory>

namespace meridian::app {

namespace {

struct ExportOptions {
    std::string bake;
    std::string dir;
    std::string format = "png";
};

int runExport(const ExportOptions& o) {
    checkOutputFolder(o.dir, "--dir");
    const probes::Bake b = probes::readBake(o.bake);
    const probes::ExportFormat format =
        o.format == "dds" ? probes::ExportFormat::Dds : probes::ExportFormat::Png;
    const probes::ExportResult r = probes::exportBake(b, o.dir, format, o.bake);
    logInfo("exported {} sectors as {} and {}", r.images.size(), o.format, r.manifest.string());
    return 0;
}

} // namespace

MERIDIAN_COMMAND(export, "Export a bake's sector textures (PNG or DDS/BC3) and a JSON manifest",
                 [](CLI::App& cmd) {
                     auto o = std::make_shared<ExportOptions>();
                     cmd.add_option("--bake", o->bake, "The .mbake file")->required();
                     cmd.add_option("--dir", o->dir, "Output folder")->required();
                     cmd.add_option("--format", o->format,
                                    "png (RGBA8, lossless) or dds (BC3/DXT5)")
                         ->capture_default_str()
                         ->check(CLI::IsMember({"png", "dds"}));
                     return [o] { return runExport(*o); };
                 });

} // namespace meridian::app
