// The main light at any hour of a bake (docs/sun-and-weather.md, "Art-directed light"): the
// world's sky model when every baked light came from it, else the bake's own LITE records
// interpolated between the two baked times around the hour with the weight the probes are blended
// by (encoding.h timeBlend), so the renderer lights, shadows and de-normalizes with the
// directions the probes were baked for.
#pragma once

#include "core/sun.h"
#include "probes/bakefile.h"

#include <string>
#include <vector>

namespace meridian::probes {

// Whether any record is art-directed (kind Other: `bake --light-dir` / `--light-from-file`).
bool hasArtDirectedLight(const std::vector<BakedLight>& lights);

// `mainLight(location, hour)` unless `lights` (one per entry of `times`) holds an art-directed
// record; then the records of the two baked times around `hour` mixed by timeBlend's t: the
// direction normalized-lerped (the nearer record's when the two are opposite), intensity scale
// and sun weight lerped. The sun and moon positions stay the real ones of `location`.
MainLight lightAtHour(const std::vector<BakedLight>& lights, const std::vector<float>& times,
                      const GeoLocation& location, double hour);

// Art-directed lights of kind Other at full intensity, one per direction (each normalized).
// Throws Error naming `what` when a direction is zero, not finite, or the counts differ.
std::vector<BakedLight> artDirectedLights(const std::vector<vec3>& directions,
                                          const std::vector<float>& times, const std::string& what);

} // namespace meridian::probes
