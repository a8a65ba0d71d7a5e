// Strict JSON for configuration files (weather presets, ...): a front end over nlohmann::json
// that no input can crash or flood. It bounds the size and the nesting depth, rejects duplicate
// keys (nlohmann silently keeps the last), never quotes more than a few characters of the
// document in a message, and names the file and the field in every error
// (docs/sun-and-weather.md "Strict loading").
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

namespace meridian {

struct JsonLimits {
    size_t maxBytes = size_t(1) << 20; // a config file is a few KiB; 1 MiB is generous
    size_t maxDepth = 32;              // objects and arrays nested inside each other
};

// Parses `text` (named `source` in messages). Throws Error "SOURCE: FIELD: what" for invalid
// JSON, a document over the limits, or a key given twice in one object.
nlohmann::json parseJsonStrict(std::string_view text, const std::string& source,
                               const JsonLimits& limits = {});

// Reads a JSON file for parseJsonStrict: refuses what is not a regular file and checks the size
// before reading, so a folder, a device or a huge file is an Error naming the path.
std::string readJsonText(const std::filesystem::path& path, const JsonLimits& limits = {});

// A string for a message: at most `max` characters of `text`, quoted, with "..." when cut.
std::string quoteShort(std::string_view text, size_t max = 32);

// What a JSON value is, for messages ("a number", "an array", ...), never its content.
const char* jsonTypeName(const nlohmann::json& j);

// The value of a JSON number as it will be stored: a float. False when the number is not
// finite once converted (1e300 passes a double check and becomes inf as a float).
bool toFiniteFloat(double value, float& out);

} // namespace meridian
