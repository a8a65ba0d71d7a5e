// `meridian sun`: the solar position (NREL SPA, geometric, no refraction) for a place, date and
// local time, as a readable line or as JSON.
#include "app/command.h"
#include "core/sun.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <memory>
#include <regex>

namespace meridian::app {

namespace {

struct SunOptions {
    GeoLocation where;
    std::string date;
    std::string time = "12:00:00";
    bool json = false;
};

// Rounds for printing: 1e-6 degree is far below the model's accuracy.
double round6(double v) {
    return std::round(v * 1e6) / 1e6;
}

int runSun(SunOptions& o) {
    GeoLocation& w = o.where;
    if (!o.date.empty()) {
        static const std::regex kDate(R"((-?\d{4})-(\d{2})-(\d{2}))");
        std::smatch m;
        if (!std::regex_match(o.date, m, kDate))
            throw CLI::ValidationError("--date", fmt::format("'{}' is not YYYY-MM-DD", o.date));
        w.year = std::stoi(m[1]);
        w.month = std::stoi(m[2]);
        w.day = std::stoi(m[3]);
    }
    static const std::regex kTime(R"((\d{1,2}):(\d{2})(?::(\d{2}(?:\.\d+)?))?)");
    std::smatch t;
    if (!std::regex_match(o.time, t, kTime))
        throw CLI::ValidationError("--time", fmt::format("'{}' is not HH:MM:SS", o.time));
    const int hour = std::stoi(t[1]);
    const int minute = std::stoi(t[2]);
    const double second = t[3].matched ? std::stod(t[3]) : 0.0;
    if (hour > 23 || minute > 59 || second >= 60.0)
        throw CLI::ValidationError(
            "--time", fmt::format("'{}' is not a time of day (00:00:00 to 23:59:59)", o.time));
    if (std::string problem = geoLocationProblem(w); !problem.empty()) {
        const char* option = problem.starts_with("latitude")    ? "--lat"
                             : problem.starts_with("longitude") ? "--lon"
                             : problem.starts_with("time zone") ? "--tz"
                                                                : "--date";
        throw CLI::ValidationError(option, problem);
    }

    const CelestialPosition sun = solarPosition(w, hour, minute, second);
    // The direction in double precision for printing (the float one is for rendering).
    const double ce = std::cos(sun.elevationDeg * M_PI / 180.0);
    const double dir[3] = {ce * std::sin(sun.azimuthDeg * M_PI / 180.0),
                           ce * std::cos(sun.azimuthDeg * M_PI / 180.0),
                           std::sin(sun.elevationDeg * M_PI / 180.0)};
    if (o.json) {
        nlohmann::ordered_json j;
        j["zenith_deg"] = round6(sun.zenithDeg);
        j["azimuth_deg"] = round6(sun.azimuthDeg);
        j["elevation_deg"] = round6(sun.elevationDeg);
        j["direction"] = {round6(dir[0]), round6(dir[1]), round6(dir[2])};
        fmt::print("{}\n", j.dump());
        return 0;
    }
    fmt::print("sun at {:04}-{:02}-{:02} {:02}:{:02}:{:05.2f} (UTC{:+g}), {:.4f}° {}, {:.4f}° {}: "
               "elevation {:.3f}°, azimuth {:.3f}° (clockwise from north), zenith {:.3f}°; "
               "direction ({:.4f}, {:.4f}, {:.4f}) east/north/up{}\n",
               w.year, w.month, w.day, hour, minute, second, w.timezoneHours,
               std::abs(w.latitudeDeg), w.latitudeDeg >= 0 ? "N" : "S", std::abs(w.longitudeDeg),
               w.longitudeDeg >= 0 ? "E" : "W", sun.elevationDeg, sun.azimuthDeg, sun.zenithDeg,
               dir[0], dir[1], dir[2], sun.elevationDeg < 0.0 ? " (below the horizon)" : "");
    return 0;
}

} // namespace

MERIDIAN_COMMAND(
    sun, "Solar position (NREL SPA) for a place, date and local time", [](CLI::App& cmd) {
        auto o = std::make_shared<SunOptions>();
        cmd.add_option("--lat", o->where.latitudeDeg, "Latitude in degrees, north positive")
            ->capture_default_str();
        cmd.add_option("--lon", o->where.longitudeDeg, "Longitude in degrees, east positive")
            ->capture_default_str();
        cmd.add_option("--date", o->date, "Date YYYY-MM-DD (default 2026-06-21)");
        cmd.add_option("--time", o->time, "Local time HH:MM:SS")->capture_default_str();
        cmd.add_option("--tz", o->where.timezoneHours, "Time zone: hours from UTC (e.g. -5)")
            ->capture_default_str();
        cmd.add_flag("--json", o->json,
                     "Print JSON: zenith_deg, azimuth_deg, "
                     "elevation_deg, direction [east, north, up]");
        return [o] { return runSun(*o); };
    });

} // namespace meridian::app
