// The `meridian` command: parses the subcommand, runs it, and turns every error into one line on
// stderr and a non-zero exit code (1 for runtime errors, 2 for usage errors).
#include "app/cli_checks.h"
#include "app/command.h"
#include "core/error.h"
#include "core/log.h"
#include "gfx/context.h"

#include <fmt/format.h>

#include <algorithm>
#include <malloc.h>

namespace meridian::app {

std::vector<CommandInfo>& commandRegistry() {
    static std::vector<CommandInfo> registry;
    return registry;
}

} // namespace meridian::app

int main(int argc, char** argv) {
    using namespace meridian;
    using namespace meridian::app;

    // lavapipe allocates large buffers every frame; keeping them mapped stops glibc from handing
    // them back to the kernel each time (frame times swing by ~3x otherwise; docs/design.md, "Dependencies").
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);

    CLI::App cli{"Meridian: deferred normalized irradiance probes and time-of-day lighting"};
    cli.require_subcommand(1);
    cli.set_version_flag("--version", std::function<std::string()>([] {
                             return std::string("meridian ") + MERIDIAN_VERSION +
                                    "\nvulkan device: " + gfx::describeDefaultDevice();
                         }));
    bool quiet = false;
    bool verbose = false;
    cli.add_flag("-q,--quiet", quiet, "Print only warnings and errors");
    cli.add_flag("-v,--verbose", verbose, "Print debug messages");

    std::vector<CommandInfo> commands = commandRegistry();
    std::sort(commands.begin(), commands.end(),
              [](const CommandInfo& a, const CommandInfo& b) { return a.name < b.name; });
    std::vector<std::pair<CLI::App*, CommandAction>> actions;
    for (const CommandInfo& info : commands) {
        CLI::App* sub = cli.add_subcommand(info.name, info.description);
        sub->fallthrough();
        actions.emplace_back(sub, info.setup(*sub));
        hardenOptions(*sub); // no empty values, no NaN (app/cli_checks.h)
    }

    try {
        cli.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return cli.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return cli.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return cli.exit(e);
    } catch (const CLI::ParseError& e) {
        // One line: what was wrong, and where to look.
        fmt::print(stderr, "meridian: error: {} (see meridian --help)\n", e.what());
        return kExitUsage;
    }
    if (quiet) setLogLevel(LogLevel::Warn);
    if (verbose) setLogLevel(LogLevel::Debug);

    try {
        for (auto& [sub, action] : actions)
            if (sub->parsed()) return action();
    } catch (const CLI::ParseError& e) {
        fmt::print(stderr, "meridian: error: {}\n", e.what());
        return kExitUsage;
    } catch (const Error& e) {
        fmt::print(stderr, "meridian: error: {}\n", e.what());
        return kExitError;
    } catch (const std::exception& e) {
        fmt::print(stderr, "meridian: error: {}\n", e.what());
        return kExitError;
    }
    return kExitError;
}
