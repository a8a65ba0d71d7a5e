// Command-line checks shared by the commands (issue: "the command line tells the truth"): every
// usage error is found before any work starts and exits 2 with one line.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>
#include <utility>

namespace meridian::app {

// Applied by main.cpp to every option of a command: a value may not be empty, and a FLOAT
// option's value must be a finite number in full (CLI11's Range lets NaN through, because every
// comparison with NaN is false).
void hardenOptions(CLI::App& command);

// An output file the command will write (`--out`, `--stats`, `--exr`): not empty, not a folder,
// its parent folder exists and a file can be created there. Throws CLI::ValidationError naming
// the option and the path. An empty `path` (option not given) passes.
void checkOutputFile(const std::string& path, const std::string& option);
// An output folder (`--layers`): an existing writable folder, or a new one whose parent exists.
void checkOutputFolder(const std::string& path, const std::string& option);

// "WIDTHxHEIGHT" (or with `depth`, "WxHxD"): decimal sides in [1, max] each, no sign, no
// overflow (4294967297x1 is refused, not wrapped to 1x1). Throws CLI::ValidationError.
std::pair<uint32_t, uint32_t> parseExtent2(const std::string& text, const std::string& option,
                                           uint32_t max);
void parseExtent3(const std::string& text, const std::string& option, uint32_t max, uint32_t& x,
                  uint32_t& y, uint32_t& z);

// The memory budget of `bake`, `render` and `view` (docs/baker.md "Memory budget"): "8G",
// "512M", "300K" or plain bytes; "" is the default, half the physical memory (sysconf). Throws
// CLI::ValidationError naming `option` for anything else, or a value that is not > 0.
double memoryLimitBytes(const std::string& text, const std::string& option = "--memory-limit");

} // namespace meridian::app
