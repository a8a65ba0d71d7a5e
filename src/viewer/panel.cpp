// The viewer's ImGui panel: time, weather, camera, layers, probes and background rebaking
// (viewer_internal.h, docs/viewer.md).
#include "viewer/viewer_internal.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

namespace meridian::viewer::detail {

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
        irradianceUi();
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
            const probes::Bake& b = *source_->bake();
            const probes::Sector& sec = b.sectors[size_t(picked_->sector)];
            const probes::ProbeIrradiance e =
                probes::probeAtHour(b, sec, picked_->probe.x, picked_->probe.y, hour_);
            const probes::ProbeInfo& info =
                sec.probes[picked_->probe.y * b.settings.sectorProbes + picked_->probe.x];
            ImGui::Text("probe column (%d, %d), sector (%d, %d), %s", picked_->column.x,
                        picked_->column.y, picked_->sectorIndex.x, picked_->sectorIndex.y,
                        info.state == probes::ProbeState::Replaced ? "replaced" : "baked");
            for (int i = 0; i < 4; ++i) {
                const vec3 c = e.basis[size_t(i)];
                ImGui::ColorButton(fmt::format("##basis{}", i).c_str(), irradianceSwatch(c),
                                   ImGuiColorEditFlags_NoTooltip, ImVec2(14, 14));
                ImGui::SameLine();
                ImGui::Text("basis %d: %.3f %.3f %.3f", i, c.x, c.y, c.z);
            }
            probePlot();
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
            worker_ = std::make_unique<tools::RebakeWorker>(world_, source_->location(),
                                                            o_.rebakeThreads);
        ImGui::InputInt2("selected sector", &selected_.x);
        if (ImGui::Button("rebake selected sector")) {
            if (!worker_)
                worker_ = std::make_unique<tools::RebakeWorker>(world_, source_->location(),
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
    reportAndCaptureUi();
    ImGui::End();
}

} // namespace meridian::viewer::detail
