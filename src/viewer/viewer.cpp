// The viewer's window loop (viewer.h, docs/viewer.md).
#include "viewer/viewer.h"

#include "bake/baker.h"
#include "core/error.h"
#include "core/image.h"
#include "core/log.h"
#include "core/weather.h"
#include "gfx/gfx.h"
#include "gfx/swapchain.h"
#include "runtime/bake_world.h"
#include "runtime/rebake.h"
#include "runtime/renderer.h"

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

namespace meridian::viewer {

namespace {

using Clock = std::chrono::steady_clock;

// The renderer owns its SectorSource; the viewer's editable source must outlive a renderer that
// is rebuilt after a device loss, so the renderer gets this forwarding handle.
class SourceRef final : public runtime::SectorSource {
  public:
    explicit SourceRef(runtime::SectorSource& s) : s_(s) {}
    const bake::BakeSettings& settings() const override { return s_.settings(); }
    const bake::SectorGrid& grid() const override { return s_.grid(); }
    const WorldIdentity& world() const override { return s_.world(); }
    const GeoLocation& location() const override { return s_.location(); }
    int find(ivec2 sector) const override { return s_.find(sector); }
    bake::Sector read(int entry) override { return s_.read(entry); }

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

void checkVk(VkResult r) {
    if (r < 0) gfx::vkFail("ImGui Vulkan backend", r);
}

bool isDeviceLost(const std::exception& e) {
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

void destroyFramebuffers(Gpu& g) {
    for (VkFramebuffer f : g.framebuffers) vkDestroyFramebuffer(g.ctx->device, f, nullptr);
    g.framebuffers.clear();
}

void createUiPass(Gpu& g) {
    VkAttachmentDescription color{};
    color.format = g.swapchain.format;
    color.samples = VK_SAMPLE_COUNT_1_BIT;
    color.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD; // the blitted frame is under the panel
    color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    color.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    color.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    color.initialLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    color.finalLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
    VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    VkSubpassDescription sub{};
    sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    sub.colorAttachmentCount = 1;
    sub.pColorAttachments = &ref;
    // The explicit barrier before the pass makes the blit visible; these only order the pass
    // with what comes before and after (present, the screenshot copy).
    std::array<VkSubpassDependency, 2> deps{};
    deps[0].srcSubpass = VK_SUBPASS_EXTERNAL;
    deps[0].dstSubpass = 0;
    deps[0].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    deps[0].dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    deps[0].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    deps[0].dstAccessMask =
        VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    deps[1].srcSubpass = 0;
    deps[1].dstSubpass = VK_SUBPASS_EXTERNAL;
    deps[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    deps[1].dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
    deps[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    deps[1].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
    VkRenderPassCreateInfo info{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
    info.attachmentCount = 1;
    info.pAttachments = &color;
    info.subpassCount = 1;
    info.pSubpasses = &sub;
    info.dependencyCount = uint32_t(deps.size());
    info.pDependencies = deps.data();
    VK_CHECK(vkCreateRenderPass(g.ctx->device, &info, nullptr, &g.uiPass));
    g.uiFormat = g.swapchain.format;
}

void createFramebuffers(Gpu& g) {
    destroyFramebuffers(g);
    for (VkImageView view : g.swapchain.views) {
        VkFramebufferCreateInfo info{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
        info.renderPass = g.uiPass;
        info.attachmentCount = 1;
        info.pAttachments = &view;
        info.width = g.swapchain.extent.width;
        info.height = g.swapchain.extent.height;
        info.layers = 1;
        VkFramebuffer fb = VK_NULL_HANDLE;
        VK_CHECK(vkCreateFramebuffer(g.ctx->device, &info, nullptr, &fb));
        g.framebuffers.push_back(fb);
    }
}

void initImguiBackend(Gpu& g) {
    ImGui_ImplVulkan_LoadFunctions(
        [](const char* name, void* user) {
            auto* ctx = static_cast<gfx::Context*>(user);
            PFN_vkVoidFunction f = vkGetDeviceProcAddr(ctx->device, name);
            return f ? f : vkGetInstanceProcAddr(ctx->instance, name);
        },
        g.ctx.get());
    std::array<VkDescriptorPoolSize, 1> sizes{{{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 16}}};
    VkDescriptorPoolCreateInfo pool{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pool.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
    pool.maxSets = 16;
    pool.poolSizeCount = uint32_t(sizes.size());
    pool.pPoolSizes = sizes.data();
    VK_CHECK(vkCreateDescriptorPool(g.ctx->device, &pool, nullptr, &g.pool));
    ImGui_ImplVulkan_InitInfo info{};
    info.Instance = g.ctx->instance;
    info.PhysicalDevice = g.ctx->physicalDevice;
    info.Device = g.ctx->device;
    info.QueueFamily = g.ctx->queueFamily;
    info.Queue = g.ctx->queue;
    info.DescriptorPool = g.pool;
    info.MinImageCount = std::max(2u, g.swapchain.minImageCount);
    info.ImageCount = std::max(info.MinImageCount, uint32_t(g.swapchain.images.size()));
    info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    info.CheckVkResultFn = checkVk;
    if (!ImGui_ImplVulkan_Init(&info, g.uiPass)) fail("view: ImGui's Vulkan backend failed");
    gfx::submitOnce(*g.ctx, [](VkCommandBuffer cmd) { ImGui_ImplVulkan_CreateFontsTexture(cmd); });
    ImGui_ImplVulkan_DestroyFontUploadObjects();
    g.imgui = true;
}

// Tears the GPU side down; tolerant of a lost device (errors are logged, not thrown).
void destroyGpu(Gpu& g) {
    if (!g.ctx) return;
    auto guarded = [](const char* what, auto&& f) {
        try {
            f();
        } catch (const std::exception& e) {
            logWarn("view: while destroying {}: {}", what, e.what());
        }
    };
    vkDeviceWaitIdle(g.ctx->device);
    if (g.imgui) guarded("ImGui", [] { ImGui_ImplVulkan_Shutdown(); });
    g.imgui = false;
    if (g.pool) vkDestroyDescriptorPool(g.ctx->device, g.pool, nullptr);
    destroyFramebuffers(g);
    if (g.uiPass) vkDestroyRenderPass(g.ctx->device, g.uiPass, nullptr);
    guarded("the frame", [&] { gfx::destroyFrame(*g.ctx, g.frame); });
    if (g.readback.buffer) gfx::destroyBuffer(*g.ctx, g.readback);
    guarded("the renderer", [&] { g.renderer.reset(); });
    gfx::destroySwapchain(*g.ctx, g.swapchain);
    gfx::ContextPtr ctx = std::move(g.ctx);
    g = Gpu{};
    ctx.reset(); // the device, the surface and the instance last
}

// ---- Debug drawing: world points projected onto ImGui's background draw list ----

struct View {
    mat4 viewProj{1.0f};
    vec2 size{1.0f};
    float focalPx = 1.0f; // pixels per unit at distance 1
};

bool project(const View& v, vec3 p, vec2* screen, float* w) {
    const vec4 c = v.viewProj * vec4(p, 1.0f);
    if (c.w < 0.05f) return false;
    *screen = vec2((c.x / c.w * 0.5f + 0.5f) * v.size.x, (c.y / c.w * 0.5f + 0.5f) * v.size.y);
    *w = c.w;
    return true;
}

// A world segment clipped to the near plane (w > 0.05) and drawn.
void drawSegment(ImDrawList* dl, const View& v, vec3 a, vec3 b, ImU32 colour, float thickness) {
    vec4 ca = v.viewProj * vec4(a, 1.0f), cb = v.viewProj * vec4(b, 1.0f);
    const float eps = 0.05f;
    if (ca.w < eps && cb.w < eps) return;
    if (ca.w < eps) ca = glm::mix(ca, cb, (eps - ca.w) / (cb.w - ca.w));
    if (cb.w < eps) cb = glm::mix(cb, ca, (eps - cb.w) / (ca.w - cb.w));
    auto toScreen = [&](vec4 c) {
        return ImVec2((c.x / c.w * 0.5f + 0.5f) * v.size.x, (c.y / c.w * 0.5f + 0.5f) * v.size.y);
    };
    dl->AddLine(toScreen(ca), toScreen(cb), colour, thickness);
}

// A sector's box (XY rectangle, scene height range) against the frustum in clip space: outside
// when all 8 corners lie beyond one clip plane.
bool boxVisible(const View& v, vec3 lo, vec3 hi) {
    std::array<vec4, 8> c;
    for (int i = 0; i < 8; ++i)
        c[size_t(i)] =
            v.viewProj * vec4(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z, 1);
    auto allOut = [&](auto outside) { return std::all_of(c.begin(), c.end(), outside); };
    return !(
        allOut([](vec4 p) { return p.x < -p.w; }) || allOut([](vec4 p) { return p.x > p.w; }) ||
        allOut([](vec4 p) { return p.y < -p.w; }) || allOut([](vec4 p) { return p.y > p.w; }) ||
        allOut([](vec4 p) { return p.z < 0.0f; }) || allOut([](vec4 p) { return p.z > p.w; }));
}

std::string cameraString(const render::Camera& c) {
    return fmt::format("{:.3f},{:.3f},{:.3f}:{:.3f},{:.3f},{:.3f}", c.position.x, c.position.y,
                       c.position.z, c.target.x, c.target.y, c.target.z);
}

ImVec4 irradianceSwatch(vec3 e) {
    // Display only: Reinhard, then the sRGB curve ImGui expects for its colours.
    vec3 d = e / (vec3(1.0f) + e);
    for (int i = 0; i < 3; ++i) d[i] = std::pow(std::clamp(d[i], 0.0f, 1.0f), 1.0f / 2.2f);
    return ImVec4(d.x, d.y, d.z, 1.0f);
}

// ---- The viewer ----

class Viewer {
  public:
    explicit Viewer(const ViewerOptions& o) : o_(o) {}
    int run();

  private:
    void loadBake();
    void createGpu();
    bool recreateSwapchain();
    bool renderOneFrame(bool screenshot);
    void updateCamera(float dt);
    void buildUi();
    void drawOverlays(const View& view);
    void drawFroxelSlice(const View& view);
    void serviceRebake(const View& view);
    void saveBake();

    ViewerOptions o_;
    GLFWwindow* window_ = nullptr;
    std::shared_ptr<const World> world_;
    std::unique_ptr<runtime::EditableSectorSource> source_;
    std::unique_ptr<runtime::RebakeWorker> worker_;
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
    std::optional<bake::ProbeLocation> picked_;
    int deviceLosses_ = 0;
};

void Viewer::loadBake() {
    if (!o_.bake.empty()) {
        auto bakeData = std::make_shared<const bake::Bake>(bake::readBake(o_.bake));
        world_ = std::make_shared<const World>(
            runtime::loadBakeWorld(bakeData->world, o_.bake, o_.scene));
        source_ = std::make_unique<runtime::EditableSectorSource>(std::move(bakeData));
        return;
    }
    // No bake given: bake the scene in memory (default settings) so that there is GI to see.
    const SceneSpec spec = o_.scene.value_or(SceneSpec{});
    auto world = std::make_shared<const World>(loadScene(spec));
    logInfo("view: no --bake given: baking {} in memory (default settings)...", spec.scene);
    auto inputs = runtime::makeBakeInputs(world, world->location);
    bake::BakeRunOptions run;
    run.quiet = true;
    bake::BakeResult result = bake::bakeWorld(inputs->scene(), bake::BakeSettings{}, run);
    logInfo("view: baked {} probes in {:.1f} s", result.stats.probes, result.stats.total);
    world_ = world;
    source_ = std::make_unique<runtime::EditableSectorSource>(
        std::make_shared<const bake::Bake>(std::move(result.bake)));
}

void Viewer::createGpu() {
    uint32_t count = 0;
    const char** names = glfwGetRequiredInstanceExtensions(&count);
    if (!names) fail("view: GLFW finds no Vulkan surface support (libvulkan.so.1?)");
    gfx::ContextDesc desc;
    desc.validation = o_.validation;
    for (uint32_t i = 0; i < count; ++i) desc.instanceExtensions.push_back(names[i]);
    GLFWwindow* window = window_;
    desc.createSurface = [window](VkInstance instance) {
        VkSurfaceKHR surface = VK_NULL_HANDLE;
        VkResult r = glfwCreateWindowSurface(instance, window, nullptr, &surface);
        if (r != VK_SUCCESS) gfx::vkFail("glfwCreateWindowSurface", r);
        return surface;
    };
    gpu_.ctx = gfx::createContext(desc);
    gpu_.frame = gfx::createFrame(*gpu_.ctx);
    runtime::RendererSettings settings;
    gpu_.renderer = runtime::Renderer::create(*gpu_.ctx, world_,
                                              std::make_unique<SourceRef>(*source_), settings);
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    gpu_.haveSwapchain =
        gfx::createSwapchain(*gpu_.ctx, gpu_.swapchain, {{uint32_t(w), uint32_t(h)}, o_.vsync});
    if (gpu_.haveSwapchain) {
        createUiPass(gpu_);
        createFramebuffers(gpu_);
        initImguiBackend(gpu_);
    }
    logInfo("view: {}", gfx::describeDevice(gpu_.ctx->info));
}

bool Viewer::recreateSwapchain() {
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    if (w == 0 || h == 0) return false; // minimized: wait
    const bool had = gpu_.haveSwapchain;
    gpu_.haveSwapchain =
        gfx::createSwapchain(*gpu_.ctx, gpu_.swapchain, {{uint32_t(w), uint32_t(h)}, o_.vsync});
    if (!gpu_.haveSwapchain) return false;
    if (gpu_.uiPass && gpu_.uiFormat != gpu_.swapchain.format) {
        // A new format needs a new render pass, and ImGui's pipeline is built for the pass.
        if (gpu_.imgui) ImGui_ImplVulkan_Shutdown();
        gpu_.imgui = false;
        vkDestroyDescriptorPool(gpu_.ctx->device, gpu_.pool, nullptr);
        gpu_.pool = VK_NULL_HANDLE;
        destroyFramebuffers(gpu_);
        vkDestroyRenderPass(gpu_.ctx->device, gpu_.uiPass, nullptr);
        gpu_.uiPass = VK_NULL_HANDLE;
    }
    if (!gpu_.uiPass) createUiPass(gpu_);
    createFramebuffers(gpu_);
    if (!gpu_.imgui)
        initImguiBackend(gpu_);
    else
        ImGui_ImplVulkan_SetMinImageCount(std::max(2u, gpu_.swapchain.minImageCount));
    if (had) logDebug("view: swapchain recreated at {}x{}", w, h);
    resized_ = false;
    return true;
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
    bake::writeBake(o_.bake, *source_->bake()); // temporary file + rename: atomic
    lastSave_ = fmt::format("saved {} ({} edits)", o_.bake, source_->edits());
    logInfo("view: {}", lastSave_);
}

void Viewer::serviceRebake(const View& view) {
    if (!worker_) return;
    while (std::optional<runtime::RebakeResult> r = worker_->poll()) {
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
    const bake::Bake& b = *source_->bake();
    const Aabb bounds = gpu_.renderer->frame().sceneBounds();
    std::vector<ivec2> visible;
    for (const runtime::Slot& s : streamer.slots()) {
        if (s.state != runtime::SlotState::Loaded) continue;
        const bake::Region r = runtime::sectorRegion(b, s.sector);
        if (boxVisible(view, vec3(r.min, bounds.min.z), vec3(r.max, bounds.max.z)))
            visible.push_back(s.sector);
    }
    if (visible.empty()) return;
    std::sort(visible.begin(), visible.end(),
              [](ivec2 a, ivec2 c) { return a.y != c.y ? a.y < c.y : a.x < c.x; });
    worker_->request(source_->bake(), visible[rebakeCursor_++ % visible.size()]);
}

// The froxel slice: one depth slice of the fog's froxel volume (render::readFogSlice, read back
// after the frame finished), drawn over the screen region each froxel covers (the volume is
// camera-aligned: froxel (x, y) spans the screen's uv [x, x + 1) / width, like fog apply reads
// it). Large grids are drawn every `step` froxels so the overlay stays a few thousand quads.
void Viewer::drawFroxelSlice(const View& view) {
    const render::FogPass& fog = gpu_.renderer->frame().fog();
    if (!showFroxels_ || !fog.settings.enabled || !fog.integrated.image) return;
    const render::FogVolume volume =
        froxelQuantity_ == 2 ? render::FogVolume::Density : render::FogVolume::Integrated;
    const ImageF slice = render::readFogSlice(gpu_.renderer->frame().context(), fog, volume,
                                              uint32_t(std::max(froxelSlice_, 0)));
    float densityMax = 1e-6f;
    if (froxelQuantity_ == 2)
        for (size_t i = 0; i < slice.rgba.size(); i += 4)
            densityMax = std::max(densityMax, slice.rgba[i]);
    ImDrawList* dl = ImGui::GetBackgroundDrawList();
    const uint32_t step =
        std::max(1u, uint32_t(std::ceil(std::sqrt(float(slice.width * slice.height) / 6000.0f))));
    const float sx = view.size.x / float(slice.width), sy = view.size.y / float(slice.height);
    const auto byte = [](float v) { return int(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f); };
    const int alpha = byte(froxelOpacity_);
    for (uint32_t y = 0; y < slice.height; y += step)
        for (uint32_t x = 0; x < slice.width; x += step) {
            const float* f = slice.pixel(x, y);
            ImU32 c;
            if (froxelQuantity_ == 0) { // radiance, Reinhard-compressed for display
                const float k = 4.0f;
                c = IM_COL32(byte(k * f[0] / (1.0f + k * f[0])), byte(k * f[1] / (1.0f + k * f[1])),
                             byte(k * f[2] / (1.0f + k * f[2])), alpha);
            } else if (froxelQuantity_ == 1) {
                c = IM_COL32(byte(f[3]), byte(f[3]), byte(f[3]), alpha);
            } else {
                const int d = byte(f[0] / densityMax);
                c = IM_COL32(d, d, 255 - d / 2, alpha);
            }
            dl->AddRectFilled(ImVec2(float(x) * sx, float(y) * sy),
                              ImVec2(float(std::min(x + step, slice.width)) * sx,
                                     float(std::min(y + step, slice.height)) * sy),
                              c);
        }
}

void Viewer::drawOverlays(const View& view) {
    drawFroxelSlice(view);
    ImDrawList* dl = ImGui::GetBackgroundDrawList();
    const bake::Bake& b = *source_->bake();
    const auto& streamer = gpu_.renderer->runtime().streamer();
    const Aabb bounds = gpu_.renderer->frame().sceneBounds();
    const float ground = bounds.min.z;
    const float size = b.sectorSize();
    if (showSectors_ && streamer.hasCenter()) {
        const int half = runtime::kWindowSide / 2;
        for (int dy = -half; dy <= half; ++dy)
            for (int dx = -half; dx <= half; ++dx) {
                const ivec2 s = streamer.centerSector() + ivec2(dx, dy);
                const vec2 lo = b.grid.origin + vec2(s) * size, hi = lo + vec2(size);
                const bool sel = s == selected_;
                const ImU32 c = sel ? IM_COL32(255, 230, 0, 255) : IM_COL32(80, 200, 255, 160);
                const float t = sel ? 2.5f : 1.0f;
                drawSegment(dl, view, vec3(lo.x, lo.y, ground), vec3(hi.x, lo.y, ground), c, t);
                drawSegment(dl, view, vec3(hi.x, lo.y, ground), vec3(hi.x, hi.y, ground), c, t);
                drawSegment(dl, view, vec3(hi.x, hi.y, ground), vec3(lo.x, hi.y, ground), c, t);
                drawSegment(dl, view, vec3(lo.x, hi.y, ground), vec3(lo.x, lo.y, ground), c, t);
            }
    }
    picked_.reset();
    if (!showProbes_) return;
    const ImVec2 mouse = ImGui::GetIO().MousePos;
    float bestW = 1e30f;
    const uint32_t n = b.settings.sectorProbes;
    for (const runtime::Slot& slot : streamer.slots()) {
        if (slot.state != runtime::SlotState::Loaded) continue;
        const int at = b.findSector(slot.sector);
        if (at < 0) continue;
        const bake::Sector& sector = b.sectors[size_t(at)];
        for (uint32_t v = 0; v < n; ++v)
            for (uint32_t u = 0; u < n; ++u) {
                const bake::ProbeInfo& p = sector.probes[v * n + u];
                const ivec2 column = sector.index * int(n) + ivec2(int(u), int(v));
                // Trimmed columns store no height: drawn at the world's lowest ground level.
                const bool trimmed = p.state == bake::ProbeState::Empty;
                const vec3 pos = bake::columnPosition(
                    b, column, trimmed ? ground + b.settings.probeHeight : p.z);
                vec2 sp;
                float w = 0.0f;
                if (!project(view, pos, &sp, &w)) continue;
                if (sp.x < -20 || sp.y < -20 || sp.x > view.size.x + 20 || sp.y > view.size.y + 20)
                    continue;
                const float radius = std::clamp(0.2f * view.focalPx / w, 1.5f, 12.0f);
                ImU32 c = trimmed                                 ? IM_COL32(230, 60, 60, 150)
                          : p.state == bake::ProbeState::Replaced ? IM_COL32(255, 160, 0, 255)
                                                                  : IM_COL32(60, 220, 90, 255);
                if (trimmed) {
                    dl->AddCircle(ImVec2(sp.x, sp.y), radius * 0.6f, c);
                    continue;
                }
                // A "sphere": a filled disc with a highlight, sized by distance.
                dl->AddCircleFilled(ImVec2(sp.x, sp.y), radius, c);
                dl->AddCircleFilled(ImVec2(sp.x - radius * 0.3f, sp.y - radius * 0.3f),
                                    radius * 0.35f, IM_COL32(255, 255, 255, 120));
                const float dx = mouse.x - sp.x, dy = mouse.y - sp.y;
                if (dx * dx + dy * dy <= (radius + 4) * (radius + 4) && w < bestW) {
                    bestW = w;
                    picked_ = bake::nearestProbe(b, pos);
                }
            }
    }
    if (picked_ && picked_->sector >= 0) {
        vec2 sp;
        float w = 0.0f;
        if (project(view, picked_->position, &sp, &w))
            dl->AddCircle(ImVec2(sp.x, sp.y), std::clamp(0.2f * view.focalPx / w, 1.5f, 12.0f) + 3,
                          IM_COL32(255, 255, 255, 255), 0, 2.0f);
        if (ImGui::IsMouseClicked(ImGuiMouseButton_Left) && !ImGui::GetIO().WantCaptureMouse)
            selected_ = picked_->sectorIndex;
    }
}

void Viewer::buildUi() {
    runtime::Renderer& r = *gpu_.renderer;
    ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(360, 620), ImGuiCond_FirstUseEver);
    ImGui::Begin("Meridian");
    ImGui::TextWrapped("%s", gfx::describeDevice(gpu_.ctx->info).c_str());
    ImGui::Text("%ux%u, %.1f fps", gpu_.swapchain.extent.width, gpu_.swapchain.extent.height,
                ImGui::GetIO().Framerate);
    if (ImGui::CollapsingHeader("Time and weather", ImGuiTreeNodeFlags_DefaultOpen)) {
        float h = float(hour_);
        if (ImGui::SliderFloat("hour", &h, 0.0f, 24.0f, "%.2f h")) hour_ = h;
        ImGui::SliderFloat("play speed", &playSpeed_, -4.0f, 4.0f, "%.2f h/s");
        std::vector<const char*> names;
        for (const auto& s : weatherNames_) names.push_back(s.c_str());
        if (ImGui::Combo("weather", &weatherIndex_, names.data(), int(names.size())))
            preset_ = loadWeather(weatherNames_[size_t(weatherIndex_)]);
    }
    if (ImGui::CollapsingHeader("Terms", ImGuiTreeNodeFlags_DefaultOpen)) {
        render::FrameSettings& s = r.frame().settings();
        ImGui::Checkbox("direct (sun/moon)", &s.direct);
        ImGui::SameLine();
        ImGui::Checkbox("shadows", &s.shadows);
        ImGui::Checkbox("sky", &s.sky);
        ImGui::SameLine();
        ImGui::Checkbox("world AO", &s.worldAo.enabled);
        ImGui::Checkbox("probe GI", &r.runtime().settings().enabled);
        ImGui::SameLine();
        ImGui::Checkbox("indirect term", &s.indirect);
        ImGui::Checkbox("SSAO", &s.ssao.enabled);
        ImGui::SameLine();
        ImGui::Checkbox("SSR", &s.ssr.enabled);
        ImGui::Checkbox("fog", &s.fog.enabled);
        ImGui::SameLine();
        ImGui::Checkbox("rain", &s.rain.enabled);
    }
    if (ImGui::CollapsingHeader("Debug views", ImGuiTreeNodeFlags_DefaultOpen)) {
        ImGui::Checkbox("probes", &showProbes_);
        ImGui::SameLine();
        ImGui::Checkbox("sector borders", &showSectors_);
        ImGui::SameLine();
        ImGui::Checkbox("probe under cursor", &showPicked_);
        ImGui::Checkbox("froxel slice", &showFroxels_);
        if (showFroxels_) {
            const render::FogPass& fog = gpu_.renderer->frame().fog();
            const int slices = int(fog.settings.slices);
            ImGui::SliderInt("slice", &froxelSlice_, 0, slices - 1);
            froxelSlice_ = std::clamp(froxelSlice_, 0, slices - 1);
            const char* quantities[] = {"in-scattering", "transmittance", "density"};
            ImGui::Combo("quantity", &froxelQuantity_, quantities, 3);
            ImGui::SliderFloat("opacity", &froxelOpacity_, 0.1f, 1.0f);
            const float far = shared::fogSliceDepth(float(froxelSlice_ + 1) / float(slices),
                                                    fog.settings.range, fog.settings.depthCurve);
            ImGui::Text("slice %d of %d: the fog from the camera out to %.1f m%s", froxelSlice_,
                        slices, far, fog.settings.enabled ? "" : " (fog is off)");
        }
        ImGui::TextColored(ImVec4(0.25f, 0.86f, 0.35f, 1), "navmesh");
        ImGui::SameLine();
        ImGui::TextColored(ImVec4(1, 0.63f, 0, 1), "replaced");
        ImGui::SameLine();
        ImGui::TextColored(ImVec4(0.9f, 0.25f, 0.25f, 1), "trimmed");
        if (showPicked_ && picked_ && picked_->sector >= 0) {
            const bake::Bake& b = *source_->bake();
            const bake::Sector& sec = b.sectors[size_t(picked_->sector)];
            const bake::ProbeIrradiance e =
                bake::probeAtHour(b, sec, picked_->probe.x, picked_->probe.y, hour_);
            const bake::ProbeInfo& info =
                sec.probes[picked_->probe.y * b.settings.sectorProbes + picked_->probe.x];
            ImGui::Text("probe column (%d, %d), sector (%d, %d), %s", picked_->column.x,
                        picked_->column.y, picked_->sectorIndex.x, picked_->sectorIndex.y,
                        info.state == bake::ProbeState::Replaced ? "replaced" : "baked");
            for (int i = 0; i < 4; ++i) {
                const vec3 c = e.basis[size_t(i)];
                ImGui::ColorButton(fmt::format("##basis{}", i).c_str(), irradianceSwatch(c),
                                   ImGuiColorEditFlags_NoTooltip, ImVec2(14, 14));
                ImGui::SameLine();
                ImGui::Text("basis %d: %.3f %.3f %.3f", i, c.x, c.y, c.z);
            }
        }
    }
    if (ImGui::CollapsingHeader("GPU", ImGuiTreeNodeFlags_DefaultOpen)) {
        for (const auto& t : stats_.gpuMs) ImGui::Text("%-10s %7.2f ms", t.name.c_str(), t.ms);
        ImGui::Text("total      %7.2f ms   runtime update %.3f ms", stats_.gpuTotalMs,
                    stats_.runtimeUpdateMs);
        ImGui::Text("sectors resident %d, reads %llu", stats_.sectorsResident,
                    static_cast<unsigned long long>(stats_.sectorReadsTotal));
    }
    if (ImGui::CollapsingHeader("Camera", ImGuiTreeNodeFlags_DefaultOpen)) {
        ImGui::TextWrapped("right mouse: look; WASD: move; Q/E: down/up; shift: faster");
        ImGui::SliderFloat("speed", &moveSpeed_, 0.5f, 100.0f, "%.1f m/s",
                           ImGuiSliderFlags_Logarithmic);
        std::string cam = cameraString(camera_);
        ImGui::TextWrapped("--camera %s", cam.c_str());
        if (ImGui::Button("copy camera")) ImGui::SetClipboardText(cam.c_str());
    }
    if (ImGui::CollapsingHeader("Baking", ImGuiTreeNodeFlags_DefaultOpen)) {
        if (ImGui::Checkbox("rebake visible sectors in the background", &rebakeVisible_) &&
            rebakeVisible_ && !worker_)
            worker_ = std::make_unique<runtime::RebakeWorker>(world_, source_->location(),
                                                              o_.rebakeThreads);
        ImGui::InputInt2("selected sector", &selected_.x);
        if (ImGui::Button("rebake selected sector")) {
            if (!worker_)
                worker_ = std::make_unique<runtime::RebakeWorker>(world_, source_->location(),
                                                                  o_.rebakeThreads);
            worker_->request(source_->bake(), selected_);
        }
        ImGui::SameLine();
        if (ImGui::Button("save bake")) saveBake();
        ImGui::Checkbox("save after each changed sector", &autosave_);
        ImGui::Text("worker: %s", worker_ ? worker_->status().c_str() : "not started");
        ImGui::Text("rebakes %llu (%llu changed), last %.2f s",
                    static_cast<unsigned long long>(rebakesDone_),
                    static_cast<unsigned long long>(rebakesChanged_), lastRebakeSeconds_);
        if (!lastSave_.empty()) ImGui::TextWrapped("%s", lastSave_.c_str());
    }
    ImGui::End();
}

// Returns whether an image was presented (not while minimized or when the swapchain was out of
// date: the caller tries again).
bool Viewer::renderOneFrame(bool screenshot) {
    if (!gpu_.haveSwapchain || resized_)
        if (!recreateSwapchain()) return false;
    uint32_t index = 0;
    gfx::SwapStatus acquired = gfx::acquireImage(*gpu_.ctx, gpu_.swapchain, &index);
    if (acquired == gfx::SwapStatus::OutOfDate) {
        resized_ = true;
        return false;
    }
    const VkExtent2D extent = gpu_.swapchain.extent;

    // The offscreen frame, exactly as `meridian render` makes it (Renderer::renderFrame).
    runtime::FrameRequest request;
    request.camera = camera_;
    request.hour = hour_;
    request.weather = evaluate(preset_, hour_, source_->location());
    runtime::FrameOptions options;
    options.width = extent.width;
    options.height = extent.height;
    options.readHdr = false;
    runtime::FrameOutput out = gpu_.renderer->renderFrame(request, options);
    stats_ = out.stats;

    const float aspect = float(extent.width) / float(extent.height);
    View view;
    view.viewProj = camera_.projection(aspect) * camera_.view();
    view.size = vec2(extent.width, extent.height);
    view.focalPx = 0.5f * float(extent.height) / std::tan(glm::radians(camera_.fovYDegrees) * 0.5f);
    serviceRebake(view);

    ImGui_ImplVulkan_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    if (showUi_) {
        drawOverlays(view);
        buildUi();
    }
    ImGui::Render();

    const gfx::Image& final = gpu_.renderer->frame().finalImage();
    const VkImage target = gpu_.swapchain.images[index];
    VkCommandBuffer cmd = gfx::beginFrame(*gpu_.ctx, gpu_.frame);
    // renderFrame waited for its frame, so the final image needs only its layout changed.
    gfx::pipelineBarrier(
        cmd,
        {gfx::imageBarrier(final, VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE,
                           VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_BLIT_BIT,
                           VK_ACCESS_2_TRANSFER_READ_BIT, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL),
         // Chained to the acquire semaphore's wait at the blit stage.
         gfx::imageBarrier(target, VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_NONE,
                           VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_BLIT_BIT,
                           VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL)});
    VkImageBlit blit{};
    blit.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    blit.srcOffsets[1] = {int32_t(final.extent.width), int32_t(final.extent.height), 1};
    blit.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    blit.dstOffsets[1] = {int32_t(extent.width), int32_t(extent.height), 1};
    // Same size and both 8-bit sRGB: NEAREST copies the encoded values (the BGRA swizzle aside).
    vkCmdBlitImage(cmd, final.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, target,
                   VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &blit, VK_FILTER_NEAREST);
    gfx::pipelineBarrier(
        cmd,
        {gfx::imageBarrier(
             final, VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_NONE,
             VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
             VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL),
         gfx::imageBarrier(
             target, VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
             VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
             VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
             VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL)});
    VkRenderPassBeginInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    rp.renderPass = gpu_.uiPass;
    rp.framebuffer = gpu_.framebuffers[index];
    rp.renderArea = {{0, 0}, extent};
    vkCmdBeginRenderPass(cmd, &rp, VK_SUBPASS_CONTENTS_INLINE);
    ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), cmd);
    vkCmdEndRenderPass(cmd);

    const bool copy = screenshot && (gpu_.swapchain.usage & VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
    if (copy) {
        const VkDeviceSize bytes = VkDeviceSize(extent.width) * extent.height * 4;
        if (gpu_.readback.size != bytes) {
            if (gpu_.readback.buffer) gfx::destroyBuffer(*gpu_.ctx, gpu_.readback);
            gpu_.readback = gfx::createBuffer(*gpu_.ctx, {.size = bytes,
                                                          .usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                                          .memory = gfx::MemoryUsage::Readback,
                                                          .name = "screenshot"});
        }
        gfx::pipelineBarrier(
            cmd,
            gfx::imageBarrier(target, VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_NONE,
                              VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_PIPELINE_STAGE_2_COPY_BIT,
                              VK_ACCESS_2_TRANSFER_READ_BIT, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL));
        VkBufferImageCopy region{};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {extent.width, extent.height, 1};
        vkCmdCopyImageToBuffer(cmd, target, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                               gpu_.readback.buffer, 1, &region);
        gfx::pipelineBarrier(
            cmd, gfx::imageBarrier(target, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_NONE,
                                   VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                                   VK_PIPELINE_STAGE_2_BOTTOM_OF_PIPE_BIT, VK_ACCESS_2_NONE,
                                   VK_IMAGE_LAYOUT_PRESENT_SRC_KHR));
        gfx::pipelineBarrier(
            cmd, gfx::bufferBarrier(gpu_.readback.buffer, VK_PIPELINE_STAGE_2_COPY_BIT,
                                    VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                                    VK_ACCESS_2_HOST_READ_BIT));
    }

    VkSemaphoreSubmitInfo wait{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
    wait.semaphore = gpu_.swapchain.acquired;
    wait.stageMask = VK_PIPELINE_STAGE_2_BLIT_BIT;
    VkSemaphoreSubmitInfo signal{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
    signal.semaphore = gpu_.swapchain.presentReady[index];
    signal.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    gfx::submitFrame(*gpu_.ctx, gpu_.frame, {&wait, 1}, {&signal, 1});
    gfx::SwapStatus presented = gfx::presentImage(*gpu_.ctx, gpu_.swapchain, index);
    if (presented != gfx::SwapStatus::Ok || acquired == gfx::SwapStatus::Suboptimal)
        resized_ = true;
    // One frame in flight: the acquire semaphore and the command buffer are reused next frame.
    gfx::waitFrame(*gpu_.ctx, gpu_.frame);

    if (screenshot) {
        Image8 shot;
        if (copy) {
            shot.width = extent.width;
            shot.height = extent.height;
            const auto* src = static_cast<const uint8_t*>(gpu_.readback.data);
            shot.rgba.assign(src, src + gpu_.readback.size);
            if (gpu_.swapchain.format == VK_FORMAT_B8G8R8A8_SRGB ||
                gpu_.swapchain.format == VK_FORMAT_B8G8R8A8_UNORM)
                for (size_t i = 0; i < shot.rgba.size(); i += 4)
                    std::swap(shot.rgba[i], shot.rgba[i + 2]);
            for (size_t i = 3; i < shot.rgba.size(); i += 4) shot.rgba[i] = 255;
        } else {
            logWarn("view: the swapchain cannot be read back; --screenshot saves the renderer's "
                    "final image (without the panel)");
            shot = out.final;
        }
        writePng(o_.screenshot, shot);
        logInfo("view: screenshot {}x{} -> {}", shot.width, shot.height, o_.screenshot);
    }
    return true;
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
    rebakeVisible_ = o_.rebakeVisible;
    camera_ = o_.camera.empty() ? runtime::defaultCamera(*world_) : render::parseCamera(o_.camera);
    {
        const bake::Bake& b = *source_->bake();
        selected_ = runtime::sectorOfPoint(b.settings, b.grid, vec2(camera_.target));
    }
    if (rebakeVisible_)
        worker_ =
            std::make_unique<runtime::RebakeWorker>(world_, source_->location(), o_.rebakeThreads);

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
                const bool lastFrame = o_.frames > 0 && frame == o_.frames - 1;
                if (renderOneFrame(lastFrame && !o_.screenshot.empty())) ++frame;
            } catch (const std::exception& e) {
                if (!isDeviceLost(e)) throw;
                // Everything made from the device goes; the bake, camera and panel state stay.
                ++deviceLosses_;
                logWarn("view: {}; recreating the device ({} so far)", e.what(), deviceLosses_);
                if (deviceLosses_ > 3) fail("view: the device was lost {} times", deviceLosses_);
                destroyGpu(gpu_);
                createGpu();
            }
        }
        if (o_.validation && gpu_.ctx && gfx::validationMessageCount(*gpu_.ctx) != 0) {
            logWarn("view: the validation layer reported {} message(s)",
                    gfx::validationMessageCount(*gpu_.ctx));
            exitCode = 1;
        }
        logInfo("view: {} frames, {} device loss(es), {} rebakes ({} changed)", frame,
                deviceLosses_, rebakesDone_, rebakesChanged_);
    } catch (...) {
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

} // namespace

int runViewer(const ViewerOptions& options) {
    Viewer viewer(options);
    return viewer.run();
}

} // namespace meridian::viewer
