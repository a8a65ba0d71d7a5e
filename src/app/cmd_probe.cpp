// `meridian probe --bake FILE --at X,Y,Z --time H [--normal X,Y,Z] [--weather W] [--strict]
// [--json]`: the probe nearest to a point, how far it is, its 4 basis irradiances at an hour
// (blended between the two nearest baked times as the runtime does, shaders/shared/encoding.h),
// de-normalized for a weather when asked, and the main light's direction then.
// `meridian probe --bake FILE --all --format csv|json [--weather W]`: every probe of the bake with
// its values at every baked hour (one row per probe: as many as `info` counts).
//
// What a probe's record holds is written once, in probeRecord(): the single-probe JSON, the --all
// JSON and the --all CSV (whose columns are that record flattened) all come from it.
#include "app/command.h"
#include "app/day_light.h"
#include "core/error.h"
#include "core/log.h"
#include "core/sun.h"
#include "core/weather.h"
#include "probes/bakefile.h"
#include "probes/lights.h"
#include "shaders/shared/basis.h"
#include "shaders/shared/probe_sky.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <memory>
#include <optional>
#include <sstream>

namespace meridian::app {

namespace {

using Json = nlohmann::ordered_json;

struct ProbeOptions {
    std::string bake;
    std::string at;
    std::string normal;
    double time = 12.0;
    bool json = false;
    bool strict = false;
    std::string weather;
    bool all = false;
    std::string format = "csv";
    bool formatGiven = false;
};

vec3 parseVec3(const std::string& text, const char* option) {
    std::stringstream ss(text);
    std::string item;
    std::vector<float> v;
    while (std::getline(ss, item, ',')) {
        try {
            size_t used = 0;
            v.push_back(std::stof(item, &used));
            if (used != item.size() || !std::isfinite(v.back())) throw std::invalid_argument(item);
        } catch (const std::exception&) {
            throw CLI::ValidationError(option, fmt::format("'{}' is not X,Y,Z", text));
        }
    }
    if (v.size() != 3) throw CLI::ValidationError(option, fmt::format("'{}' is not X,Y,Z", text));
    return vec3(v[0], v[1], v[2]);
}

Json arr(vec3 v) {
    return {v.x, v.y, v.z};
}

const char* stateName(probes::ProbeState s) {
    switch (s) {
    case probes::ProbeState::Baked:
        return "baked";
    case probes::ProbeState::Replaced:
        return "replaced";
    default:
        return "empty";
    }
}

Json basisJson(const probes::ProbeIrradiance& e, vec3 scale) {
    Json a = Json::array();
    for (const vec3& v : e.basis) a.push_back(arr(v * scale));
    return a;
}

// The one record of a probe: where it is and what it holds at every baked hour (normalized, and
// de-normalized for `weather` when given). Fields added here reach every output format.
Json probeRecord(const probes::Bake& b, const probes::ProbeLocation& loc,
                 const WeatherPreset* weather) {
    const probes::Sector& sector = b.sectors[size_t(loc.sector)];
    const uint32_t n = b.settings.sectorProbes;
    const probes::ProbeInfo& info = sector.probes[loc.probe.y * n + loc.probe.x];
    Json j;
    j["position"] = arr(loc.position);
    j["sector"] = {loc.sectorIndex.x, loc.sectorIndex.y};
    j["index"] = {loc.probe.x, loc.probe.y};
    j["column"] = {loc.column.x, loc.column.y};
    j["state"] = stateName(info.state);
    Json normalized, denormalized;
    for (uint32_t t = 0; t < b.timeCount(); ++t) {
        const float hour = b.settings.times[t];
        const std::string key = fmt::format("{:g}", hour);
        const probes::ProbeIrradiance e =
            probes::decodeProbe(sector, n, loc.probe.x, loc.probe.y, t);
        normalized[key] = basisJson(e, vec3(1.0f));
        if (weather)
            denormalized[key] =
                basisJson(e, dayLight(dayLightSource(b), *weather, hour).irradiance);
    }
    j["irradiance"] = normalized;
    if (weather) j["irradiance_weather"] = denormalized;
    return j;
}

// A record's leaves as CSV columns: names joined with '.', array elements by index.
void flatten(const Json& j, const std::string& name, std::vector<std::string>* names,
             std::vector<std::string>* values) {
    if (j.is_object() || j.is_array()) {
        size_t i = 0;
        for (auto it = j.begin(); it != j.end(); ++it, ++i) {
            const std::string key = j.is_object() ? it.key() : std::to_string(i);
            flatten(*it, name.empty() ? key : name + "." + key, names, values);
        }
        return;
    }
    if (names) names->push_back(name);
    values->push_back(j.is_string() ? j.get<std::string>() : j.dump());
}

std::string csvLine(const std::vector<std::string>& cells) {
    std::string s;
    for (size_t i = 0; i < cells.size(); ++i) s += (i ? "," : "") + cells[i];
    return s + "\n";
}

// The weather's light at an hour with its ambient cube: a version-2 weather's cube comes from the
// sky pass, so it takes a (lavapipe or GPU) context, made only then.
DayLight weatherLight(const probes::Bake& b, const WeatherPreset& weather, double hour) {
    DayLight dl = dayLight(dayLightSource(b), weather, hour);
    if (dl.hasSky) return dl;
    gfx::ContextPtr ctx = gfx::createContext({});
    DaySky sky(*ctx);
    return dayLight(dayLightSource(b), weather, hour, &sky);
}

// The sky set de-normalized by the weather's sky as the renderer does where probes exist
// (shaders/shared/probe_sky.h probeSkyDenormalization), per basis direction.
probes::ProbeIrradiance skyForWeather(const probes::ProbeIrradiance& sky, const DayLight& dl) {
    probes::ProbeIrradiance out;
    for (int i = 0; i < 4; ++i)
        out.basis[size_t(i)] =
            sky.basis[size_t(i)] * shared::probeSkyDenormalization(shared::basisDirection(i),
                                                                   dl.sky[0], dl.sky[1], dl.sky[2],
                                                                   dl.sky[3], dl.sky[4]);
    return out;
}

// Every stored probe, in file order (sectors by (j, i), probes by (v, u)).
int dumpAll(const ProbeOptions& o, const probes::Bake& b, const WeatherPreset* weather) {
    const uint32_t n = b.settings.sectorProbes;
    Json all = Json::array();
    for (size_t s = 0; s < b.sectors.size(); ++s)
        for (uint32_t v = 0; v < n; ++v)
            for (uint32_t u = 0; u < n; ++u) {
                const probes::Sector& sec = b.sectors[s];
                const probes::ProbeInfo& info = sec.probes[v * n + u];
                if (info.state == probes::ProbeState::Empty) continue;
                probes::ProbeLocation loc;
                loc.sector = int(s);
                loc.sectorIndex = sec.index;
                loc.probe = uvec2(u, v);
                loc.column = ivec2(sec.index.x * int(n) + int(u), sec.index.y * int(n) + int(v));
                loc.position = probes::columnPosition(b, loc.column, info.z);
                all.push_back(probeRecord(b, loc, weather));
            }
    if (o.format == "json") {
        Json j;
        j["bake"] = o.bake;
        j["times"] = b.settings.times;
        j["weather"] = weather ? Json(weather->name) : Json();
        j["count"] = all.size();
        j["probes"] = std::move(all);
        fmt::print("{}\n", j.dump());
        return 0;
    }
    std::string out;
    for (size_t i = 0; i < all.size(); ++i) {
        std::vector<std::string> names, values;
        flatten(all[i], "", i == 0 ? &names : nullptr, &values);
        if (i == 0) out += csvLine(names);
        out += csvLine(values);
    }
    fmt::print("{}", out);
    return 0;
}

int runProbe(const ProbeOptions& o) {
    if (o.all == !o.at.empty())
        throw CLI::ValidationError("--at", "give either --at X,Y,Z or --all");
    if (o.formatGiven && !o.all) throw CLI::ValidationError("--format", "is for --all only");
    if (o.all && (o.json || !o.normal.empty() || o.strict))
        throw CLI::ValidationError("--all", "takes --format csv|json, not --json, --normal or "
                                            "--strict");
    const std::optional<vec3> at =
        o.all ? std::nullopt : std::optional<vec3>(parseVec3(o.at, "--at"));
    vec3 normal(0.0f);
    if (!o.normal.empty()) {
        normal = parseVec3(o.normal, "--normal");
        if (glm::length(normal) < 1e-6f)
            throw CLI::ValidationError("--normal", "must not be the zero vector");
        normal = glm::normalize(normal);
    }
    const std::optional<WeatherPreset> weather =
        o.weather.empty() ? std::nullopt : std::optional<WeatherPreset>(loadWeather(o.weather));
    const probes::Bake b = probes::readBake(o.bake);
    if (o.all) return dumpAll(o, b, weather ? &*weather : nullptr);

    const probes::ProbeLocation loc = probes::nearestProbe(b, *at);
    if (loc.sector < 0) fail("{}: the bake holds no probe", o.bake);
    const float distance = glm::length(loc.position - *at);
    // Beyond two spacings the point is not among the probes at all (outside the baked area, or
    // far above it): the answer is a probe, but not the light at that point.
    const float limit = 2.0f * b.settings.spacing;
    if (distance > limit) {
        const std::string what = fmt::format(
            "{}: the nearest probe to ({:g}, {:g}, {:g}) is {:.1f} m away at ({:.1f}, {:.1f}, "
            "{:.1f}), more than two probe spacings ({:g} m): the point is outside the baked probes",
            o.bake, at->x, at->y, at->z, distance, loc.position.x, loc.position.y, loc.position.z,
            limit);
        if (o.strict) fail("{}", what);
        logWarn("{}", what);
    }
    const probes::ProbeIrradiance e =
        probes::probeAtHour(b, b.sectors[size_t(loc.sector)], loc.probe.x, loc.probe.y, o.time);
    const vec3 light =
        probes::lightAtHour(b.lights, b.settings.times, b.location, o.time).direction;
    const Json record = probeRecord(b, loc, nullptr);
    const probes::Sector& sector = b.sectors[size_t(loc.sector)];
    const bool hasSky = sector.hasSky();
    const probes::ProbeIrradiance sky =
        probes::decodeProbeSky(sector, b.settings.sectorProbes, loc.probe.x, loc.probe.y);

    Json j;
    for (const char* k : {"position", "sector", "index"}) j[k] = record[k];
    j["distance"] = distance;
    Json basis = Json::array();
    for (int i = 0; i < 4; ++i) basis.push_back(arr(shared::basisDirection(i)));
    j["basis"] = basis;
    j["basis_kind"] = b.settings.basis == 1 ? "sh1" : "seed"; // docs/probe-basis.md
    j["irradiance"] = basisJson(e, vec3(1.0f));
    // The sky set (SKYS): irradiance from a sky of unit radiance / pi, the same at every hour.
    j["sky"] = hasSky ? basisJson(sky, vec3(1.0f)) : Json();
    vec3 ne(0.0f);
    if (!o.normal.empty()) {
        ne = shared::reconstructIrradianceFor(int(b.settings.basis), normal, e.basis[0], e.basis[1],
                                              e.basis[2], e.basis[3]);
        j["normal_irradiance"] = arr(ne);
    }
    j["main_light"] = {{"direction", arr(light)}};
    j["state"] = record["state"];
    vec3 L(0.0f);
    if (weather) {
        // Step 6 of docs/bake-format.md, "Evaluating a probe", at the asked hour.
        const DayLight dl = hasSky && o.json ? weatherLight(b, *weather, o.time)
                                             : dayLight(dayLightSource(b), *weather, o.time);
        L = dl.irradiance;
        j["weather"] = {
            {"name", weather->name}, {"light_irradiance", arr(L)}, {"irradiance", basisJson(e, L)}};
        if (!o.normal.empty()) j["weather"]["normal_irradiance"] = arr(ne * L);
        if (hasSky && dl.hasSky) {
            // The two parts of the ambient light where the probe stands and their sum, per basis
            // direction (docs/renderer.md, "The sky in the probes"): what to compare with a path
            // tracer's sun + sky.
            const probes::ProbeIrradiance skyW = skyForWeather(sky, dl);
            probes::ProbeIrradiance sum;
            for (size_t i = 0; i < 4; ++i) sum.basis[i] = e.basis[i] * L + skyW.basis[i];
            Json cube = Json::array();
            for (const vec3& c : dl.sky) cube.push_back(arr(c));
            j["weather"]["ambient_cube"] = cube;
            j["weather"]["sun_bounce"] = basisJson(e, L);
            j["weather"]["sky"] = basisJson(skyW, vec3(1.0f));
            j["weather"]["total"] = basisJson(sum, vec3(1.0f));
        }
    }
    if (o.json) {
        fmt::print("{}\n", j.dump());
        return 0;
    }
    const probes::ProbeInfo& info =
        b.sectors[size_t(loc.sector)].probes[loc.probe.y * b.settings.sectorProbes + loc.probe.x];
    fmt::print("probe sector ({}, {}) index ({}, {}) at ({:.3f}, {:.3f}, {:.3f}){}, {:.2f} m from "
               "the point\n",
               loc.sectorIndex.x, loc.sectorIndex.y, loc.probe.x, loc.probe.y, loc.position.x,
               loc.position.y, loc.position.z,
               info.state == probes::ProbeState::Replaced ? " (replaced by a neighbour)" : "",
               distance);
    for (int i = 0; i < 4; ++i) {
        vec3 d = shared::basisDirection(i);
        vec3 v = e.basis[size_t(i)];
        fmt::print("  basis {} ({:+.4f}, {:+.4f}, {:+.4f}): irradiance ({:.5f}, {:.5f}, {:.5f})", i,
                   d.x, d.y, d.z, v.x, v.y, v.z);
        if (weather)
            fmt::print("; {}: ({:.5f}, {:.5f}, {:.5f})", weather->name, v.x * L.x, v.y * L.y,
                       v.z * L.z);
        fmt::print("\n");
    }
    if (!o.normal.empty())
        fmt::print("  normal ({:.4f}, {:.4f}, {:.4f}): irradiance ({:.5f}, {:.5f}, {:.5f})\n",
                   normal.x, normal.y, normal.z, ne.x, ne.y, ne.z);
    if (weather)
        fmt::print("  {} at {} h: main-light irradiance ({:.4f}, {:.4f}, {:.4f})\n", weather->name,
                   o.time, L.x, L.y, L.z);
    fmt::print("  main light at {} h: direction ({:.4f}, {:.4f}, {:.4f})\n", o.time, light.x,
               light.y, light.z);
    return 0;
}

} // namespace

MERIDIAN_COMMAND(
    probe, "The nearest probe of a bake and its irradiance at an hour, or every probe",
    [](CLI::App& cmd) {
        auto o = std::make_shared<ProbeOptions>();
        cmd.add_option("--bake", o->bake, "The .mbake file")->required();
        cmd.add_option("--at", o->at, "X,Y,Z: the point whose nearest probe is wanted");
        cmd.add_option("--time", o->time, "Hour of the day [0, 24)")
            ->capture_default_str()
            ->check(CLI::Range(0.0, 24.0));
        cmd.add_option("--normal", o->normal,
                       "X,Y,Z: also reconstruct the irradiance for this normal");
        cmd.add_option("--weather", o->weather,
                       "Also de-normalize the values by this weather's main light (a preset name "
                       "or a .json file)");
        cmd.add_flag("--strict", o->strict,
                     "Fail (exit 1) when the nearest probe is more than two spacings away");
        cmd.add_flag("--all", o->all, "Every probe of the bake, its values at every baked hour");
        auto* format = cmd.add_option("--format", o->format, "With --all: csv or json")
                           ->check(CLI::IsMember({"csv", "json"}))
                           ->capture_default_str();
        cmd.add_flag("--json", o->json, "Print JSON");
        return [o, format] {
            o->formatGiven = format->count() > 0;
            return runProbe(*o);
        };
    });

} // namespace meridian::app
