// The viewer's window and GPU side: the swapchain, the ImGui backend, and each frame put on
// screen (viewer_internal.h).
#include "viewer/viewer_internal.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

namespace meridian::viewer::detail {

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
    settings.frame.cascades.mapSize = o_.shadowMapSize;
    settings.frame.fog.width = o_.fogWidth;
    settings.frame.fog.height = o_.fogHeight;
    settings.frame.fog.slices = o_.fogSlices;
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
    const runtime::FrameOutput out = renderOffscreen(extent);

    const float aspect = float(extent.width) / float(extent.height);
    View view;
    view.viewProj = camera_.projection(aspect) * camera_.view();
    view.size = vec2(extent.width, extent.height);
    view.focalPx = 0.5f * float(extent.height) / std::tan(glm::radians(camera_.fovYDegrees) * 0.5f);
    serviceRebake(view);

    ImGui_ImplVulkan_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    // Test hook (--cursor): ImGui's mouse where the GLFW backend would put the cursor's position;
    // picking and the panel read it from there as they do for a real mouse.
    if (o_.cursor) ImGui::GetIO().MousePos = ImVec2(o_.cursor->first, o_.cursor->second);
    ImGui::NewFrame();
    if (showUi_) {
        drawOverlays(view);
        buildUi();
    }
    ImGui::Render();

    VkCommandBuffer cmd = gfx::beginFrame(*gpu_.ctx, gpu_.frame);
    recordPresent(cmd, index, extent);
    const bool copied = screenshot && recordScreenshotCopy(cmd, index, extent);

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

    if (screenshot) saveScreenshot(copied, extent, out);
    return true;
}

runtime::FrameOutput Viewer::renderOffscreen(VkExtent2D extent) {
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
    return out;
}

// The final image blitted to the swapchain image, then the panel drawn over it.
void Viewer::recordPresent(VkCommandBuffer cmd, uint32_t index, VkExtent2D extent) {
    const gfx::Image& final = gpu_.renderer->frame().finalImage();
    const VkImage target = gpu_.swapchain.images[index];
    // The final image after the tone map's write (its record); the swapchain image is not a
    // gfx::Image, its barrier is written here, chained to the acquire semaphore's wait at the
    // blit stage.
    gfx::use(cmd, final, gfx::transferRead());
    gfx::pipelineBarrier(cmd,
                         gfx::imageBarrier(target, VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_NONE,
                                           VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_BLIT_BIT,
                                           VK_ACCESS_2_TRANSFER_WRITE_BIT,
                                           VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL));
    VkImageBlit blit{};
    blit.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    blit.srcOffsets[1] = {int32_t(final.extent.width), int32_t(final.extent.height), 1};
    blit.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    blit.dstOffsets[1] = {int32_t(extent.width), int32_t(extent.height), 1};
    // Same size and both 8-bit sRGB: NEAREST copies the encoded values (the BGRA swizzle aside).
    vkCmdBlitImage(cmd, final.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, target,
                   VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &blit, VK_FILTER_NEAREST);
    // The next frame's tone map waits on the blit's read from the final image's record.
    gfx::pipelineBarrier(cmd, gfx::imageBarrier(target, VK_PIPELINE_STAGE_2_BLIT_BIT,
                                                VK_ACCESS_2_TRANSFER_WRITE_BIT,
                                                VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                                                VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                                                VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT |
                                                    VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                                                VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL));
    VkRenderPassBeginInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    rp.renderPass = gpu_.uiPass;
    rp.framebuffer = gpu_.framebuffers[index];
    rp.renderArea = {{0, 0}, extent};
    vkCmdBeginRenderPass(cmd, &rp, VK_SUBPASS_CONTENTS_INLINE);
    ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), cmd);
    vkCmdEndRenderPass(cmd);
}

// The presented image copied to the read-back buffer; false when the swapchain cannot be read.
bool Viewer::recordScreenshotCopy(VkCommandBuffer cmd, uint32_t index, VkExtent2D extent) {
    if (!(gpu_.swapchain.usage & VK_IMAGE_USAGE_TRANSFER_SRC_BIT)) return false;
    const VkImage target = gpu_.swapchain.images[index];
    const VkDeviceSize bytes = VkDeviceSize(extent.width) * extent.height * 4;
    if (gpu_.readback.size != bytes) {
        if (gpu_.readback.buffer) gfx::destroyBuffer(*gpu_.ctx, gpu_.readback);
        gpu_.readback = gfx::createBuffer(*gpu_.ctx, {.size = bytes,
                                                      .usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                                      .memory = gfx::MemoryUsage::Readback,
                                                      .name = "screenshot"});
    }
    gfx::pipelineBarrier(cmd, gfx::imageBarrier(target, VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                                                VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
                                                VK_PIPELINE_STAGE_2_COPY_BIT,
                                                VK_ACCESS_2_TRANSFER_READ_BIT,
                                                VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL));
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {extent.width, extent.height, 1};
    vkCmdCopyImageToBuffer(cmd, target, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, gpu_.readback.buffer,
                           1, &region);
    gfx::pipelineBarrier(cmd,
                         gfx::imageBarrier(target, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_NONE,
                                           VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                                           VK_PIPELINE_STAGE_2_BOTTOM_OF_PIPE_BIT, VK_ACCESS_2_NONE,
                                           VK_IMAGE_LAYOUT_PRESENT_SRC_KHR));
    gfx::pipelineBarrier(cmd, gfx::bufferBarrier(gpu_.readback.buffer, VK_PIPELINE_STAGE_2_COPY_BIT,
                                                 VK_ACCESS_2_TRANSFER_WRITE_BIT,
                                                 VK_PIPELINE_STAGE_2_HOST_BIT,
                                                 VK_ACCESS_2_HOST_READ_BIT));
    return true;
}

void Viewer::saveScreenshot(bool copied, VkExtent2D extent, const runtime::FrameOutput& out) {
    Image8 shot;
    if (copied) {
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

} // namespace meridian::viewer::detail
