// `meridian demo` inside (docs/demo.md): its options, the plan of what it renders and the Demo
// run itself. cmd_demo.cpp renders; demo_report.cpp writes the HTML report and report.json.
// Internal to src/app.
#pragma once

#include "app/demo_bake.h"
#include "app/demo_cameras.h"
#include "app/demo_placement.h"
#include "app/demo_report.h"
#include "core/image.h"
#include "core/weather.h"
#include "gfx/context.h"
#include "runtime/renderer.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace meridian::app {

using Clock = std::chrono::steady_clock;
inline double secondsSince(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct DemoOptions {
    std::string out = "demo-out";
    std::string resolution; // "" = the plan's default
    bool quick = false;
    bool validation = false;
    std::vector<std::string> weathers;
};

struct Extent {
    uint32_t width = 0, height = 0;
};

// Everything the run renders. The full plan fits the 10-minute budget of `make demo` on a
// 2-core machine with lavapipe (docs/demo.md gives the measured times); --quick is the same
// pipeline on a small town at thumbnail size, for tests.
struct Plan {
    bool quick = false;
    scene::TownParams town;
    Extent view;  // the grid of views
    Extent hero;  // the decomposition and its final image
    Extent pair;  // GI on/off pairs
    Extent strip; // time-lapse frames
    std::vector<double> hours;
    std::vector<std::string> weathers;
    std::vector<double> stripHours;
    std::vector<std::pair<std::string, double>> giViews; // camera name, hour (clear weather)
    std::string heroCamera;
    double heroHour = 16.5;
    std::string stripCamera;
    // Frames rendered per picture, the last one written: SSAO accumulates its three kernel
    // rotations (docs/ssao.md), the fog's temporal filter settles and the rain falls.
    int framesPerPicture = 3;
    // The sky at the harbour (docs/demo.md "The sky at two places"): a northern city in winter
    // beside the town's own place, with a small bake of its own at the four hours shown.
    GeoLocation north{.latitudeDeg = 59.91,
                      .longitudeDeg = 10.75,
                      .year = 2026,
                      .month = 12,
                      .day = 21,
                      .timezoneHours = 1.0};
    std::string northName = "Oslo, 21 December";
    float northSpacing = 8.0f;        // m between probes (the main bake: 2)
    uint32_t northFaceResolution = 8; // capture cube face (the main bake: 16)
};

Plan makePlan(const DemoOptions& o);

inline std::string hourLabel(double hour) {
    const int minutes = int(std::lround(hour * 60.0)) % (24 * 60);
    return fmt::format("{:02}:{:02}", minutes / 60, minutes % 60);
}
inline std::string hourFile(double hour) {
    const int minutes = int(std::lround(hour * 60.0)) % (24 * 60);
    return fmt::format("{:02}{:02}", minutes / 60, minutes % 60);
}

inline std::string bytesText(uint64_t bytes) {
    if (bytes >= (uint64_t(1) << 20)) return fmt::format("{:.2f} MiB", double(bytes) / (1 << 20));
    if (bytes >= 1024) return fmt::format("{:.1f} KiB", double(bytes) / 1024);
    return fmt::format("{} B", bytes);
}

// Per-frame figures summed over the run.
struct FrameTotals {
    int frames = 0;
    double wallMs = 0.0; // renderFrame() wall time, read-backs included
    double gpuMs = 0.0;  // sum of the timestamped passes
    double runtimeMaxMs = 0.0;
    double runtimeSumMs = 0.0;
    uint64_t pixels = 0;
    std::vector<std::string> passOrder;
    std::map<std::string, double> passMs;

    void add(const runtime::FrameStats& s, double wall) {
        ++frames;
        wallMs += wall;
        gpuMs += s.gpuTotalMs;
        runtimeMaxMs = std::max(runtimeMaxMs, s.runtimeUpdateMs);
        runtimeSumMs += s.runtimeUpdateMs;
        pixels += uint64_t(s.width) * s.height;
        for (const render::PassTiming& t : s.gpuMs) {
            if (!passMs.count(t.name)) passOrder.push_back(t.name);
            passMs[t.name] += t.ms;
        }
    }
};

// The renderer's sectors from the bake or from its one-bounce bake (docs/demo.md, "One bounce
// against N"): both have the same grid, settings (but the bounce count), lights and maps, so one
// renderer draws either; after a switch the streamer must be reset to read the sectors again.
// One renderer instead of two: a second one would build every pipeline again.
class BounceSource final : public runtime::SectorSource {
  public:
    BounceSource(std::shared_ptr<const probes::Bake> bake,
                 std::shared_ptr<const probes::Bake> oneBounce)
        : bake_(std::move(bake)), one_(std::move(oneBounce)) {}
    bool hasOneBounce() const { return one_ != nullptr; }
    void useOneBounce(bool one) { used_ = one && one_ ? one_.get() : bake_.get(); }
    const probes::BakeSettings& settings() const override { return bake_->settings; }
    const probes::SectorGrid& grid() const override { return bake_->grid; }
    const WorldIdentity& world() const override { return bake_->world; }
    const GeoLocation& location() const override { return bake_->location; }
    const std::vector<probes::BakedLight>& lights() const override { return bake_->lights; }
    int find(ivec2 sector) const override { return used_->findSector(sector); }
    probes::Sector read(int entry) override { return used_->sectors[size_t(entry)]; }
    probes::WorldMaps maps() const override { return bake_->maps; }

  private:
    std::shared_ptr<const probes::Bake> bake_, one_;
    const probes::Bake* used_ = bake_.get();
};

class Demo {
  public:
    Demo(DemoOptions o) : opts_(std::move(o)), plan_(makePlan(opts_)), dir_(opts_.out) {}
    int run();

  private:
    void phase(const std::string& name, double seconds) { phases_.push_back({name, seconds, ""}); }
    void writeImage(const std::string& relative, const Image8& image) {
        writePng(dir_ / relative, image);
        ++imagesWritten_;
    }
    runtime::FrameOutput render(const render::Camera& camera, double hour,
                                const std::string& weather, Extent size, bool layers);
    const DemoCamera& camera(const std::string& name) const;
    const WeatherPreset& weather(const std::string& name);

    void renderViews();
    void renderHero();
    void renderGiPairs();
    // The one-bounce frame of a GI view (the one-bounce probes of the same bake) and the shares
    // of the ambient light each bounce term carries (docs/demo.md, "One bounce against N").
    struct GiPair;
    void renderBouncePair(GiPair& p, const render::Camera& camera, const runtime::FrameOutput& on,
                          const std::string& stem);
    void renderStrip();
    // Sunrise, noon, sunset and night at the harbour, here and in the northern city
    // (demo_sky.cpp); the northern city's bake is DIR/north.mbake.
    void renderSkies();
    void reportSkies(HtmlReport& r);
    // The HTML report and report.json (demo_report.cpp), section by section.
    void writeReport(const PlacementMap& map);
    void reportHead(HtmlReport& r);
    void reportHero(HtmlReport& r);
    void reportViews(HtmlReport& r);
    void reportGi(HtmlReport& r);
    void reportBounces(HtmlReport& r);
    // The sections shared with `meridian report` (bake_report.h): light over the day, the
    // irradiance maps, the Monte Carlo check. Returns the check's figures for report.json.
    nlohmann::json reportLight(HtmlReport& r);
    void reportPlacement(HtmlReport& r, const PlacementMap& map);
    void reportBake(HtmlReport& r);
    struct MemoryFigures {
        uint64_t texBytes = 0, atlasTex = 0, atlasInfo = 0, stored = 0;
    };
    MemoryFigures reportMemory(HtmlReport& r);
    double reportTimings(HtmlReport& r, Clock::time_point t0);
    void writeReportJson(const HtmlReport& r, const PlacementMap& map, const MemoryFigures& m,
                         double total, const nlohmann::json& accuracy);

    DemoOptions opts_;
    Plan plan_;
    std::filesystem::path dir_;
    Clock::time_point start_ = Clock::now();
    std::vector<Bar> phases_;
    int imagesWritten_ = 0;

    DemoWorld world_;
    DemoBake bake_;
    std::vector<DemoCamera> cameras_;
    std::map<std::string, WeatherPreset> presets_;
    gfx::ContextPtr ctx_;
    std::unique_ptr<runtime::Renderer> renderer_;
    BounceSource* source_ = nullptr; // renderer_'s source: the bake or its one-bounce bake
    FrameTotals totals_;
    std::string device_;

    // What the report shows, by section.
    std::map<std::string, std::map<std::string, std::vector<std::pair<double, std::string>>>>
        views_; // weather -> camera -> (hour, file)
    std::string heroFile_, sheetFile_, hdrFile_;
    std::vector<std::pair<std::string, std::string>> layerFiles_; // label, file
    struct GiPair {
        std::string camera;
        double hour;
        std::string off, on, indirect;
        double indirectShare = 0.0; // probe GI / combined light, luminance over the geometry
        double meanDiff = 0.0;      // mean |on - off| of the 8-bit images, all channels
        ImageF onHdr, offHdr;       // the combined HDR frames, for the difference image
        // The sky term (docs/renderer.md, "The sky in the probes"): the frame with the seed's
        // world AO x ambient cube instead of the probes' sky sets (empty when not rendered), and
        // the share of the ambient light (sky + indirect layers, luminance over the geometry)
        // that the sky and the probes' sun bounce carry, and the direct light's share of all.
        std::string skyOff;
        ImageF skyOffHdr;
        double skyShare = 0.0, bounceShare = 0.0, directShare = 0.0;
        // One bounce against N (docs/demo.md): the frame from the one-bounce probes of the same
        // bake (empty when not rendered), the ambient (sky + indirect layers) of both at 4x
        // exposure, and the shares of the N-bounce ambient (luminance over the geometry) that the
        // sun's first bounce, its bounces 2..N, the sky sets' direct and one-surface part and
        // their surfaces 2..N carry: they add up to 1.
        std::string oneBounce, ambientOne, ambientMulti;
        ImageF oneBounceHdr;
        double sunOneShare = 0.0, sunMoreShare = 0.0, skyOneShare = 0.0, skyMoreShare = 0.0;
    };
    std::vector<GiPair> giPairs_;
    std::string stripFile_;
    render::Camera heroCam_;
    struct SkyCell {
        std::string label, file;
        double hour = 0.0, sunElevationDeg = 0.0;
    };
    struct SkyRow {
        std::string place;
        std::vector<SkyCell> cells;
    };
    std::vector<SkyRow> skyRows_;
    DemoBake northBake_;
};

} // namespace meridian::app
