#include "core/weather.h"

#include "core/error.h"
#include "core/file.h"
#include "core/json.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <optional>
#include <set>

namespace meridian {

namespace fs = std::filesystem;
using nlohmann::json;

// ---- curves ---------------------------------------------------------------------------------

namespace {
double wrapHour(double hour) {
    double h = std::fmod(hour, 24.0);
    if (h < 0.0) h += 24.0;
    return h >= 24.0 ? 0.0 : h;
}
} // namespace

template <typename T>
T Curve<T>::evaluate(double hour) const {
    if (keys.empty()) return T{};
    if (keys.size() == 1) return keys.front().value;
    const double h = wrapHour(hour);
    // First key after h; if none (or h before the first key), the segment wraps through
    // midnight, from the last key to the first key of the next day.
    auto next = std::upper_bound(keys.begin(), keys.end(), h,
                                 [](double v, const Key& k) { return v < k.hour; });
    const Key* a;
    const Key* b;
    double ha, hb, x = h;
    if (next == keys.begin() || next == keys.end()) {
        a = &keys.back();
        b = &keys.front();
        ha = a->hour;
        hb = b->hour + 24.0;
        if (x < ha) x += 24.0;
    } else {
        a = &*(next - 1);
        b = &*next;
        ha = a->hour;
        hb = b->hour;
    }
    const float t = float((x - ha) / (hb - ha));
    return a->value + (b->value - a->value) * t;
}

template struct Curve<float>;
template struct Curve<vec3>;

vec3 AmbientCube::evaluate(vec3 n) const {
    const vec3 n2 = n * n;
    return n2.x * faces[n.x >= 0.0f ? kPosX : kNegX] + n2.y * faces[n.y >= 0.0f ? kPosY : kNegY] +
           n2.z * faces[n.z >= 0.0f ? kPosZ : kNegZ];
}

float WeatherState::exposureMultiplier() const {
    return std::exp2(exposureEv);
}

WeatherState mix(const WeatherState& a, const WeatherState& b, float t) {
    WeatherState s;
    s.mainLightColour = glm::mix(a.mainLightColour, b.mainLightColour, t);
    s.mainLightIntensity = glm::mix(a.mainLightIntensity, b.mainLightIntensity, t);
    for (int f = 0; f < 6; ++f) s.sky.faces[f] = glm::mix(a.sky.faces[f], b.sky.faces[f], t);
    s.fog.scattering = glm::mix(a.fog.scattering, b.fog.scattering, t);
    s.fog.absorption = glm::mix(a.fog.absorption, b.fog.absorption, t);
    s.fog.heightFalloff = glm::mix(a.fog.heightFalloff, b.fog.heightFalloff, t);
    s.fog.anisotropy = glm::mix(a.fog.anisotropy, b.fog.anisotropy, t);
    s.fog.noise = glm::mix(a.fog.noise, b.fog.noise, t);
    s.fog.noiseScale = glm::mix(a.fog.noiseScale, b.fog.noiseScale, t);
    s.fog.wind = glm::mix(a.fog.wind, b.fog.wind, t);
    s.rain = glm::mix(a.rain, b.rain, t);
    s.wetness = glm::mix(a.wetness, b.wetness, t);
    s.exposureEv = glm::mix(a.exposureEv, b.exposureEv, t);
    return s;
}

WeatherState evaluate(const WeatherPreset& p, double hour) {
    WeatherState s;
    s.mainLightColour = p.mainLightColour.evaluate(hour);
    s.mainLightIntensity = p.mainLightIntensity.evaluate(hour);
    for (int f = 0; f < 6; ++f) s.sky.faces[f] = p.sky[f].evaluate(hour);
    if (p.fogFromCoefficients) {
        s.fog.scattering = p.fogScattering.evaluate(hour);
        s.fog.absorption = p.fogAbsorption.evaluate(hour);
    } else {
        // Grey extinction `density`, of which the fraction albedo * colour (per channel)
        // scatters and the rest is absorbed.
        const float density = p.fogDensity.evaluate(hour);
        const vec3 scatterFraction = p.fogAlbedo.evaluate(hour) * p.fogColour.evaluate(hour);
        s.fog.scattering = density * scatterFraction;
        s.fog.absorption = density * (vec3(1.0f) - scatterFraction);
    }
    s.fog.heightFalloff = p.fogHeightFalloff.evaluate(hour);
    s.fog.anisotropy = p.fogAnisotropy.evaluate(hour);
    if (!p.fogNoise.keys.empty()) s.fog.noise = p.fogNoise.evaluate(hour);
    if (!p.fogNoiseScale.keys.empty()) s.fog.noiseScale = p.fogNoiseScale.evaluate(hour);
    if (!p.fogWind.keys.empty()) s.fog.wind = p.fogWind.evaluate(hour);
    s.rain = p.rain.evaluate(hour);
    s.wetness = p.wetness.evaluate(hour);
    s.exposureEv = p.exposureEv.evaluate(hour);
    return s;
}

// ---- parsing ---------------------------------------------------------------------------------

namespace {

// An allowed interval for values; the text is how messages describe it.
struct Range {
    double lo, hi;
    bool loOpen, hiOpen;
    bool contains(double v) const {
        return std::isfinite(v) && (loOpen ? v > lo : v >= lo) && (hiOpen ? v < hi : v <= hi);
    }
    std::string text() const {
        auto bound = [](double b) {
            return std::isinf(b) ? std::string("inf") : fmt::format("{}", b);
        };
        return fmt::format("{}{}, {}{}", loOpen ? "(" : "[", bound(lo), bound(hi),
                           hiOpen ? ")" : "]");
    }
};
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr Range kNonNegative{0.0, kInf, false, true};
constexpr Range kUnit{0.0, 1.0, false, false};
constexpr Range kAnisotropy{-1.0, 1.0, true, true};
constexpr Range kExposure{-20.0, 20.0, false, false};
constexpr Range kPositive{0.0, kInf, true, true};
constexpr Range kAnyFinite{-kInf, kInf, true, true};

const char* typeName(const json& j) {
    return jsonTypeName(j);
}

class Parser {
  public:
    explicit Parser(std::string source) : source_(std::move(source)) {}

    [[noreturn]] void bad(const std::string& where, const std::string& what) const {
        if (where.empty()) fail("{}: {}", source_, what);
        fail("{}: {}: {}", source_, where, what);
    }

    const json& object(const json& j, const std::string& where,
                       std::initializer_list<const char*> allowed) const {
        if (!j.is_object()) bad(where, fmt::format("expected an object, got {}", typeName(j)));
        for (auto it = j.begin(); it != j.end(); ++it) {
            bool known = false;
            for (const char* a : allowed) known = known || it.key() == a;
            if (!known) {
                std::string list;
                for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
                bad(where,
                    fmt::format("unknown field {} (expected: {})", quoteShort(it.key()), list));
            }
        }
        return j;
    }

    const json& field(const json& obj, const std::string& where, const char* name) const {
        auto it = obj.find(name);
        if (it == obj.end()) bad(where, fmt::format("missing field '{}'", name));
        return *it;
    }

    static std::string join(const std::string& where, const std::string& name) {
        return where.empty() ? name : where + "." + name;
    }

    double number(const json& j, const std::string& where, const Range& range,
                  const char* what) const {
        if (!j.is_number()) bad(where, fmt::format("expected a number, got {}", typeName(j)));
        const double v = j.get<double>();
        // Checked as the float it is stored as: 1e300 is a finite double but an infinite float.
        float f = 0.0f;
        if (!toFiniteFloat(v, f) || !range.contains(double(f)))
            bad(where, fmt::format("{} {} outside {} (as a float)", what, v, range.text()));
        return double(f);
    }

    float scalarValue(const json& j, const std::string& where, const Range& range) const {
        return float(number(j, where, range, "value"));
    }

    vec3 colourValue(const json& j, const std::string& where, const Range& range) const {
        if (!j.is_array() || j.size() != 3)
            bad(where, fmt::format("expected a colour [r, g, b], got {}",
                                   j.is_array() ? fmt::format("an array of {}", j.size())
                                                : std::string(typeName(j))));
        vec3 c;
        for (int i = 0; i < 3; ++i)
            c[i] = float(number(j[i], fmt::format("{}[{}]", where, i), range, "component"));
        return c;
    }

    // A curve: a constant (a number, or a colour) or an array of [hour, value] keys.
    template <typename T, typename ValueFn>
    Curve<T> curve(const json& j, const std::string& where, bool isConstant, ValueFn value) const {
        Curve<T> c;
        if (isConstant) {
            c.keys.push_back({0.0, value(j, where)});
            return c;
        }
        if (!j.is_array() || j.empty())
            bad(where,
                fmt::format("expected a constant or a non-empty array of [hour, value] keys, "
                            "got {}",
                            j.is_array() ? "an empty array" : typeName(j)));
        for (size_t i = 0; i < j.size(); ++i) {
            const std::string at = fmt::format("{}[{}]", where, i);
            const json& key = j[i];
            if (!key.is_array() || key.size() != 2) bad(at, "expected a key [hour, value]");
            if (!key[0].is_number())
                bad(at, fmt::format("hour: expected a number, got {}", typeName(key[0])));
            const double hour = key[0].get<double>();
            if (!(hour >= 0.0 && hour < 24.0))
                bad(at, fmt::format("hour {} outside [0, 24)", hour));
            if (!c.keys.empty() && hour <= c.keys.back().hour)
                bad(at, fmt::format("hour {} is not after the previous key's {} (keys must be "
                                    "sorted by increasing hour)",
                                    hour, c.keys.back().hour));
            c.keys.push_back({hour, value(key[1], at)});
        }
        return c;
    }

    ScalarCurve scalar(const json& obj, const std::string& where, const char* name,
                       const Range& range) const {
        const std::string at = join(where, name);
        const json& j = field(obj, where, name);
        return curve<float>(j, at, j.is_number(), [&](const json& v, const std::string& w) {
            return scalarValue(v, w, range);
        });
    }

    ColourCurve colour(const json& obj, const std::string& where, const char* name,
                       const Range& range) const {
        const std::string at = join(where, name);
        const json& j = field(obj, where, name);
        // A constant colour is [r, g, b] (numbers); a curve is an array of arrays.
        const bool constant = j.is_array() && !j.empty() && j[0].is_number();
        return curve<vec3>(j, at, constant, [&](const json& v, const std::string& w) {
            return colourValue(v, w, range);
        });
    }

  private:
    std::string source_;
};

} // namespace

WeatherPreset parseWeather(const std::string& text, const std::string& source) {
    Parser p(source);
    // Size and depth limits, duplicate keys, short messages (core/json.h).
    const json root = parseJsonStrict(text, source);
    p.object(root, "",
             {"version", "name", "description", "main_light", "sky", "fog", "rain", "exposure_ev"});
    WeatherPreset w;
    w.source = source;

    const json& version = p.field(root, "", "version");
    if (!version.is_number_integer() || version.get<int64_t>() != 1)
        p.bad("version", fmt::format("unsupported version {} (this build reads version 1)",
                                     version.is_number() ? version.dump() : typeName(version)));
    const json& name = p.field(root, "", "name");
    if (!name.is_string() || name.get<std::string>().empty())
        p.bad("name", "expected a non-empty string");
    w.name = name.get<std::string>();
    if (auto it = root.find("description"); it != root.end()) {
        if (!it->is_string()) p.bad("description", "expected a string");
        w.description = it->get<std::string>();
    }

    const json& light =
        p.object(p.field(root, "", "main_light"), "main_light", {"colour", "intensity"});
    w.mainLightColour = p.colour(light, "main_light", "colour", kNonNegative);
    w.mainLightIntensity = p.scalar(light, "main_light", "intensity", kNonNegative);

    // Sky: either the three-band form (up, horizon, ground) or all six cube faces.
    const json& sky = p.field(root, "", "sky");
    // Any of the three bands picks the three-band form, so that a missing band is named as such.
    if (sky.is_object() &&
        (sky.contains("up") || sky.contains("horizon") || sky.contains("ground"))) {
        p.object(sky, "sky", {"up", "horizon", "ground"});
        const ColourCurve up = p.colour(sky, "sky", "up", kNonNegative);
        const ColourCurve horizon = p.colour(sky, "sky", "horizon", kNonNegative);
        const ColourCurve ground = p.colour(sky, "sky", "ground", kNonNegative);
        w.sky = {horizon, horizon, horizon, horizon, up, ground};
    } else {
        p.object(sky, "sky", {"+x", "-x", "+y", "-y", "+z", "-z"});
        static constexpr const char* kFaces[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};
        for (int f = 0; f < 6; ++f) w.sky[f] = p.colour(sky, "sky", kFaces[f], kNonNegative);
    }

    const json& fog = p.field(root, "", "fog");
    if (fog.is_object() && (fog.contains("scattering") || fog.contains("absorption"))) {
        p.object(fog, "fog",
                 {"scattering", "absorption", "height_falloff", "anisotropy", "noise",
                  "noise_scale", "wind"});
        w.fogFromCoefficients = true;
        w.fogScattering = p.colour(fog, "fog", "scattering", kNonNegative);
        w.fogAbsorption = p.colour(fog, "fog", "absorption", kNonNegative);
    } else {
        p.object(fog, "fog",
                 {"density", "colour", "albedo", "height_falloff", "anisotropy", "noise",
                  "noise_scale", "wind"});
        w.fogDensity = p.scalar(fog, "fog", "density", kNonNegative);
        w.fogColour = p.colour(fog, "fog", "colour", kUnit);
        w.fogAlbedo = p.scalar(fog, "fog", "albedo", kUnit);
    }
    w.fogHeightFalloff = p.scalar(fog, "fog", "height_falloff", kNonNegative);
    w.fogAnisotropy = p.scalar(fog, "fog", "anisotropy", kAnisotropy);
    // Optional: density noise and the wind that moves it (absent: smooth fog in still air).
    if (fog.contains("noise")) w.fogNoise = p.scalar(fog, "fog", "noise", kUnit);
    if (fog.contains("noise_scale"))
        w.fogNoiseScale = p.scalar(fog, "fog", "noise_scale", kPositive);
    if (fog.contains("wind")) w.fogWind = p.colour(fog, "fog", "wind", kAnyFinite);

    const json& rain = p.object(p.field(root, "", "rain"), "rain", {"intensity", "wetness"});
    w.rain = p.scalar(rain, "rain", "intensity", kUnit);
    w.wetness = p.scalar(rain, "rain", "wetness", kUnit);

    w.exposureEv = p.scalar(root, "", "exposure_ev", kExposure);
    return w;
}

WeatherPreset loadWeather(const std::string& nameOrPath) {
    fs::path path;
    if (nameOrPath.ends_with(".json")) {
        path = nameOrPath;
    } else {
        const bool plainName =
            !nameOrPath.empty() && std::all_of(nameOrPath.begin(), nameOrPath.end(), [](char c) {
                return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
            });
        std::vector<std::string> names = weatherPresetNames();
        if (!plainName || std::find(names.begin(), names.end(), nameOrPath) == names.end())
            fail("weather '{}': no such preset (presets: {}; or give a path ending in .json)",
                 nameOrPath, fmt::join(names, ", "));
        path = dataPath("weather/" + nameOrPath + ".json");
    }
    return parseWeather(readJsonText(path), path.string());
}

std::vector<std::string> weatherPresetNames() {
    const fs::path dir = dataPath("weather");
    std::vector<std::string> names;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec))
        if (entry.is_regular_file() && entry.path().extension() == ".json")
            names.push_back(entry.path().stem().string());
    if (ec) fail("{}: cannot list presets: {}", dir.string(), ec.message());
    std::sort(names.begin(), names.end());
    return names;
}

} // namespace meridian
