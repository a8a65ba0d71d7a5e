// The per-frame CPU work of the runtime: sector selection and streaming (runtime/streamer.h),
// time-of-day blending setup (the two baked times around the hour, shaders/shared/encoding.h
// timeBlend), and the probe GI constants the lighting pass reads (render/probe_gi.h), including
// the probes' height data and the slot tags. It needs no GPU: the sink decides where sectors go.
// Budget: at most 0.1 ms per frame on the 2-core test machine (bench/render.cpp measures it).
#pragma once

#include "render/probe_gi.h"
#include "runtime/streamer.h"

namespace meridian::runtime {

struct RuntimeStats {
    StreamerStats streamer;
    double updateMs = 0.0; // CPU time of the last update()
};

class WorldRuntime {
  public:
    WorldRuntime(SectorSource& source, SectorSink& sink, render::ProbeGiSettings settings = {});

    // Once per frame, before rendering: streams sectors for the camera, picks and weights the two
    // baked times around `hour`, and refreshes constants().
    void update(vec3 cameraPosition, double hour, vec3 mainLightColorIntensity);

    const shared::ProbeGiConstants& constants() const { return constants_; }
    const shared::TimeBlend& timeBlend() const { return blend_; }
    const RuntimeStats& stats() const { return stats_; }
    const SectorStreamer& streamer() const { return streamer_; }
    SectorStreamer& streamer() { return streamer_; }
    render::ProbeGiSettings& settings() { return settings_; }

  private:
    SectorSource& source_;
    SectorStreamer streamer_;
    render::ProbeGiSettings settings_;
    float hours_[shared::kMaxBakeTimes] = {};
    int timeCount_ = 0;
    shared::TimeBlend blend_{0, 0, 0.0f};
    shared::ProbeGiConstants constants_{};
    RuntimeStats stats_;
};

} // namespace meridian::runtime
