// Subcommands of `meridian` register themselves: each src/app/cmd_NAME.cpp defines one with
// MERIDIAN_COMMAND, so adding a command never touches main.cpp.
//
//   MERIDIAN_COMMAND(sun, "Solar position for a place, date and time", [](CLI::App& cmd) {
//       auto opts = std::make_shared<Options>();
//       cmd.add_option("--lat", opts->lat, "Latitude in degrees")->required();
//       return [opts] { return runSun(*opts); };   // the action, run after parsing; returns exit code
//   });
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace meridian::app {

using CommandAction = std::function<int()>;
using CommandSetup = std::function<CommandAction(CLI::App&)>;

struct CommandInfo {
    std::string name;
    std::string description;
    CommandSetup setup;
};

std::vector<CommandInfo>& commandRegistry();

struct CommandRegistrar {
    CommandRegistrar(std::string name, std::string description, CommandSetup setup) {
        commandRegistry().push_back({std::move(name), std::move(description), std::move(setup)});
    }
};

// Exit codes: 0 success, 1 a runtime error (bad input file, failed bake, ...), 2 bad usage.
constexpr int kExitError = 1;
constexpr int kExitUsage = 2;

} // namespace meridian::app

#define MERIDIAN_COMMAND(name, description, ...)                                                   \
    static ::meridian::app::CommandRegistrar meridianCommand_##name(#name, description, __VA_ARGS__)
