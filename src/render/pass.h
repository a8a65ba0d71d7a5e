// The pass contract, written once: every pass of the frame (G-buffer, shadows, lighting, SSAO,
// SSR, fog, rain, compose, tone map) is a plain struct holding its pipelines and resources, with
// free functions of the same shape (docs/renderer.md, "The pass contract"):
//
//   XPass createXPass(gfx::Context&, [const XSettings&, ...])   pipelines, samplers, fixed data;
//                                                               only the pipelines the frame
//                                                               dispatches
//   void  configure(gfx::Context&, XPass&, const XSettings&)    settings that change between
//                                                               frames (validated; passes whose
//                                                               settings are fixed have none)
//   void  resize(gfx::Context&, XPass&, VkExtent2D)             targets for the output extent
//                                                               (a no-op when it is unchanged)
//   void  record(VkCommandBuffer, XPass&, inputs..., gfx::GpuTimer*)
//                                                               declares every use of every
//                                                               resource (gfx/sync.h), records
//                                                               its commands inside its own timer
//                                                               scope(s) (PassScope)
//   void  destroy(gfx::Context&, XPass&)                        everything it made
//
// configure and resize are called between frames, after the previous frame has finished (the
// frame waits once, FrameRenderer::render); neither waits for the device itself.
#pragma once

#include "gfx/gfx.h"

#include <concepts>

namespace meridian::render {

// A timer scope for one pass (or one step of a pass): opened on construction when a timer is
// given, closed on destruction. Scopes do not nest (gfx/timer.h).
class PassScope {
  public:
    PassScope(VkCommandBuffer cmd, gfx::GpuTimer* timer, const char* name)
        : cmd_(cmd), timer_(timer) {
        if (timer_) gfx::timerBegin(cmd_, *timer_, name);
    }
    ~PassScope() {
        if (timer_) gfx::timerEnd(cmd_, *timer_);
    }
    PassScope(const PassScope&) = delete;
    PassScope& operator=(const PassScope&) = delete;

  private:
    VkCommandBuffer cmd_;
    gfx::GpuTimer* timer_;
};

// The lifecycle every pass has (checked at compile time in frame.cpp for each pass).
template <typename P>
concept FramePass = requires(gfx::Context& ctx, P& pass, VkExtent2D extent) {
    { resize(ctx, pass, extent) } -> std::same_as<void>;
    { destroy(ctx, pass) } -> std::same_as<void>;
};

// A pass whose settings may change between frames.
template <typename P, typename Settings>
concept ConfigurablePass = FramePass<P> && requires(gfx::Context& ctx, P& pass, const Settings& s) {
    { configure(ctx, pass, s) } -> std::same_as<void>;
};

} // namespace meridian::render
