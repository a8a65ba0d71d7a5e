// The viewer's light tools (viewer_internal.h, docs/viewer.md): the false-colour irradiance
// overlay's scale and legend, the probe under the cursor over every baked hour, RenderDoc frame
// captures and the report button.
#include "viewer/viewer_internal.h"

#include "core/colour.h"
#include "core/file.h"

#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>

namespace meridian::viewer::detail {

vec3 probeLightAt(const runtime::Renderer& r, const GeoLocation& where, const WeatherPreset& preset,
                  double hour) {
    // The weather as renderOffscreen evaluates it, the light as renderFrame takes it.
    return r.lightingFor(hour, evaluate(preset, hour, where)).lightIrradiance;
}

LogScale irradianceScale(const runtime::Renderer& r, const probes::Bake& b,
                         const WeatherPreset& preset) {
    // The bake's place: the one the renderer's source streams (the same bake).
    const uint32_t n = b.settings.sectorProbes;
    float top = 0.0f;
    for (uint32_t t = 0; t < b.timeCount(); ++t) {
        const vec3 L = probeLightAt(r, b.location, preset, b.settings.times[t]);
        for (const probes::Sector& s : b.sectors)
            for (uint32_t v = 0; v < n; ++v)
                for (uint32_t u = 0; u < n; ++u) {
                    if (s.probes[v * n + u].state == probes::ProbeState::Empty) continue;
                    const probes::ProbeIrradiance e = probes::decodeProbe(s, n, u, v, t);
                    for (const vec3& basis : e.basis) top = std::max(top, luminance(basis * L));
                }
    }
    // Three decades, as the report's maps (app/bake_report.cpp reportIrradianceMaps).
    return LogScale{top > 0.0f ? double(top) : 1.0, 3.0};
}

ImU32 falseColour(double t, int alpha) {
    // The swapchain is sRGB (gfx/swapchain.cpp) and encodes what ImGui writes, so the map's sRGB
    // colour is handed over linear: the screen then shows viridis' own values.
    const vec3 c = srgbToLinear(viridis(t));
    return IM_COL32(int(std::lround(c.x * 255)), int(std::lround(c.y * 255)),
                    int(std::lround(c.z * 255)), alpha);
}

const LogScale& Viewer::overlayScale() {
    // Recomputed when the bake (a rebake swaps it) or the weather changes.
    const probes::Bake* b = source_->bake().get();
    if (b != scaleBake_ || preset_.name != scaleWeather_) {
        scale_ = irradianceScale(*gpu_.renderer, *b, preset_);
        scaleBake_ = b;
        scaleWeather_ = preset_.name;
    }
    return scale_;
}

void Viewer::irradianceLegend() {
    const LogScale& scale = overlayScale();
    ImGui::Text("irradiance under %s, basis %d (light units)", preset_.name.c_str(),
                irradianceBasis_);
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const ImVec2 at = ImGui::GetCursorScreenPos();
    const float w = std::max(120.0f, ImGui::GetContentRegionAvail().x - 10.0f), h = 12.0f;
    const int steps = 64;
    for (int i = 0; i < steps; ++i)
        dl->AddRectFilled(ImVec2(at.x + w * float(i) / steps, at.y),
                          ImVec2(at.x + w * float(i + 1) / steps + 1.0f, at.y + h),
                          falseColour((i + 0.5) / steps));
    ImGui::Dummy(ImVec2(w, h));
    // The ticks: one per decade, as the report's colour bar.
    for (int d = 0; d <= int(scale.decades); ++d) {
        if (d > 0) ImGui::SameLine(w * float(d) / float(scale.decades) - 12.0f);
        ImGui::Text("%.3g", scale.valueAt(d));
    }
}

ProbePlot probePlotData(const runtime::Renderer& r, const probes::Bake& b,
                        const probes::ProbeLocation& probe, const WeatherPreset& preset) {
    const probes::Sector& sec = b.sectors[size_t(probe.sector)];
    const uint32_t n = b.settings.sectorProbes;
    ProbePlot plot{probe, preset.name, {}, {}};
    for (uint32_t t = 0; t < b.timeCount(); ++t) {
        const float hour = b.settings.times[t];
        const vec3 L = probeLightAt(r, b.location, preset, hour);
        const probes::ProbeIrradiance e =
            probes::decodeProbe(sec, n, probe.probe.x, probe.probe.y, t);
        plot.hours.push_back(hour);
        for (size_t i = 0; i < 4; ++i) plot.luminance[i].push_back(luminance(e.basis[i] * L));
    }
    return plot;
}

void Viewer::probePlot() {
    plot_ = probePlotData(*gpu_.renderer, *source_->bake(), *picked_, preset_);
    float top = 0.0f;
    for (const std::vector<float>& l : plot_->luminance)
        top = std::max(top, *std::max_element(l.begin(), l.end()));
    ImGui::Text("baked hours %.1f .. %.1f under %s (luminance, light units):", plot_->hours.front(),
                plot_->hours.back(), preset_.name.c_str());
    for (size_t i = 0; i < 4; ++i) {
        const std::vector<float>& l = plot_->luminance[i];
        const std::string label = fmt::format("b{}", i);
        const std::string over = fmt::format("max {:.3g}", *std::max_element(l.begin(), l.end()));
        ImGui::PlotLines(label.c_str(), l.data(), int(l.size()), 0, over.c_str(), 0.0f,
                         std::max(top, 1e-6f), ImVec2(0, 36));
    }
}

void Viewer::writeProbePlot() {
    if (o_.probePlot.empty()) return;
    if (!plot_)
        fail("view: --probe-plot {}: no probe was under the cursor on the last frame",
             o_.probePlot);
    const ProbePlot& p = *plot_;
    std::string series;
    for (size_t i = 0; i < 4; ++i)
        series += fmt::format("{}[{}]", i ? ", " : "", fmt::join(p.luminance[i], ", "));
    const vec3 x = p.probe.position;
    writeFileAtomic(o_.probePlot,
                    fmt::format("{{\"column\": [{}, {}], \"sector\": [{}, {}], \"index\": [{}, "
                                "{}], \"position\": [{}, {}, {}], \"weather\": \"{}\", "
                                "\"hours\": [{}], \"luminance\": [{}]}}\n",
                                p.probe.column.x, p.probe.column.y, p.probe.sectorIndex.x,
                                p.probe.sectorIndex.y, p.probe.probe.x, p.probe.probe.y, x.x, x.y,
                                x.z, p.weather, fmt::join(p.hours, ", "), series));
    logInfo("view: wrote the plot of probe column ({}, {}) to {}", p.probe.column.x,
            p.probe.column.y, o_.probePlot);
}

bool Viewer::wantCapture(int frame) {
    const bool down = glfwGetKey(window_, GLFW_KEY_F12) == GLFW_PRESS;
    const bool pressed = down && !f12Down_;
    f12Down_ = down;
    if (frame == o_.renderdocCaptureAt) {
        o_.renderdocCaptureAt = -1;
        captureNext_ = true;
    } else if (pressed) {
        captureNext_ = true;
    }
    if (!captureNext_) return false;
    captureNext_ = false;
    if (!renderdoc_) {
        captureMessage_ = "RenderDoc capture is off: start the viewer with --renderdoc DIR "
                          "(needs RenderDoc's library, Debian: apt-get install renderdoc)";
        logWarn("view: {}", captureMessage_);
        return false;
    }
    return true;
}

void Viewer::startCapture() {
    renderdoc_->start(gpu_.ctx->instance);
    capturing_ = true;
}

void Viewer::finishCapture() {
    if (!capturing_) return;
    capturing_ = false;
    const std::filesystem::path file =
        std::filesystem::path(o_.renderdocDir) / fmt::format("view-{:04}.rdc", ++captures_);
    renderdoc_->end(gpu_.ctx->instance, file);
    captureMessage_ = fmt::format("captured {}", file.string());
    logInfo("view: {}", captureMessage_);
}

void Viewer::startLightTools() {
    if (o_.irradianceOverlay >= 0) {
        showIrradiance_ = true;
        irradianceBasis_ = std::min(o_.irradianceOverlay, 3);
    }
    // RenderDoc hooks Vulkan through its layer: loaded before the instance (gfx/renderdoc.h).
    if (!o_.renderdocDir.empty()) {
        std::filesystem::create_directories(o_.renderdocDir);
        renderdoc_ = gfx::RenderDocCapture::load();
    }
}

void Viewer::irradianceUi() {
    ImGui::Checkbox("irradiance (false colour)", &showIrradiance_);
    if (showIrradiance_) {
        const char* bases[] = {"b0: east, up", "b1: north-west, up", "b2: south-west, up",
                               "b3: down"};
        ImGui::Combo("basis", &irradianceBasis_, bases, 4);
        irradianceLegend();
    }
}

void Viewer::reportAndCaptureUi() {
    if (ImGui::CollapsingHeader("Report and capture", ImGuiTreeNodeFlags_DefaultOpen)) {
        ImGui::BeginDisabled(report_ != nullptr); // one report at a time
        if (ImGui::Button("write report")) writeReport();
        ImGui::EndDisabled();
        ImGui::SameLine();
        ImGui::TextWrapped("the page of `meridian report` for the bake file");
        if (report_) {
            const ReportJob::Progress p = report_->progress();
            ImGui::ProgressBar(
                p.fraction, ImVec2(-1, 0),
                fmt::format("{:.0f} %, {:.0f} s", 100 * p.fraction, p.seconds).c_str());
            ImGui::TextWrapped("%s", p.lastLine.c_str());
        }
        if (!reportMessage_.empty()) ImGui::TextWrapped("%s", reportMessage_.c_str());
        ImGui::TextWrapped("F12: RenderDoc capture of the next frame (%s)",
                           renderdoc_ ? "on" : "off: --renderdoc DIR");
        if (!captureMessage_.empty()) ImGui::TextWrapped("%s", captureMessage_.c_str());
    }
}

} // namespace meridian::viewer::detail
