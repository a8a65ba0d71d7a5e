// The viewer's window loop (viewer.h, docs/viewer.md): input, camera, background rebaking and
// the frame loop; the window, overlays and panel are in window.cpp, overlays.cpp and panel.cpp.
#include "viewer/viewer_internal.h"

#include <filesystem>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>

namespace meridian::viewer {
namespace detail {

void Viewer::loadBake() {
    if (!o_.bake.empty()) {
        auto bakeData = std::make_shared<const probes::Bake>(probes::readBake(o_.bake));
        world_ =
            std::make_shared<const World>(tools::loadBakeWorld(bakeData->world, o_.bake, o_.scene));
        source_ = std::make_unique<tools::EditableSectorSource>(std::move(bakeData));
        return;
    }
    // No bake given: bake the scene in memory (default settings) so that there is GI to see.
    const scene::SceneSpec spec = o_.scene.value_or(scene::SceneSpec{});
    auto world = std::make_shared<const World>(scene::loadScene(spec));
    logInfo("view: no --bake given: baking {} in memory (default settings)...", spec.scene);
    auto inputs = tools::makeBakeInputs(world, world->location);
    bake::BakeRunOptions run;
    run.quiet = true;
    bake::BakeResult result = bake::bakeWorld(inputs->scene(), probes::BakeSettings{}, run);
    logInfo("view: baked {} probes in {:.1f} s", result.stats.probes, result.stats.total);
    world_ = world;
    source_ = std::make_unique<tools::EditableSectorSource>(
        std::make_shared<const probes::Bake>(std::move(result.bake)));
}

void Viewer::updateCamera(float dt) {
    ImGuiIO& io = ImGui::GetIO();
    double x = 0.0, y = 0.0;
    glfwGetCursorPos(window_, &x, &y);
    const bool rmb = glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
    vec3 forward = camera_.forward();
    const float dist = glm::length(camera_.target - camera_.position);
    bool moved = false;
    if (rmb && (looking_ || !io.WantCaptureMouse)) {
        if (looking_) {
            // Mouse look: yaw about +Z, pitch about the camera's right axis, clamped short of
            // straight up/down so the view matrix stays defined.
            const float yaw = -float(x - lastCursorX_) * 0.004f;
            const float pitch = -float(y - lastCursorY_) * 0.004f;
            float az = std::atan2(forward.y, forward.x) + yaw;
            float el = std::asin(std::clamp(forward.z, -1.0f, 1.0f)) + pitch;
            el = std::clamp(el, -1.5f, 1.5f);
            forward = vec3(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
            moved = yaw != 0.0f || pitch != 0.0f;
        }
        looking_ = true;
    } else {
        looking_ = false;
    }
    lastCursorX_ = x;
    lastCursorY_ = y;
    vec3 move(0.0f);
    if (!io.WantCaptureKeyboard) {
        const vec3 right = glm::normalize(glm::cross(forward, vec3(0, 0, 1)));
        auto key = [&](int k) { return glfwGetKey(window_, k) == GLFW_PRESS; };
        if (key(GLFW_KEY_W)) move += forward;
        if (key(GLFW_KEY_S)) move -= forward;
        if (key(GLFW_KEY_D)) move += right;
        if (key(GLFW_KEY_A)) move -= right;
        if (key(GLFW_KEY_E)) move.z += 1.0f;
        if (key(GLFW_KEY_Q)) move.z -= 1.0f;
        if (key(GLFW_KEY_LEFT_SHIFT)) move *= 4.0f;
    }
    if (glm::length(move) > 0.0f) {
        camera_.position += move * moveSpeed_ * dt;
        moved = true;
    }
    // Only a moved camera is rebuilt, so that with no input it stays bit-identical to --camera
    // (the screenshot test compares against `render --camera`).
    if (moved) camera_.target = camera_.position + forward * std::max(dist, 1.0f);
}

void Viewer::saveBake() {
    if (o_.bake.empty()) {
        lastSave_ = "no --bake file to save to";
        return;
    }
    probes::writeBake(o_.bake, *source_->bake()); // temporary file + rename: atomic
    lastSave_ = fmt::format("saved {} ({} edits)", o_.bake, source_->edits());
    logInfo("view: {}", lastSave_);
}

void Viewer::serviceRebake(const View& view) {
    if (!worker_) return;
    while (std::optional<tools::RebakeResult> r = worker_->poll()) {
        ++rebakesDone_;
        lastRebakeSeconds_ = r->seconds;
        if (!r->error.empty()) continue;
        const uint64_t before = source_->edits();
        source_->replaceSector(r->sector, r->data);
        if (source_->edits() != before) {
            ++rebakesChanged_;
            // Recorded into the next frame's command buffer: that frame shows the new probes.
            gpu_.renderer->runtime().streamer().reloadSector(r->sector);
            if (autosave_) saveBake();
        }
    }
    if (!rebakeVisible_ || worker_->pending() > 0) return;
    // The next visible sector of the streamed window, round robin.
    const auto& streamer = gpu_.renderer->runtime().streamer();
    const probes::Bake& b = *source_->bake();
    const Aabb bounds = gpu_.renderer->frame().sceneBounds();
    std::vector<ivec2> visible;
    for (const runtime::Slot& s : streamer.slots()) {
        if (s.state != runtime::SlotState::Loaded) continue;
        const bake::Region r = tools::sectorRegion(b, s.sector);
        if (boxVisible(view, vec3(r.min, bounds.min.z), vec3(r.max, bounds.max.z)))
            visible.push_back(s.sector);
    }
    if (visible.empty()) return;
    std::sort(visible.begin(), visible.end(),
              [](ivec2 a, ivec2 c) { return a.y != c.y ? a.y < c.y : a.x < c.x; });
    worker_->request(source_->bake(), visible[rebakeCursor_++ % visible.size()]);
}

int Viewer::run() {
    loadBake();
    weatherNames_ = weatherPresetNames();
    preset_ = loadWeather(o_.weather);
    // A clock-keyed (version-1) preset far from where it was tuned: say so once, on the terminal.
    if (const std::string warning = clockKeyedWarning(preset_, source_->location());
        !warning.empty())
        logWarn("{}", warning);
    auto it = std::find(weatherNames_.begin(), weatherNames_.end(), preset_.name);
    if (it == weatherNames_.end()) {
        weatherNames_.push_back(preset_.name);
        it = weatherNames_.end() - 1;
    }
    weatherIndex_ = int(it - weatherNames_.begin());
    hour_ = o_.hour;
    playSpeed_ = o_.playSpeed;
    showUi_ = o_.ui;
    if (o_.froxelSlice >= 0) {
        showFroxels_ = true;
        froxelSlice_ = o_.froxelSlice;
        froxelQuantity_ = 1; // transmittance: visible in any weather with fog
    }
    startLightTools();
    rebakeVisible_ = o_.rebakeVisible;
    camera_ = o_.camera.empty() ? runtime::defaultCamera(*world_) : render::parseCamera(o_.camera);
    {
        const probes::Bake& b = *source_->bake();
        selected_ = runtime::sectorOfPoint(b.settings, b.grid, vec2(camera_.target));
    }
    if (rebakeVisible_)
        worker_ =
            std::make_unique<tools::RebakeWorker>(world_, source_->location(), o_.rebakeThreads);

    GlfwSession glfw;
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
    window_ = glfwCreateWindow(int(o_.width), int(o_.height), "meridian view", nullptr, nullptr);
    if (!window_) fail("view: cannot create a {}x{} window", o_.width, o_.height);
    glfwSetWindowUserPointer(window_, this);
    glfwSetFramebufferSizeCallback(window_, [](GLFWwindow* w, int, int) {
        static_cast<Viewer*>(glfwGetWindowUserPointer(w))->resized_ = true;
    });

    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr; // no imgui.ini in the working folder
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForVulkan(window_, true);

    int exitCode = 0;
    try {
        createGpu();
        auto last = Clock::now();
        int frame = 0, attempts = 0;
        while (!glfwWindowShouldClose(window_) && (o_.frames <= 0 || frame < o_.frames)) {
            glfwPollEvents();
            for (const auto& [at, size] : o_.resizeAt)
                if (at == frame) glfwSetWindowSize(window_, size.first, size.second);
            int w = 0, h = 0;
            glfwGetFramebufferSize(window_, &w, &h);
            if (w == 0 || h == 0) { // minimized: nothing to present to, wait for events
                glfwWaitEventsTimeout(0.1);
                last = Clock::now();
                continue;
            }
            if (o_.frames > 0 && ++attempts > 10 * o_.frames + 100)
                fail("view: only {} of {} frames could be presented", frame, o_.frames);
            const auto now = Clock::now();
            const float dt = std::chrono::duration<float>(now - last).count();
            last = now;
            if (playSpeed_ != 0.0f) hour_ = std::fmod(hour_ + playSpeed_ * dt + 24.0, 24.0);
            try {
                if (frame == o_.simulateDeviceLossAt) {
                    o_.simulateDeviceLossAt = -1;
                    fail("view: simulated VK_ERROR_DEVICE_LOST before frame {}", frame);
                }
                if (gpu_.imgui) updateCamera(dt);
                lightToolHooks(frame);
                const bool lastFrame = o_.frames > 0 && frame == o_.frames - 1;
                if (wantCapture(frame)) startCapture();
                const bool presented = renderOneFrame(lastFrame && !o_.screenshot.empty());
                finishCapture();
                if (presented) ++frame;
            } catch (const std::exception& e) {
                if (!isDeviceLost(e)) throw;
                // Everything made from the device goes; the bake, camera and panel state stay.
                ++deviceLosses_;
                capturing_ = false; // a capture of the lost device's frame is abandoned
                logWarn("view: {}; recreating the device ({} so far)", e.what(), deviceLosses_);
                if (deviceLosses_ > 3) fail("view: the device was lost {} times", deviceLosses_);
                destroyGpu(gpu_);
                createGpu();
            }
        }
        writeProbePlot();
        finishReport();
        if (o_.validation && gpu_.ctx && gfx::validationMessageCount(*gpu_.ctx) != 0) {
            logWarn("view: the validation layer reported {} message(s)",
                    gfx::validationMessageCount(*gpu_.ctx));
            exitCode = 1;
        }
        logInfo("view: {} frames, {} device loss(es), {} rebakes ({} changed)", frame,
                deviceLosses_, rebakesDone_, rebakesChanged_);
    } catch (...) {
        report_.reset(); // waits for the child: the page is written whole or not at all
        worker_.reset();
        destroyGpu(gpu_);
        ImGui_ImplGlfw_Shutdown();
        ImGui::DestroyContext();
        glfwDestroyWindow(window_);
        throw;
    }
    worker_.reset();
    destroyGpu(gpu_);
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    glfwDestroyWindow(window_);
    return exitCode;
}

} // namespace detail

int runViewer(const ViewerOptions& options) {
    detail::Viewer viewer(options);
    return viewer.run();
}

} // namespace meridian::viewer
