// libFuzzer target for the weather loader (`make fuzz`): any byte string is either a preset or
// one meridian::Error; a crash, a sanitizer report, a leak or a hang is a bug in the loader or in
// the strict JSON front end under it (core/json.h). A preset it returns must evaluate to finite
// values at every hour (what the renderer relies on).
#include "core/error.h"
#include "core/weather.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

namespace {
bool finite(meridian::vec3 v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    try {
        const meridian::WeatherPreset p = meridian::parseWeather(
            std::string(reinterpret_cast<const char*>(data), size), "fuzz-input.json");
        for (double hour : {0.0, 5.5, 12.0, 18.75, 23.99}) {
            const meridian::WeatherState s = meridian::evaluate(p, hour);
            bool ok = finite(s.mainLightColour) && std::isfinite(s.mainLightIntensity) &&
                      finite(s.fog.scattering) && finite(s.fog.absorption) &&
                      std::isfinite(s.rain) && std::isfinite(s.wetness) &&
                      std::isfinite(s.exposureEv) && s.fog.anisotropy > -1.0f &&
                      s.fog.anisotropy < 1.0f;
            for (const meridian::vec3& f : s.sky.faces) ok = ok && finite(f);
            if (!ok) __builtin_trap();
        }
    } catch (const meridian::Error&) {
        // The expected outcome for malformed input.
    }
    return 0;
}
