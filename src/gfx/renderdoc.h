// Frame capture through RenderDoc's in-application API (renderdoc_app.h, Debian's
// librenderdoc-dev; https://renderdoc.org/docs/in_application_api.html). The library is loaded at
// run time with dlopen, never linked: Meridian runs without it, and only a capture asks for it.
//
// RenderDoc hooks Vulkan through its implicit layer (VK_LAYER_RENDERDOC_Capture, enabled by
// ENABLE_VULKAN_RENDERDOC_CAPTURE=1), so load() must run before the Vulkan instance is created;
// then start(instance) ... end(instance, file) brackets the GPU work of one frame.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

struct VkInstance_T;

namespace meridian::gfx {

class RenderDocCapture {
  public:
    // Loads the library ($MERIDIAN_RENDERDOC_LIBRARY, default librenderdoc.so) and its API.
    // Throws Error with what is missing and how to install it when it cannot.
    static std::unique_ptr<RenderDocCapture> load();
    ~RenderDocCapture();

    void start(VkInstance_T* instance);
    // Ends the capture and moves the file RenderDoc wrote to `file` (atomically: a rename in
    // its folder). Throws Error when RenderDoc captured nothing.
    void end(VkInstance_T* instance, const std::filesystem::path& file);

  private:
    RenderDocCapture() = default;
    void* library_ = nullptr;
    const void* api_ = nullptr; // RENDERDOC_API_1_1_2
    std::filesystem::path scratch_;
};

} // namespace meridian::gfx
