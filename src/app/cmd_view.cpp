// `meridian view`: the interactive viewer (docs/viewer.md). The window loop lives in src/viewer
// (the only module that links GLFW and Dear ImGui); a build without them still has the command,
// which then says why it cannot run.
#include "app/bake_report.h"
#include "app/cli_checks.h"
#include "app/command.h"
#include "core/error.h"
#include "render/frame_memory.h"

#if MERIDIAN_HAS_VIEWER
#include "viewer/viewer.h"
#endif

#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

namespace meridian::app {

namespace {

struct ViewCliOptions {
    std::string bake;
    std::string scene = "town";
    float size = 200.0f;
    uint32_t seed = 1;
    double hour = 12.0;
    float playSpeed = 0.0f;
    std::string weather = "clear";
    std::string camera;
    std::string resolution = "1280x720";
    int frames = 0;
    std::string screenshot;
    bool noUi = false;
    bool validation = false;
    bool noVsync = false;
    bool rebake = false;
    int rebakeThreads = 1;
    int deviceLossAt = -1;
    int froxelSlice = -1;
    int irradianceOverlay = -1;
    std::string renderdoc;
    int renderdocCaptureAt = -1;
    uint32_t shadowMapSize = 1024;
    std::string fogFroxels = "160x90x64";
    std::vector<std::string> resizeAt;
    std::string memoryLimit; // "" = half the physical memory
    std::string reportArgs;  // more options of the report button's `meridian report`
    std::string cursor;
    std::vector<int> writeReportAt;
    std::string probePlot;
};

// The report button's command line: this very executable's `report` command, so the page is the
// one `meridian report` writes (docs/viewer.md).
std::vector<std::string> reportCommand(const std::string& extra, const std::string& bake,
                                       const std::string& weather, const std::string& page) {
    std::error_code ec;
    const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec) fail("view: cannot find the meridian executable (/proc/self/exe): {}", ec.message());
    std::vector<std::string> argv = {self.string(), "report", "--bake", bake,
                                     "--weather",   weather,  "--out",  page};
    std::istringstream words(extra);
    for (std::string w; words >> w;) argv.push_back(w);
    return argv;
}

std::pair<float, float> parseCursor(const std::string& text) {
    float x = 0.0f, y = 0.0f;
    char comma = 0, rest = 0;
    std::istringstream in(text);
    if (!(in >> x >> comma >> y) || comma != ',' || (in >> rest) || x < 0.0f || y < 0.0f)
        throw CLI::ValidationError("--cursor", "'" + text + "' is not X,Y (window pixels)");
    return {x, y};
}

void parseExtent(const std::string& text, const char* option, uint32_t* w, uint32_t* h) {
    const auto [a, b] = parseExtent2(text, option, 8192);
    *w = a;
    *h = b;
}

int runView(const ViewCliOptions& o, bool sceneGiven) {
#if MERIDIAN_HAS_VIEWER
    viewer::ViewerOptions v;
    v.bake = o.bake;
    if (sceneGiven || o.bake.empty()) v.scene = scene::SceneSpec{o.scene, o.size, o.seed};
    v.hour = o.hour;
    v.playSpeed = o.playSpeed;
    v.weather = o.weather;
    v.camera = o.camera;
    parseExtent(o.resolution, "--resolution", &v.width, &v.height);
    v.frames = o.frames;
    v.screenshot = o.screenshot;
    v.ui = !o.noUi;
    v.validation = o.validation;
    v.vsync = !o.noVsync && o.frames == 0; // a counted run presents as fast as it can
    v.rebakeVisible = o.rebake;
    v.rebakeThreads = o.rebakeThreads;
    v.simulateDeviceLossAt = o.deviceLossAt;
    v.froxelSlice = o.froxelSlice;
    v.irradianceOverlay = o.irradianceOverlay;
    v.renderdocDir = o.renderdoc;
    v.renderdocCaptureAt = o.renderdocCaptureAt;
    // app: the viewer may not include the report (module matrix); it runs this command line.
    v.reportCommand = [extra = o.reportArgs](const std::string& bake, const std::string& weather,
                                             const std::string& page) {
        return reportCommand(extra, bake, weather, page);
    };
    if (!o.cursor.empty()) v.cursor = parseCursor(o.cursor);
    v.writeReportAt = o.writeReportAt;
    v.probePlot = o.probePlot;
    if (!o.probePlot.empty() && o.frames <= 0)
        throw CLI::ValidationError("--probe-plot", "needs --frames N (the plot of frame N)");
    checkOutputFile(o.probePlot, "--probe-plot");
    v.shadowMapSize = o.shadowMapSize;
    parseExtent3(o.fogFroxels, "--fog-froxels", 512, v.fogWidth, v.fogHeight, v.fogSlices);
    for (const std::string& r : o.resizeAt) {
        const size_t colon = r.find(':');
        if (colon == std::string::npos)
            throw CLI::ValidationError("--resize-at", "'" + r + "' is not FRAME:WIDTHxHEIGHT");
        uint32_t w = 0, h = 0;
        parseExtent(r.substr(colon + 1), "--resize-at", &w, &h);
        v.resizeAt.push_back({std::stoi(r.substr(0, colon)), {int(w), int(h)}});
    }
    if (!o.screenshot.empty() && o.frames <= 0)
        throw CLI::ValidationError("--screenshot", "needs --frames N (the image of frame N)");
    checkOutputFile(o.screenshot, "--screenshot");
    // Bounded memory (docs/renderer.md "Memory budget"): the window's resolution and every
    // --resize-at size, the froxel volume and the shadow maps, before the window opens.
    const double limit = memoryLimitBytes(o.memoryLimit);
    render::FrameSettings frame;
    frame.cascades.mapSize = v.shadowMapSize;
    frame.fog.width = v.fogWidth;
    frame.fog.height = v.fogHeight;
    frame.fog.slices = v.fogSlices;
    render::checkFrameMemory(frame, {v.width, v.height}, limit, "view");
    for (const auto& [at, size] : v.resizeAt)
        render::checkFrameMemory(frame, {uint32_t(size.first), uint32_t(size.second)}, limit,
                                 fmt::format("view (--resize-at {})", at));
    return viewer::runViewer(v);
#else
    (void)o;
    (void)sceneGiven;
    fail("view: this meridian was built without the viewer (GLFW 3.3 and Dear ImGui were not "
         "found at configure time; Debian: libglfw3-dev libimgui-dev)");
#endif
}

} // namespace

MERIDIAN_COMMAND(
    view, "Interactive viewer: GLFW window, ImGui panel, background rebaking", [](CLI::App& cmd) {
        auto o = std::make_shared<ViewCliOptions>();
        cmd.add_option("--bake", o->bake,
                       "The .mbake file (it names its world); without it --scene is baked in "
                       "memory first");
        auto* scene =
            cmd.add_option("--scene", o->scene, "town or a .gltf/.glb: must be the bake's world");
        cmd.add_option("--size", o->size, "Town size in metres (with --scene town)")
            ->check(CLI::Range(40.0f, 5000.0f));
        cmd.add_option("--seed", o->seed, "Town seed (with --scene town)");
        cmd.add_option("--time", o->hour, "Hour of the day, 0..24")->check(CLI::Range(0.0, 24.0));
        cmd.add_option("--play-speed", o->playSpeed, "Hours per second the clock advances")
            ->check(CLI::Range(-24.0f, 24.0f));
        cmd.add_option("--weather", o->weather, "Weather preset name or a preset .json file")
            ->capture_default_str();
        cmd.add_option("--camera", o->camera,
                       "X,Y,Z:TX,TY,TZ camera position and target in metres (as `render`)");
        cmd.add_option("--resolution", o->resolution, "Window size WIDTHxHEIGHT")
            ->capture_default_str();
        cmd.add_option("--frames", o->frames, "Render N frames, then exit 0")
            ->check(CLI::Range(1, 1000000));
        cmd.add_option("--screenshot", o->screenshot,
                       "With --frames: save the last presented image as PNG");
        cmd.add_flag("--no-ui", o->noUi, "Hide the panel and the debug overlays");
        cmd.add_flag("--no-vsync", o->noVsync, "Present without waiting for vertical sync");
        cmd.add_flag("--rebake", o->rebake, "Start with background rebaking of visible sectors");
        cmd.add_option("--rebake-threads", o->rebakeThreads, "Threads of the rebake worker")
            ->check(CLI::Range(1, 256))
            ->capture_default_str();
        cmd.add_option("--froxel-slice", o->froxelSlice,
                       "Start with the froxel slice debug view on, at slice N (0 = nearest)")
            ->check(CLI::Range(0, 511));
        cmd.add_option("--irradiance-overlay", o->irradianceOverlay,
                       "Start with the false-colour irradiance overlay on, for basis B (0..3)")
            ->check(CLI::Range(0, 3));
        cmd.add_option("--renderdoc", o->renderdoc,
                       "Load RenderDoc (librenderdoc.so) so that F12 captures the next frame "
                       "into DIR/view-NNNN.rdc");
        cmd.add_option(
               "--renderdoc-capture-at", o->renderdocCaptureAt,
               "Press F12 before frame N (a test hook: without --renderdoc it says capture is off)")
            ->check(CLI::Range(0, 1000000));
        cmd.add_option("--shadow-map-size", o->shadowMapSize,
                       "Texels per side of each of the 4 cascades")
            ->check(CLI::Range(64u, 8192u))
            ->capture_default_str();
        cmd.add_option("--fog-froxels", o->fogFroxels,
                       "Fog volume WIDTHxHEIGHTxSLICES (each 1..512)")
            ->capture_default_str();
        cmd.add_option("--memory-limit", o->memoryLimit,
                       "Refuse a resolution, froxel volume or shadow map size whose estimated "
                       "memory is over this (BYTES or e.g. 8G; default: half the physical memory)");
        cmd.add_flag("--validation", o->validation,
                     "Enable the Vulkan validation layer; any message is an error");
        cmd.add_option("--simulate-device-loss", o->deviceLossAt,
                       "Test hook: act as if the device was lost before frame N");
        cmd.add_option("--report-args", o->reportArgs,
                       "More options for the report button's `meridian report` (e.g. "
                       "\"--mc-samples 4096\")");
        cmd.add_option("--cursor", o->cursor,
                       "Test hook: X,Y window pixels where the mouse is on every frame");
        cmd.add_option("--write-report-at", o->writeReportAt,
                       "Test hook: press the report button before frame N (repeatable)")
            ->check(CLI::Range(0, 1000000));
        cmd.add_option("--probe-plot", o->probePlot,
                       "With --frames: write the last frame's plot of the probe under the "
                       "cursor as JSON");
        cmd.add_option("--resize-at", o->resizeAt,
                       "Test hook: FRAME:WIDTHxHEIGHT resizes the window before that frame");
        return [o, scene] { return runView(*o, scene->count() > 0); };
    });

} // namespace meridian::app
