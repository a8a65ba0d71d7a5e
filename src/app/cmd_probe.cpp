// `meridian probe --bake FILE --at X,Y,Z --time H [--normal X,Y,Z] [--json]`: the probe nearest to
// a point, its 4 basis irradiances at an hour (blended between the two nearest baked times as the
// runtime does, shaders/shared/encoding.h) and the main light's direction then.
#include "app/command.h"
#include "core/error.h"
#include "core/sun.h"
#include "probes/bakefile.h"
#include "probes/lights.h"
#include "shaders/shared/basis.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <memory>
#include <sstream>

namespace meridian::app {

namespace {

struct ProbeOptions {
    std::string bake;
    std::string at;
    std::string normal;
    double time = 12.0;
    bool json = false;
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

nlohmann::json arr(vec3 v) {
    return {v.x, v.y, v.z};
}

int runProbe(const ProbeOptions& o) {
    const vec3 at = parseVec3(o.at, "--at");
    vec3 normal(0.0f);
    if (!o.normal.empty()) {
        normal = parseVec3(o.normal, "--normal");
        if (glm::length(normal) < 1e-6f)
            throw CLI::ValidationError("--normal", "must not be the zero vector");
        normal = glm::normalize(normal);
    }
    const probes::Bake b = probes::readBake(o.bake);
    const probes::ProbeLocation loc = probes::nearestProbe(b, at);
    if (loc.sector < 0) fail("{}: the bake holds no probe", o.bake);
    const probes::ProbeIrradiance e =
        probes::probeAtHour(b, b.sectors[size_t(loc.sector)], loc.probe.x, loc.probe.y, o.time);
    const vec3 light =
        probes::lightAtHour(b.lights, b.settings.times, b.location, o.time).direction;
    const probes::ProbeInfo& info =
        b.sectors[size_t(loc.sector)].probes[loc.probe.y * b.settings.sectorProbes + loc.probe.x];

    nlohmann::ordered_json j;
    j["position"] = arr(loc.position);
    j["sector"] = {loc.sectorIndex.x, loc.sectorIndex.y};
    j["index"] = {loc.probe.x, loc.probe.y};
    nlohmann::json basis = nlohmann::json::array(), irr = nlohmann::json::array();
    for (int i = 0; i < 4; ++i) {
        basis.push_back(arr(shared::basisDirection(i)));
        irr.push_back(arr(e.basis[size_t(i)]));
    }
    j["basis"] = basis;
    j["irradiance"] = irr;
    vec3 ne(0.0f);
    if (!o.normal.empty()) {
        ne = shared::reconstructIrradiance(normal, e.basis[0], e.basis[1], e.basis[2], e.basis[3]);
        j["normal_irradiance"] = arr(ne);
    }
    j["main_light"] = {{"direction", arr(light)}};
    j["state"] = info.state == probes::ProbeState::Replaced ? "replaced" : "baked";
    if (o.json) {
        fmt::print("{}\n", j.dump());
        return 0;
    }
    fmt::print("probe sector ({}, {}) index ({}, {}) at ({:.3f}, {:.3f}, {:.3f}){}\n",
               loc.sectorIndex.x, loc.sectorIndex.y, loc.probe.x, loc.probe.y, loc.position.x,
               loc.position.y, loc.position.z,
               info.state == probes::ProbeState::Replaced ? " (replaced by a neighbour)" : "");
    for (int i = 0; i < 4; ++i) {
        vec3 d = shared::basisDirection(i);
        vec3 v = e.basis[size_t(i)];
        fmt::print("  basis {} ({:+.4f}, {:+.4f}, {:+.4f}): irradiance ({:.5f}, {:.5f}, {:.5f})\n",
                   i, d.x, d.y, d.z, v.x, v.y, v.z);
    }
    if (!o.normal.empty())
        fmt::print("  normal ({:.4f}, {:.4f}, {:.4f}): irradiance ({:.5f}, {:.5f}, {:.5f})\n",
                   normal.x, normal.y, normal.z, ne.x, ne.y, ne.z);
    fmt::print("  main light at {} h: direction ({:.4f}, {:.4f}, {:.4f})\n", o.time, light.x,
               light.y, light.z);
    return 0;
}

} // namespace

MERIDIAN_COMMAND(
    probe, "The nearest probe of a bake and its irradiance at an hour", [](CLI::App& cmd) {
        auto o = std::make_shared<ProbeOptions>();
        cmd.add_option("--bake", o->bake, "The .mbake file")->required();
        cmd.add_option("--at", o->at, "X,Y,Z: the point whose nearest probe is wanted")->required();
        cmd.add_option("--time", o->time, "Hour of the day [0, 24)")
            ->capture_default_str()
            ->check(CLI::Range(0.0, 24.0));
        cmd.add_option("--normal", o->normal,
                       "X,Y,Z: also reconstruct the irradiance for this normal");
        cmd.add_flag("--json", o->json, "Print JSON");
        return [o] { return runProbe(*o); };
    });

} // namespace meridian::app
