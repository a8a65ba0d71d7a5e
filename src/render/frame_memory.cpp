// The frame's size-dependent memory from its settings (frame_memory.h): the images each pass's
// resize() creates, the fog's volumes and the shadow maps, texel bytes from their formats.
#include "render/frame_memory.h"

#include "core/error.h"
#include "shaders/shared/shadow.h"
#include "shaders/shared/ssr.h"

#include <fmt/format.h>

namespace meridian::render {

namespace {

double texel(VkFormat format) {
    return double(gfx::formatInfo(format).texelBytes());
}

double pixels(uint32_t w, uint32_t h) {
    return double(w) * double(h);
}

std::string mib(double bytes) {
    if (bytes < 1024.0 * 1024.0 * 1024.0)
        return fmt::format("{:.1f} MiB", bytes / (1024.0 * 1024.0));
    return fmt::format("{:.2f} GiB", bytes / (1024.0 * 1024.0 * 1024.0));
}

} // namespace

FrameMemoryEstimate estimateFrameMemory(const FrameSettings& s, VkExtent2D e) {
    FrameMemoryEstimate m;
    const double full = pixels(e.width, e.height);
    // G-buffer (albedo, normal, position, depth); lighting's direct, sky and indirect layers;
    // compose's fog texel, SSAO-lit and combined images; the tone-mapped final; the rain layer.
    double perPixel = texel(kAlbedoFormat) + texel(kNormalFormat) + texel(kPositionFormat) +
                      texel(kDepthFormat) + 6.0 * texel(kLayerFormat) +
                      texel(VK_FORMAT_R8G8B8A8_SRGB) + texel(kRainLayerFormat);
    // SSAO: the full-resolution result and four work images (raw, two histories, blur) at the
    // work resolution (ssao_pass.cpp resize). SSR: the full-resolution result, three images at
    // half resolution and the half-resolution pixel list (ssr_pass.cpp resize).
    const uint32_t scale = s.ssao.halfResolution ? 2 : 1;
    const double work = pixels((e.width + scale - 1) / scale, (e.height + scale - 1) / scale);
    const double half = pixels((e.width + 1) / 2, (e.height + 1) / 2);
    perPixel += texel(kSsaoFormat) + texel(kSsrFormat);
    const uint32_t tile = uint32_t(shared::kSsrTileSize);
    const double tiles = pixels((e.width + tile - 1) / tile, (e.height + tile - 1) / tile);
    m.targets = full * perPixel + work * 4.0 * texel(kSsaoFormat) +
                half * (3.0 * texel(kSsrFormat) + 4.0) + 4.0 * tiles + 32.0;
    // readFinal(): a read-back buffer and the CPU image, both RGBA8.
    m.readback = 2.0 * full * texel(VK_FORMAT_R8G8B8A8_SRGB);
    const double froxels = double(s.fog.width) * double(s.fog.height) * double(s.fog.slices);
    m.froxels = froxels * (texel(kFogDensityFormat) + 3.0 * texel(kFogVolumeFormat));
    m.shadows = pixels(s.cascades.mapSize, s.cascades.mapSize) * double(shared::kCascadeCount) *
                texel(VK_FORMAT_D32_SFLOAT);
    return m;
}

void checkFrameMemory(const FrameSettings& s, VkExtent2D e, double limitBytes,
                      const std::string& what) {
    const FrameMemoryEstimate m = estimateFrameMemory(s, e);
    if (m.total() <= limitBytes) return;
    fail(
        "{}: refused: the frame's estimated memory {} is over the memory limit {} (--memory-limit; "
        "the default is half the physical memory): {}x{} pixels {} (--resolution), {}x{}x{} "
        "froxels {} (--fog-froxels), shadow maps {} (--shadow-map-size {})",
        what, mib(m.total()), mib(limitBytes), e.width, e.height, mib(m.targets + m.readback),
        s.fog.width, s.fog.height, s.fog.slices, mib(m.froxels), mib(m.shadows),
        s.cascades.mapSize);
}

} // namespace meridian::render
