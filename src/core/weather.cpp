#include "core/weather.h"

#include "core/error.h"
#include "core/file.h"
#include "core/json.h"
#include "core/log.h"
#include "core/sun.h"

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
    if (!wraps) {
        // Keyed by the sun's elevation: clamped at both ends.
        if (!(hour > keys.front().hour)) return keys.front().value;
        if (hour >= keys.back().hour) return keys.back().value;
        auto next = std::upper_bound(keys.begin(), keys.end(), hour,
                                     [](double v, const Key& k) { return v < k.hour; });
        const Key& a = *(next - 1);
        const Key& b = *next;
        const float t = float((hour - a.hour) / (b.hour - a.hour));
        return a.value + (b.value - a.value) * t;
    }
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
    s.atmosphere.groundAlbedo = glm::mix(a.atmosphere.groundAlbedo, b.atmosphere.groundAlbedo, t);
    s.atmosphere.turbidity = glm::mix(a.atmosphere.turbidity, b.atmosphere.turbidity, t);
    s.atmosphere.ozone = glm::mix(a.atmosphere.ozone, b.atmosphere.ozone, t);
    s.physicalSky = t < 0.5f ? a.physicalSky : b.physicalSky;
    s.clouds.cover = glm::mix(a.clouds.cover, b.clouds.cover, t);
    s.clouds.transmittance = glm::mix(a.clouds.transmittance, b.clouds.transmittance, t);
    return s;
}

WeatherState evaluate(const WeatherPreset& p, double hour) {
    return evaluate(p, hour, GeoLocation{});
}

WeatherState evaluate(const WeatherPreset& p, double hour, const GeoLocation& where) {
    return evaluate(p, hour, solarPosition(where, hour).elevationDeg);
}

std::string clockKeyedWarning(const WeatherPreset& p, const GeoLocation& where) {
    if (p.version >= 2) return "";
    const GeoLocation tuned;
    auto dayOfYear = [](int month, int day) {
        static constexpr int kStart[12] = {0, 31, 59, 90, 120, 151, 181, 212, 243, 273, 304, 334};
        return kStart[std::clamp(month, 1, 12) - 1] + day;
    };
    int days = std::abs(dayOfYear(where.month, where.day) - dayOfYear(tuned.month, tuned.day));
    days = std::min(days, 365 - days);
    const double dLat = std::abs(where.latitudeDeg - tuned.latitudeDeg);
    if (dLat <= 15.0 && days <= 45) return "";
    return fmt::format("weather '{}' ({}) is a version-1 preset keyed by the clock hour, tuned for "
                       "{} N on {:02}-{:02}; at latitude {:.1f} on {:04}-{:02}-{:02} its hours do "
                       "not match the sun (use a version-2 preset, keyed by the sun's elevation: "
                       "docs/sun-and-weather.md)",
                       p.name, p.source, tuned.latitudeDeg, tuned.month, tuned.day,
                       where.latitudeDeg, where.year, where.month, where.day);
}

WeatherState evaluate(const WeatherPreset& p, double hour, double sunElevationDeg) {
    WeatherState s;
    // Version 2 reads every curve at the sun's elevation (Curve::wraps is false for them).
    if (p.version >= 2) hour = sunElevationDeg;
    s.physicalSky = p.version >= 2;
    if (!p.groundAlbedo.keys.empty()) s.atmosphere.groundAlbedo = p.groundAlbedo.evaluate(hour);
    if (!p.turbidity.keys.empty()) s.atmosphere.turbidity = p.turbidity.evaluate(hour);
    if (!p.ozone.keys.empty()) s.atmosphere.ozone = p.ozone.evaluate(hour);
    if (!p.cloudCover.keys.empty()) s.clouds.cover = p.cloudCover.evaluate(hour);
    if (!p.cloudTransmittance.keys.empty())
        s.clouds.transmittance = p.cloudTransmittance.evaluate(hour);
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
    // Version 2: keys are the sun's elevation in degrees, [-90, 90], not wrapping.
    bool elevationKeys = false;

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
        c.wraps = !elevationKeys;
        const char* keyName = elevationKeys ? "elevation" : "hour";
        if (isConstant) {
            c.keys.push_back({0.0, value(j, where)});
            return c;
        }
        if (!j.is_array() || j.empty())
            bad(where, fmt::format("expected a constant or a non-empty array of [{}, value] keys, "
                                   "got {}",
                                   keyName, j.is_array() ? "an empty array" : typeName(j)));
        for (size_t i = 0; i < j.size(); ++i) {
            const std::string at = fmt::format("{}[{}]", where, i);
            const json& key = j[i];
            if (!key.is_array() || key.size() != 2)
                bad(at, fmt::format("expected a key [{}, value]", keyName));
            if (!key[0].is_number())
                bad(at, fmt::format("{}: expected a number, got {}", keyName, typeName(key[0])));
            const double hour = key[0].get<double>();
            if (elevationKeys) {
                if (!(hour >= -90.0 && hour <= 90.0))
                    bad(at, fmt::format("elevation {} outside [-90, 90] degrees", hour));
            } else if (!(hour >= 0.0 && hour < 24.0)) {
                bad(at, fmt::format("hour {} outside [0, 24)", hour));
            }
            if (!c.keys.empty() && hour <= c.keys.back().hour)
                bad(at, fmt::format("{} {} is not after the previous key's {} (keys must be "
                                    "sorted by increasing {})",
                                    keyName, hour, c.keys.back().hour, keyName));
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
    WeatherPreset w;
    w.source = source;

    if (!root.is_object()) p.bad("", fmt::format("expected an object, got {}", typeName(root)));
    const json& version = p.field(root, "", "version");
    if (!version.is_number_integer() ||
        (version.get<int64_t>() != 1 && version.get<int64_t>() != 2))
        p.bad("version", fmt::format("unsupported version {} (this build reads versions 1 and 2)",
                                     version.is_number() ? version.dump() : typeName(version)));
    w.version = int(version.get<int64_t>());
    p.elevationKeys = w.version == 2;
    if (w.version == 1)
        p.object(
            root, "",
            {"version", "name", "description", "main_light", "sky", "fog", "rain", "exposure_ev"});
    else
        p.object(root, "",
                 {"version", "name", "description", "atmosphere", "clouds", "fog", "rain",
                  "exposure_ev"});
    const json& name = p.field(root, "", "name");
    if (!name.is_string() || name.get<std::string>().empty())
        p.bad("name", "expected a non-empty string");
    w.name = name.get<std::string>();
    if (auto it = root.find("description"); it != root.end()) {
        if (!it->is_string()) p.bad("description", "expected a string");
        w.description = it->get<std::string>();
    }

    // Version 2: the light and the sky come from the atmosphere (docs/sky.md); its parameters
    // and the clouds are optional.
    if (w.version == 2) {
        if (auto it = root.find("atmosphere"); it != root.end()) {
            const json& a = p.object(*it, "atmosphere", {"ground_albedo", "turbidity", "ozone"});
            if (a.contains("ground_albedo"))
                w.groundAlbedo = p.colour(a, "atmosphere", "ground_albedo", kUnit);
            if (a.contains("turbidity"))
                w.turbidity =
                    p.scalar(a, "atmosphere", "turbidity", Range{0.0, 50.0, false, false});
            if (a.contains("ozone"))
                w.ozone = p.scalar(a, "atmosphere", "ozone", Range{0.0, 10.0, false, false});
        }
        if (auto it = root.find("clouds"); it != root.end()) {
            const json& c = p.object(*it, "clouds", {"cover", "transmittance"});
            if (c.contains("cover")) w.cloudCover = p.scalar(c, "clouds", "cover", kUnit);
            if (c.contains("transmittance"))
                w.cloudTransmittance = p.scalar(c, "clouds", "transmittance", kUnit);
        }
    }

    static const json kNoSky;
    const json& sky = w.version == 1 ? p.field(root, "", "sky") : kNoSky;
    if (w.version == 1) {
        const json& light =
            p.object(p.field(root, "", "main_light"), "main_light", {"colour", "intensity"});
        w.mainLightColour = p.colour(light, "main_light", "colour", kNonNegative);
        w.mainLightIntensity = p.scalar(light, "main_light", "intensity", kNonNegative);
    }

    // Sky (version 1): either the three-band form (up, horizon, ground) or all six cube faces.
    if (w.version == 2) {
        // No hand-made sky: the frame computes it.
    } else if (sky.is_object() &&
               (sky.contains("up") || sky.contains("horizon") || sky.contains("ground"))) {
        // Any of the three bands picks the three-band form, so that a missing band is named.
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
    WeatherPreset w = parseWeather(readJsonText(path), path.string());
    if (w.version == 1)
        logWarn("{}: a version-1 weather preset: its curves are keyed by the clock hour (tuned for "
                "one place and season), and its light and sky are hand-made; version 2 keys them "
                "by the sun's elevation and takes light and sky from the atmosphere "
                "(docs/sun-and-weather.md)",
                path.string());
    return w;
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
