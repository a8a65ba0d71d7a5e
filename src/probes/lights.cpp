#include "probes/lights.h"

#include "core/error.h"

#include <cmath>

namespace meridian::probes {

bool hasArtDirectedLight(const std::vector<BakedLight>& lights) {
    for (const BakedLight& l : lights)
        if (l.kind == LightKind::Other) return true;
    return false;
}

MainLight lightAtHour(const std::vector<BakedLight>& lights, const std::vector<float>& times,
                      const GeoLocation& location, double hour) {
    MainLight ml = mainLight(location, hour);
    if (!hasArtDirectedLight(lights) || lights.size() != times.size()) return ml;
    const shared::TimeBlend b = blendTimes(times, hour);
    const BakedLight& lo = lights[size_t(b.lo)];
    const BakedLight& hi = lights[size_t(b.hi)];
    const float t = float(b.t);
    const vec3 d = glm::mix(lo.direction, hi.direction, t);
    const float len = glm::length(d);
    // Opposite directions have no lerp: hold the nearer one (the probes are mostly its too).
    ml.direction = len > 1e-4f ? d / len : (t < 0.5f ? lo.direction : hi.direction);
    ml.intensityScale = glm::mix(lo.intensityScale, hi.intensityScale, t);
    ml.sunWeight = glm::mix(lo.sunWeight, hi.sunWeight, t);
    ml.isSun = ml.sunWeight >= 0.5f;
    return ml;
}

std::vector<BakedLight> artDirectedLights(const std::vector<vec3>& directions,
                                          const std::vector<float>& times,
                                          const std::string& what) {
    if (directions.size() != times.size())
        fail("{}: {} light directions for {} baked times (give one per time)", what,
             directions.size(), times.size());
    std::vector<BakedLight> lights;
    for (size_t i = 0; i < directions.size(); ++i) {
        const vec3 d = directions[i];
        const float len = glm::length(d);
        if (!std::isfinite(d.x) || !std::isfinite(d.y) || !std::isfinite(d.z) ||
            !std::isfinite(len))
            fail("{}: light direction {} of the {} h time is not finite", what, i + 1, times[i]);
        if (!(len > 1e-6f))
            fail("{}: light direction {} of the {} h time is the zero vector", what, i + 1,
                 times[i]);
        BakedLight l;
        l.direction = d / len;
        l.kind = LightKind::Other;
        l.intensityScale = 1.0f;
        l.sunWeight = 1.0f;
        lights.push_back(l);
    }
    return lights;
}

} // namespace meridian::probes
