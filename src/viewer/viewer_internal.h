// The viewer's parts (viewer.h, docs/viewer.md), internal to src/viewer: the GPU side and its
// window (window.cpp), the debug overlays drawn over the frame (overlays.cpp), the ImGui panel
// (panel.cpp) and the loop that ties them together (viewer.cpp).
#pragma once

#include "viewer/viewer.h"

#include "bake/baker.h"
#include "core/error.h"
#include "core/false_colour.h"
#include "core/image.h"
#include "core/log.h"
#include "core/weather.h"
#include "gfx/gfx.h"
#include "gfx/renderdoc.h"
#include "gfx/swapchain.h"
#include "runtime/renderer.h"
#include "tools/bake_world.h"
#include "tools/rebake.h"

// volk (through gfx) first: the ImGui backend is compiled with IMGUI_IMPL_VULKAN_NO_PROTOTYPES.
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_vulkan.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace meridian::viewer::detail {

using Clock = std::chrono::steady_clock;

// The renderer owns its SectorSource; the viewer's editable source must outlive a renderer that
// is rebuilt after a device loss, so the renderer gets this forwarding handle.
class SourceRef final : public runtime::SectorSource {
  public:
    explicit SourceRef(runtime::SectorSource& s) : s_(s) {}
    const probes::BakeSettings& settings() const override { return s_.settings(); }
    const probes::SectorGrid& grid() const override { return s_.grid(); }
    const WorldIdentity& world() const override { return s_.world(); }
    const GeoLocation& location() const override { return s_.location(); }
    const std::vector<probes::BakedLight>& lights() const override { return s_.lights(); }
    int find(ivec2 sector) const override { return s_.find(sector); }
    probes::Sector read(int entry) override { return s_.read(entry); }
    probes::WorldMaps maps() const override { return s_.maps(); }

  private:
    runtime::SectorSource& s_;
};

struct GlfwSession {
    GlfwSession() {
        glfwSetErrorCallback(
            [](int code, const char* text) { logWarn("glfw: error {}: {}", code, text); });
        if (!glfwInit())
            fail("view: cannot open a window: glfwInit failed (no X11 display? DISPLAY='{}'; "
                 "on a machine without one run `xvfb-run -a meridian view ...`)",
                 std::getenv("DISPLAY") ? std::getenv("DISPLAY") : "");
    }
    ~GlfwSession() { glfwTerminate(); }
};

inline void checkVk(VkResult r) {
    if (r < 0) gfx::vkFail("ImGui Vulkan backend", r);
}

inline bool isDeviceLost(const std::exception& e) {
    return std::strstr(e.what(), "VK_ERROR_DEVICE_LOST") != nullptr;
}

// Everything that lives and dies with the Vulkan device.
struct Gpu {
    gfx::ContextPtr ctx;
    gfx::Swapchain swapchain;
    bool haveSwapchain = false;
    std::unique_ptr<runtime::Renderer> renderer;
    VkRenderPass uiPass = VK_NULL_HANDLE; // ImGui 1.86's backend needs a render pass
    VkFormat uiFormat = VK_FORMAT_UNDEFINED;
    std::vector<VkFramebuffer> framebuffers;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    gfx::Frame frame;
    gfx::Buffer readback; // --screenshot
    bool imgui = false;
};

// The Vulkan objects of the window (window.cpp).
void destroyFramebuffers(Gpu& g);
void createUiPass(Gpu& g);
void createFramebuffers(Gpu& g);
void initImguiBackend(Gpu& g);
// Tears the GPU side down; tolerant of a lost device (errors are logged, not thrown).
void destroyGpu(Gpu& g);

// ---- Debug drawing: world points projected onto ImGui's background draw list (overlays.cpp) ----

struct View {
    mat4 viewProj{1.0f};
    vec2 size{1.0f};
    float focalPx = 1.0f; // pixels per unit at distance 1
};

bool project(const View& v, vec3 p, vec2* screen, float* w);
// A world segment clipped to the near plane (w > 0.05) and drawn.
void drawSegment(ImDrawList* dl, const View& v, vec3 a, vec3 b, ImU32 colour, float thickness);
// A sector's box (XY rectangle, scene height range) against the frustum in clip space: outside
// when all 8 corners lie beyond one clip plane.
bool boxVisible(const View& v, vec3 lo, vec3 hi);

// The light the renderer gives the probes (light.cpp): what a normalized probe value is
// multiplied by at `hour` under `preset` (Renderer::lightingFor, the frame's own main light).
vec3 probeLightAt(const runtime::Renderer& r, const GeoLocation& where, const WeatherPreset& preset,
                  double hour);
// The irradiance overlay's scale: LogScale over the largest luminance of any stored probe's
// basis value de-normalized for `preset` at its baked hour, as the report's maps with --weather.
LogScale irradianceScale(const runtime::Renderer& r, const probes::Bake& b,
                         const WeatherPreset& preset);
// A false colour (core/false_colour.h viridis) as an ImGui colour.
ImU32 falseColour(double t, int alpha = 255);

// The "write report" button's job (report_job.cpp): the report's command line run as a child
// process, its output read on a thread; the render thread only polls progress(). Destroying it
// waits for the child.
class ReportJob {
  public:
    explicit ReportJob(std::vector<std::string> argv); // throws Error when it cannot start
    ~ReportJob();
    ReportJob(const ReportJob&) = delete;
    ReportJob& operator=(const ReportJob&) = delete;
    struct Progress {
        bool running = true;
        int exitCode = -1;     // when finished
        float fraction = 0.0f; // of the report's steps done ("step K of N" lines)
        std::string lastLine;  // the child's last line of output
        double seconds = 0.0;  // so far, or in all when finished
    };
    Progress progress() const;

  private:
    void readOutput(int fd);
    Clock::time_point start_;
    int pid_ = -1;
    mutable std::mutex mutex_;
    std::optional<int> exitCode_;
    float fraction_ = 0.0f;
    std::string lastLine_;
    double seconds_ = 0.0;
    std::thread thread_;
};

// The probe under the cursor over the day (light.cpp): what its plot draws.
struct ProbePlot {
    probes::ProbeLocation probe;
    std::string weather;
    std::vector<float> hours;                    // the bake's baked hours
    std::array<std::vector<float>, 4> luminance; // per basis direction, one value per hour
};
// The luminance of each basis value at every baked hour, de-normalized by that hour's main light
// under `preset` (what the renderer lights with at exactly that hour).
ProbePlot probePlotData(const runtime::Renderer& r, const probes::Bake& b,
                        const probes::ProbeLocation& probe, const WeatherPreset& preset);

// Panel helpers (panel.cpp).
std::string cameraString(const render::Camera& c);
ImVec4 irradianceSwatch(vec3 e);

class Viewer {
  public:
    explicit Viewer(const ViewerOptions& o) : o_(o) {}
    int run();

  private:
    void loadBake();
    void createGpu();
    bool recreateSwapchain();
    bool renderOneFrame(bool screenshot);
    // renderOneFrame's steps (window.cpp): the offscreen frame, the panel, the commands that put
    // both on the swapchain image (and copy it for a screenshot), the screenshot file.
    runtime::FrameOutput renderOffscreen(VkExtent2D extent);
    void recordPresent(VkCommandBuffer cmd, uint32_t index, VkExtent2D extent);
    bool recordScreenshotCopy(VkCommandBuffer cmd, uint32_t index, VkExtent2D extent);
    void saveScreenshot(bool copied, VkExtent2D extent, const runtime::FrameOutput& out);
    void updateCamera(float dt);
    void buildUi();
    void drawOverlays(const View& view);
    void drawFroxelSlice(const View& view);
    void serviceRebake(const View& view);
    void saveBake();
    // The probe under the cursor: its values at every baked hour as a small plot (light.cpp).
    void probePlot();
    // The irradiance overlay's colour bar (light.cpp), and its scale kept for the bake and
    // weather shown.
    void irradianceLegend();
    const LogScale& overlayScale();
    // RenderDoc (light.cpp): whether this frame is captured (F12 was pressed, or the test hook's
    // frame), then the capture's start before its GPU work and its end after.
    bool wantCapture(int frame);
    void startCapture();
    void finishCapture();
    // The start options of the light tools (--irradiance-overlay, --renderdoc: RenderDoc is
    // loaded before the Vulkan instance), and their parts of the panel.
    void startLightTools();
    void irradianceUi();
    void reportAndCaptureUi();
    // The "write report" button: starts the page for the current bake (o_.reportCommand) in
    // the background unless one is being written; pollReport() takes a finished one's result.
    void writeReport();
    void pollReport();
    // The test hooks of the light tools, before each frame: the cursor where --cursor puts it,
    // the report button pressed at --write-report-at; and the last frame's plot (--probe-plot).
    void lightToolHooks(int frame);
    void writeProbePlot();
    // At exit: waits for a report being written (it finishes; the page is never left half).
    void finishReport();

    ViewerOptions o_;
    GLFWwindow* window_ = nullptr;
    std::shared_ptr<const World> world_;
    std::unique_ptr<tools::EditableSectorSource> source_;
    std::unique_ptr<tools::RebakeWorker> worker_;
    Gpu gpu_;
    bool resized_ = false;

    // State the panel edits.
    render::Camera camera_;
    double hour_ = 12.0;
    float playSpeed_ = 0.0f;
    std::vector<std::string> weatherNames_;
    int weatherIndex_ = 0;
    WeatherPreset preset_;
    bool showUi_ = true;
    bool showProbes_ = true, showSectors_ = true, showPicked_ = true;
    // The froxel slice debug view (docs/viewer.md): which slice, which quantity, how opaque.
    bool showFroxels_ = false;
    int froxelSlice_ = 8;
    int froxelQuantity_ = 0; // 0 in-scattering, 1 transmittance, 2 density
    float froxelOpacity_ = 0.85f;
    bool rebakeVisible_ = false, autosave_ = false;
    ivec2 selected_{0};
    size_t rebakeCursor_ = 0;
    uint64_t rebakesDone_ = 0, rebakesChanged_ = 0;
    double lastRebakeSeconds_ = 0.0;
    std::string lastSave_;
    float moveSpeed_ = 8.0f;
    double lastCursorX_ = 0.0, lastCursorY_ = 0.0;
    bool looking_ = false;
    runtime::FrameStats stats_;
    std::optional<probes::ProbeLocation> picked_;
    int deviceLosses_ = 0;
    // The false-colour irradiance overlay (docs/viewer.md): on, which basis direction, its scale
    // for which bake and weather.
    bool showIrradiance_ = false;
    int irradianceBasis_ = 0;
    LogScale scale_;
    const probes::Bake* scaleBake_ = nullptr;
    std::string scaleWeather_;
    // RenderDoc (gfx/renderdoc.h): loaded before the Vulkan instance when --renderdoc is given.
    std::unique_ptr<gfx::RenderDocCapture> renderdoc_;
    bool captureNext_ = false, capturing_ = false, f12Down_ = false;
    int captures_ = 0;
    std::string captureMessage_;
    std::string reportMessage_;
    std::unique_ptr<ReportJob> report_;
    std::string reportPage_;
    int reportFrames_ = 0;          // frames presented while the report was written
    std::optional<ProbePlot> plot_; // the last frame's plot of the probe under the cursor
};

} // namespace meridian::viewer::detail
