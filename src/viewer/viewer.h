// `meridian view`: the interactive viewer (docs/viewer.md). A GLFW window (X11) with a Vulkan
// swapchain; each frame the runtime renderer (runtime/renderer.h) renders offscreen, the final
// image is blitted to the swapchain image and the Dear ImGui panel is drawn over it. Background
// baking runs on a worker thread (runtime/rebake.h).
//
// Needs a display (under Xvfb on the test machine: `xvfb-run -a meridian view ...`); the rest of
// Meridian stays headless. Only this module links GLFW and ImGui.
#pragma once

#include "scene/scene.h"

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace meridian::viewer {

struct ViewerOptions {
    std::string bake;                      // the .mbake file; empty: bake `scene` in memory first
    std::optional<scene::SceneSpec> scene; // --scene/--size/--seed: must be the bake's world
    double hour = 12.0;
    float playSpeed = 0.0f; // hours per second of wall time
    std::string weather = "clear";
    std::string camera; // "X,Y,Z:TX,TY,TZ"; empty: runtime::defaultCamera
    uint32_t width = 1280, height = 720;
    int frames = 0;         // > 0: render that many frames, then exit 0
    std::string screenshot; // PNG of the last presented image (with --frames)
    bool ui = true;         // the ImGui panel and debug overlays
    bool validation = false;
    bool vsync = true;
    bool rebakeVisible = false; // start with background rebaking on
    int rebakeThreads = 1;
    int froxelSlice = -1; // >= 0: start with the "froxel slice" debug view on, at that slice
    // >= 0: start with the false-colour irradiance overlay on, for that basis direction (0..3).
    int irradianceOverlay = -1;
    // RenderDoc frame captures (F12): the folder they go to; empty: capture is off (the hotkey
    // says how to turn it on). Test hook: capture frame N as if F12 were pressed before it.
    std::string renderdocDir;
    int renderdocCaptureAt = -1;
    // The panel's "write report" button: the command line that writes the report page for
    // `bake` under `weather` (a preset name or file) to `page` (argv[0] an executable's path;
    // app: `meridian report`, which the viewer may not include, cmake/module-matrix.txt). The
    // viewer runs it as a child process in the background, one at a time; empty: the button
    // says it is unavailable.
    std::function<std::vector<std::string>(const std::string& bake, const std::string& weather,
                                           const std::string& page)>
        reportCommand;
    // Test hooks for the light tools: the cursor (ImGui's mouse position) at X,Y pixels of the
    // window on every frame; the report button pressed before each of these frames; and, with
    // --frames, the last frame's plot of the probe under the cursor written to this JSON file.
    std::optional<std::pair<float, float>> cursor;
    std::vector<int> writeReportAt;
    std::string probePlot;
    // The renderer's fixed-size resources (as `render --shadow-map-size / --fog-froxels`).
    uint32_t shadowMapSize = 1024;                           // texels per side of each cascade
    uint32_t fogWidth = 160, fogHeight = 90, fogSlices = 64; // the fog's froxel volume
    // Test hooks: pretend the device was lost before this frame (the whole GPU side is rebuilt);
    // resize the window before frame F to WxH.
    int simulateDeviceLossAt = -1;
    std::vector<std::pair<int, std::pair<int, int>>> resizeAt;
};

// Runs the window loop; returns the exit code. Throws Error for bad input (bake, scene, weather,
// camera) and when no window can be opened (no display).
int runViewer(const ViewerOptions& options);

} // namespace meridian::viewer
