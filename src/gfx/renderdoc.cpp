#include "gfx/renderdoc.h"

#include "core/error.h"
#include "core/log.h"

#include <renderdoc_app.h>

#include <cstdlib>
#include <dlfcn.h>
#include <unistd.h>

namespace meridian::gfx {

namespace {

const RENDERDOC_API_1_1_2* api(const void* p) {
    return static_cast<const RENDERDOC_API_1_1_2*>(p);
}

} // namespace

std::unique_ptr<RenderDocCapture> RenderDocCapture::load() {
    const char* env = std::getenv("MERIDIAN_RENDERDOC_LIBRARY");
    const std::string name = env && *env ? env : "librenderdoc.so";
    // The layer that does the capturing is enabled by this variable (its manifest,
    // renderdoc_capture.json, "enable_environment"); the loader reads it when the instance is made.
    setenv("ENABLE_VULKAN_RENDERDOC_CAPTURE", "1", 1);
    void* lib = dlopen(name.c_str(), RTLD_NOW | RTLD_GLOBAL);
    if (!lib)
        fail("renderdoc: cannot load {} ({}): install RenderDoc's library (Debian: "
             "librenderdoc) to capture frames",
             name, dlerror());
    auto getApi = reinterpret_cast<pRENDERDOC_GetAPI>(dlsym(lib, "RENDERDOC_GetAPI"));
    void* p = nullptr;
    if (!getApi || getApi(eRENDERDOC_API_Version_1_1_2, &p) != 1 || !p) {
        dlclose(lib);
        fail("renderdoc: {} has no in-application API 1.1.2 (RENDERDOC_GetAPI)", name);
    }
    std::unique_ptr<RenderDocCapture> c(new RenderDocCapture());
    c->library_ = lib;
    c->api_ = p;
    // RenderDoc writes PATH_frameN.rdc; a private scratch template keeps other runs' captures
    // apart from ours.
    c->scratch_ =
        std::filesystem::temp_directory_path() / ("meridian-renderdoc-" + std::to_string(getpid()));
    api(p)->SetCaptureFilePathTemplate(c->scratch_.string().c_str());
    api(p)->SetCaptureOptionU32(eRENDERDOC_Option_APIValidation, 0);
    return c;
}

RenderDocCapture::~RenderDocCapture() {
    // The library stays loaded: the Vulkan layer inside it still wraps the live instance.
}

void RenderDocCapture::start(VkInstance_T* instance) {
    api(api_)->StartFrameCapture(RENDERDOC_DEVICEPOINTER_FROM_VKINSTANCE(instance), nullptr);
}

void RenderDocCapture::end(VkInstance_T* instance, const std::filesystem::path& file) {
    const RENDERDOC_API_1_1_2* a = api(api_);
    if (a->EndFrameCapture(RENDERDOC_DEVICEPOINTER_FROM_VKINSTANCE(instance), nullptr) != 1 ||
        a->GetNumCaptures() == 0)
        fail("renderdoc: the frame was not captured (is the RenderDoc Vulkan layer installed: "
             "renderdoc_capture.json under /usr/share/vulkan/implicit_layer.d?)");
    uint32_t length = 0;
    a->GetCapture(a->GetNumCaptures() - 1, nullptr, &length, nullptr);
    std::string written(length, '\0');
    a->GetCapture(a->GetNumCaptures() - 1, written.data(), &length, nullptr);
    written.resize(written.find('\0') == std::string::npos ? written.size() : written.find('\0'));
    const std::filesystem::path tmp = file.string() + ".tmp";
    std::error_code ec;
    std::filesystem::copy_file(written, tmp, std::filesystem::copy_options::overwrite_existing, ec);
    if (ec) fail("{}: cannot write the capture ({})", file.string(), ec.message());
    std::filesystem::rename(tmp, file, ec);
    if (ec) fail("{}: cannot write the capture ({})", file.string(), ec.message());
    std::filesystem::remove(written, ec);
    logInfo("renderdoc: captured one frame -> {}", file.string());
}

} // namespace meridian::gfx
