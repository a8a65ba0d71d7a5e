// The town the GPU benchmarks render, with synthetic probes (the GPU cost does not depend on
// their values): a closed-form ground bounce per baked hour, written to a bake file in a
// temporary folder and streamed from it as the viewer would.
#pragma once

#include "core/sun.h"
#include "probes/bakefile.h"
#include "scene/town.h"
#include "shaders/shared/basis.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

namespace meridian::bench {

inline probes::Bake syntheticTownBake(const scene::Town& town) {
    const scene::TownInfo& info = town.info;
    const uint32_t n = 16;
    const float spacing = 2.0f;
    probes::Bake b;
    b.settings.sectorProbes = n;
    b.settings.spacing = spacing;
    b.world = town.world.identity;
    b.location = town.world.location;
    const int sectors = int(std::ceil(2.0f * info.halfSize / (float(n) * spacing)));
    b.grid.origin = vec2(-info.halfSize);
    b.grid.sectorsX = b.grid.sectorsY = uint32_t(sectors);
    std::vector<vec3> dirs;
    for (float h : b.settings.times) dirs.push_back(mainLight(b.location, h).direction);
    for (int j = 0; j < sectors; ++j)
        for (int i = 0; i < sectors; ++i) {
            probes::Sector s;
            s.index = ivec2(i, j);
            s.texture.assign(probes::sectorTextureBytes(n, b.timeCount()), 0);
            s.probes.resize(size_t(n) * n);
            s.scales.assign(size_t(n) * n, 0.0f);
            for (uint32_t v = 0; v < n; ++v)
                for (uint32_t u = 0; u < n; ++u) {
                    auto& p = s.probes[size_t(v) * n + u];
                    p.state = probes::ProbeState::Baked;
                    p.z = info.groundHeight(b.grid.origin.y +
                                            (float(j * int(n) + int(v)) + 0.5f) * spacing) +
                          1.5f;
                    std::vector<probes::ProbeIrradiance> e(b.timeCount());
                    for (uint32_t t = 0; t < b.timeCount(); ++t)
                        for (int k = 0; k < 4; ++k)
                            e[t].basis[size_t(k)] =
                                vec3(0.35f * std::max(dirs[t].z, 0.0f) *
                                     (1.0f - shared::basisDirection(k).z) * 0.5f);
                    probes::encodeProbe(s, n, u, v, e.data(), e.size());
                }
            b.sectors.push_back(std::move(s));
        }
    return b;
}

// Generates the town (size m, seed), writes its synthetic bake to the temporary folder and
// returns the file's path; `town` receives the world.
inline std::string writeSyntheticTown(float size, uint32_t seed, scene::Town& town) {
    town = scene::generateTownWithInfo(scene::TownParams{seed, size});
    const auto dir = std::filesystem::temp_directory_path() / "meridian-bench-render";
    std::filesystem::create_directories(dir);
    const std::string path = (dir / fmt::format("town{}-{}.mbake", int(size), seed)).string();
    probes::writeBake(path, syntheticTownBake(town));
    return path;
}

} // namespace meridian::bench
