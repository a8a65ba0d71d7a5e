#include "runtime/world_runtime.h"

#include "core/error.h"

#include <chrono>

namespace meridian::runtime {

WorldRuntime::WorldRuntime(SectorSource& source, SectorSink& sink, render::ProbeGiSettings settings)
    : source_(source), streamer_(source, sink), settings_(settings) {
    render::validate(settings_);
    const std::vector<float>& times = source.settings().times;
    if (times.empty() || times.size() > size_t(shared::kMaxBakeTimes))
        fail("runtime: the bake has {} baked times (1..{} supported)", times.size(),
             shared::kMaxBakeTimes);
    timeCount_ = int(times.size());
    for (int i = 0; i < timeCount_; ++i) hours_[i] = times[size_t(i)];
}

void WorldRuntime::update(vec3 cameraPosition, double hour, vec3 mainLightColorIntensity) {
    const auto start = std::chrono::steady_clock::now();
    streamer_.update(cameraPosition);
    blend_ = shared::timeBlend(hours_, timeCount_, float(hour));
    render::SlotTags tags;
    const auto& slots = streamer_.slots();
    for (size_t i = 0; i < slots.size(); ++i) tags[i] = {slots[i].sector, int(slots[i].state)};
    constants_ = render::makeProbeGiConstants(settings_, source_.settings(), source_.grid(), tags,
                                              blend_, cameraPosition, mainLightColorIntensity);
    const auto end = std::chrono::steady_clock::now();
    stats_.streamer = streamer_.stats();
    stats_.updateMs = std::chrono::duration<double, std::milli>(end - start).count();
}

} // namespace meridian::runtime
