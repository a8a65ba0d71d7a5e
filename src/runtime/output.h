// Writing what a frame produced: the layer decomposition as PNG + EXR, the labelled contact
// sheet, and the --stats JSON. Shared by `meridian render` and anything else built on the
// Renderer (docs/renderer.md, "meridian render").
#pragma once

#include "runtime/renderer.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace meridian::runtime {

// A lighting layer as it is shown: exposed, tone mapped (shaders/shared/tonemap.h), sRGB.
Image8 toneMappedView(const ImageF& layer, float exposure);

// Writes DIR/{direct,sky_worldao,indirect,combined,combined_ssao,ssr,final}.{png,exr},
// DIR/ssao.{png,exr} (grey values, not tone mapped), DIR/albedo.{png,exr},
// DIR/normal.{png,exr}, DIR/distance.exr and DIR/sheet.png (all layers side by side, labelled).
// Lighting layers' PNGs use the frame's exposure and tone curve, so they compare with the final
// image; EXRs hold the linear values. Every file is written atomically.
void writeLayers(const std::filesystem::path& dir, const FrameLayers& layers, float exposure);

// The contact sheet alone: tiles of at most `tileWidth` pixels, 4 per row, labelled.
Image8 contactSheet(const FrameLayers& layers, float exposure, uint32_t tileWidth = 320);

// The --stats document: resolution, device, GPU ms per pass, sectors, CPU ms of the update.
nlohmann::json statsJson(const FrameStats& stats);

} // namespace meridian::runtime
