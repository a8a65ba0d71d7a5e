// `meridian view` (docs/viewer.md): the windowed viewer under Xvfb, and its background rebake
// worker without a window.
#include "bake/baker.h"
#include "core/colour.h"
#include "core/false_colour.h"
#include "core/file.h"
#include "core/image.h"
#include "render/camera.h"
#include "scene/scene.h"
#include "support/cli.h"
#include "tools/rebake.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <map>

namespace meridian::test {

using scene::hashWorld;
using scene::loadScene;
using scene::SceneSpec;

namespace {

namespace fs = std::filesystem;

// xvfb-run gives the viewer an X11 display on a machine without one. Its absence is a broken
// test machine (scripts/install-deps.sh installs xvfb), so it fails the test rather than skip.
std::string xvfb() {
    if (std::system("command -v xvfb-run >/dev/null 2>&1") != 0) {
        ADD_FAILURE() << "xvfb-run is not installed (Debian: xvfb xauth; scripts/install-deps.sh)";
        return "";
    }
    return "xvfb-run -a ";
}

CommandResult runView(const std::string& args) {
    const std::string prefix = xvfb();
    if (prefix.empty()) return {};
    CommandResult r;
    std::string cmd = prefix + meridianBin() + " view " + args + " 2>&1";
    FILE* pipe = popen(cmd.c_str(), "r");
    if (!pipe) return r;
    char buf[4096];
    size_t n = 0;
    while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) r.output.append(buf, n);
    int status = pclose(pipe);
    r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return r;
}

// A small town (80 m, 4 m spacing: 4 sectors), baked once for the suite.
class ViewCli : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        dir_ = new fs::path(testOutDir("view_cli"));
        CommandResult r = runMeridian(fmt::format(
            "bake --scene town --size 80 --seed 3 --spacing 4 --threads 2 --quiet --out {}",
            bakeFile().string()));
        bakeExit_ = r.exitCode;
        bakeOutput_ = new std::string(r.output);
    }
    static void TearDownTestSuite() {
        delete dir_;
        delete bakeOutput_;
    }
    static fs::path bakeFile() { return *dir_ / "town.mbake"; }
    static fs::path* dir_;
    static std::string* bakeOutput_;
    static int bakeExit_;
};
fs::path* ViewCli::dir_ = nullptr;
std::string* ViewCli::bakeOutput_ = nullptr;
int ViewCli::bakeExit_ = -1;

constexpr const char* kCamera = "-18,-30,14:2,4,3";

TEST_F(ViewCli, ScreenshotEqualsOfflineRender) {
    ASSERT_EQ(bakeExit_, 0) << *bakeOutput_;
    const fs::path shot = testOutDir("view_cli") / "view.png";
    const fs::path offline = shot.parent_path() / "render.png";
    const std::string common = fmt::format("--bake {} --time 16.5 --weather overcast --camera {} "
                                           "--resolution 192x108 --validation",
                                           bakeFile().string(), kCamera);
    CommandResult v = runView(common + " --frames 60 --no-ui --screenshot " + shot.string());
    ASSERT_EQ(v.exitCode, 0) << v.output;
    EXPECT_NE(v.output.find("60 frames"), std::string::npos) << v.output;
    // `render --frames 60` renders the view 60 times as the viewer does, so the temporal
    // history of SSAO, SSR and fog is the same in both.
    CommandResult r = runMeridian("render " + common + " --frames 60 --out " + offline.string());
    ASSERT_EQ(r.exitCode, 0) << r.output;

    const Image8 a = readPng(shot), b = readPng(offline);
    ASSERT_EQ(a.width, 192u);
    ASSERT_EQ(a.height, 108u);
    ASSERT_EQ(b.width, a.width);
    ASSERT_EQ(b.height, a.height);
    // The viewer presents the renderer's own final image (a same-size blit between 8-bit sRGB
    // images): the pixels agree up to what is not deterministic from frame to frame.
    double sum = 0.0;
    int worst = 0;
    size_t far = 0;
    for (size_t i = 0; i < a.rgba.size(); ++i) {
        if (i % 4 == 3) continue;
        const int d = std::abs(int(a.rgba[i]) - int(b.rgba[i]));
        sum += d;
        worst = std::max(worst, d);
        if (d > 3) ++far;
    }
    const double mean = sum / double(a.rgba.size() / 4 * 3);
    // On lavapipe they are bit-identical; the tolerance is for a driver whose blit rounds
    // through float differently.
    EXPECT_LT(mean, 0.5) << "worst " << worst;
    EXPECT_LE(worst, 3);
    EXPECT_EQ(far, 0u);
    // And it is a picture, not a cleared screen: the two images have structure.
    int lo = 255, hi = 0;
    for (size_t i = 0; i < a.rgba.size(); i += 4) {
        lo = std::min(lo, int(a.rgba[i + 1]));
        hi = std::max(hi, int(a.rgba[i + 1]));
    }
    EXPECT_GT(hi - lo, 60);
}

// The panel on, a simulated device loss, a resize and background rebaking: no crash, no
// validation message, and the last image has the new size.
TEST_F(ViewCli, SurvivesDeviceLossResizeAndRebake) {
    ASSERT_EQ(bakeExit_, 0) << *bakeOutput_;
    const fs::path shot = testOutDir("view_cli") / "ui.png";
    CommandResult v = runView(fmt::format(
        "--bake {} --time 10 --camera {} --resolution 160x120 --frames 10 --validation --rebake "
        "--simulate-device-loss 3 --resize-at 5:200x150 --screenshot {}",
        bakeFile().string(), kCamera, shot.string()));
    ASSERT_EQ(v.exitCode, 0) << v.output;
    EXPECT_NE(v.output.find("recreating the device"), std::string::npos) << v.output;
    EXPECT_NE(v.output.find("1 device loss"), std::string::npos) << v.output;
    const Image8 img = readPng(shot);
    EXPECT_EQ(img.width, 200u);
    EXPECT_EQ(img.height, 150u);
}

TEST_F(ViewCli, FroxelSliceOverlayShowsTheFogVolume) {
    // The debug view reads one slice of the fog volume back and draws it over the frame: in fog,
    // the far slice's transmittance (grey, opaque overlay) replaces the town's colours.
    ASSERT_EQ(bakeExit_, 0) << *bakeOutput_;
    const fs::path plain = testOutDir("view_cli") / "no_slice.png";
    const fs::path sliced = testOutDir("view_cli") / "froxel_slice.png";
    const std::string common = fmt::format("--bake {} --time 10 --weather fog --camera {} "
                                           "--resolution 160x120 --frames 3 --validation",
                                           bakeFile().string(), kCamera);
    CommandResult a = runView(common + " --screenshot " + plain.string());
    ASSERT_EQ(a.exitCode, 0) << a.output;
    CommandResult b = runView(common + " --froxel-slice 60 --screenshot " + sliced.string());
    ASSERT_EQ(b.exitCode, 0) << b.output;
    const Image8 p = readPng(plain), s = readPng(sliced);
    ASSERT_EQ(p.rgba.size(), s.rgba.size());
    int changed = 0, grey = 0;
    for (size_t i = 0; i < s.rgba.size(); i += 4) {
        changed += std::abs(int(p.rgba[i]) - int(s.rgba[i])) > 8 ? 1 : 0;
        const int r = s.rgba[i], g = s.rgba[i + 1], bl = s.rgba[i + 2];
        grey += std::abs(r - g) <= 12 && std::abs(g - bl) <= 12 ? 1 : 0;
    }
    const int pixels = int(s.rgba.size() / 4);
    EXPECT_GT(changed, pixels / 4) << "the overlay must cover the frame";
    EXPECT_GT(grey, pixels / 2) << "transmittance is drawn in grey";
}

// Pixels of `img` right of the panel (x >= x0) within 12 (of 255, per channel) of a viridis
// colour (core/false_colour.h), the overlay's palette.
int viridisPixels(const Image8& img, uint32_t x0) {
    std::vector<vec3> palette;
    for (int i = 0; i <= 128; ++i) palette.push_back(viridis(i / 128.0) * 255.0f);
    int count = 0;
    for (uint32_t y = 0; y < img.height; ++y)
        for (uint32_t x = x0; x < img.width; ++x) {
            const uint8_t* p = &img.rgba[(size_t(y) * img.width + x) * 4];
            for (const vec3& c : palette)
                if (std::abs(p[0] - c.x) <= 12 && std::abs(p[1] - c.y) <= 12 &&
                    std::abs(p[2] - c.z) <= 12) {
                    ++count;
                    break;
                }
        }
    return count;
}

TEST_F(ViewCli, IrradianceOverlayDrawsTheProbesInFalseColourAndF12SaysCaptureIsOff) {
    // The overlay colours each probe by its de-normalized irradiance on viridis: beside the panel
    // (360 px wide) the frame gains many viridis pixels. The F12 hook without --renderdoc names
    // what turns capture on; the viewer goes on.
    ASSERT_EQ(bakeExit_, 0) << *bakeOutput_;
    const fs::path plain = testOutDir("view_cli") / "no_overlay.png";
    const fs::path over = testOutDir("view_cli") / "irradiance_overlay.png";
    const std::string common = fmt::format("--bake {} --time 10 --camera {} --resolution 640x400 "
                                           "--frames 2 --validation",
                                           bakeFile().string(), kCamera);
    CommandResult a = runView(common + " --screenshot " + plain.string());
    ASSERT_EQ(a.exitCode, 0) << a.output;
    CommandResult b = runView(common +
                              " --irradiance-overlay 0 --renderdoc-capture-at 1 "
                              "--screenshot " +
                              over.string());
    ASSERT_EQ(b.exitCode, 0) << b.output;
    EXPECT_NE(b.output.find("RenderDoc capture is off: start the viewer with --renderdoc DIR"),
              std::string::npos)
        << b.output;
    const Image8 p = readPng(plain), o = readPng(over);
    const int before = viridisPixels(p, 380), after = viridisPixels(o, 380);
    EXPECT_GT(after, before + 300) << "plain " << before << ", overlay " << after;
}

TEST_F(ViewCli, RenderDocWithoutTheLibraryIsAClearError) {
    ASSERT_EQ(bakeExit_, 0) << *bakeOutput_;
    setenv("MERIDIAN_RENDERDOC_LIBRARY", "/nonexistent/librenderdoc.so", 1);
    CommandResult r =
        runView(fmt::format("--bake {} --resolution 160x120 --frames 1 --renderdoc {}",
                            bakeFile().string(), (testOutDir("view_cli") / "captures").string()));
    unsetenv("MERIDIAN_RENDERDOC_LIBRARY");
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_NE(r.output.find("cannot load /nonexistent/librenderdoc.so"), std::string::npos)
        << r.output;
}

// The pixel (right of the panel) of a baked probe that no nearer probe overlaps: the probe the
// viewer picks with the cursor there. The projection is the camera's own (render/camera.h), as
// the frame and the overlay use it.
std::optional<std::pair<vec2, ivec2>> probePixel(const probes::Bake& b, const std::string& camera,
                                                 vec2 size) {
    const render::Camera cam = render::parseCamera(camera);
    const mat4 viewProj = cam.projection(size.x / size.y) * cam.view();
    struct Seen {
        vec2 pixel;
        float w;
        ivec2 column;
    };
    std::vector<Seen> seen;
    const uint32_t n = b.settings.sectorProbes;
    for (const probes::Sector& s : b.sectors)
        for (uint32_t v = 0; v < n; ++v)
            for (uint32_t u = 0; u < n; ++u) {
                const probes::ProbeInfo& p = s.probes[v * n + u];
                if (p.state != probes::ProbeState::Baked) continue;
                const ivec2 column = s.index * int(n) + ivec2(int(u), int(v));
                const vec4 c = viewProj * vec4(probes::columnPosition(b, column, p.z), 1.0f);
                if (c.w < 0.05f) continue;
                seen.push_back({(vec2(c) / c.w * 0.5f + 0.5f) * size, c.w, column});
            }
    std::sort(seen.begin(), seen.end(), [](const Seen& a, const Seen& c) { return a.w < c.w; });
    for (size_t i = 0; i < seen.size(); ++i) {
        const vec2 q = seen[i].pixel;
        if (q.x < 420 || q.x > size.x - 30 || q.y < 40 || q.y > size.y - 40) continue;
        bool covered = false; // a nearer probe's disc (at most 12 + 4 px) reaches this pixel
        for (size_t k = 0; k < i && !covered; ++k) covered = glm::length(seen[k].pixel - q) < 24;
        if (!covered) return std::make_pair(q, seen[i].column);
    }
    return std::nullopt;
}

// The probe under the cursor over the day: the cursor hook puts the mouse on a probe; the
// viewer's plot (written with --probe-plot, the very series ImGui::PlotLines draws) holds, per
// basis direction and baked hour, the luminance `meridian probe --all --weather` gives for that
// probe, de-normalized by app::dayLight rather than the renderer's lightingFor.
TEST_F(ViewCli, ProbePlotUnderTheCursorEqualsMeridianProbe) {
    ASSERT_EQ(bakeExit_, 0) << *bakeOutput_;
    const probes::Bake b = probes::readBake(bakeFile());
    const auto target = probePixel(b, kCamera, vec2(640, 400));
    ASSERT_TRUE(target.has_value()) << "no probe right of the panel";
    const fs::path plotFile = testOutDir("view_cli") / "probe_plot.json";
    fs::remove(plotFile);
    CommandResult v = runView(fmt::format(
        "--bake {} --time 10 --weather overcast --camera {} --resolution 640x400 --frames 2 "
        "--validation --cursor {:.1f},{:.1f} --probe-plot {}",
        bakeFile().string(), kCamera, target->first.x, target->first.y, plotFile.string()));
    ASSERT_EQ(v.exitCode, 0) << v.output;
    const nlohmann::json plot = nlohmann::json::parse(readTextFile(plotFile));
    EXPECT_EQ(plot["column"][0].get<int>(), target->second.x) << plot.dump();
    EXPECT_EQ(plot["column"][1].get<int>(), target->second.y) << plot.dump();
    EXPECT_EQ(plot["weather"], "overcast");
    ASSERT_EQ(plot["hours"].size(), b.timeCount());

    CommandResult p = runMeridian(fmt::format("probe --bake {} --all --format json --weather "
                                              "overcast",
                                              bakeFile().string()),
                                  false);
    ASSERT_EQ(p.exitCode, 0) << p.output;
    const nlohmann::json all = nlohmann::json::parse(p.output);
    const nlohmann::json* record = nullptr;
    for (const nlohmann::json& r : all["probes"])
        if (r["column"] == plot["column"]) record = &r;
    ASSERT_NE(record, nullptr) << "probe column " << plot["column"].dump() << " not in --all";
    float lo = 1e30f, hi = 0.0f;
    for (uint32_t t = 0; t < b.timeCount(); ++t) {
        const std::string hour = fmt::format("{:g}", b.settings.times[t]);
        EXPECT_FLOAT_EQ(plot["hours"][t].get<float>(), b.settings.times[t]);
        for (size_t i = 0; i < 4; ++i) {
            const nlohmann::json& e = (*record)["irradiance_weather"][hour][i];
            const float expected =
                luminance(vec3(e[0].get<float>(), e[1].get<float>(), e[2].get<float>()));
            const float plotted = plot["luminance"][i][t].get<float>();
            EXPECT_NEAR(plotted, expected, 1e-4f * std::max(1.0f, expected))
                << "basis " << i << " at " << hour << " h";
            lo = std::min(lo, plotted);
            hi = std::max(hi, plotted);
        }
    }
    // A plot of something: the values change over the day (night and noon differ).
    EXPECT_GT(hi, 0.0f);
    EXPECT_GT(hi, 2.0f * lo);
}

// The report button (pressed twice by the hook) writes the page in the background: the viewer
// keeps presenting frames meanwhile, refuses a second report while one runs, and the page is the
// whole of `meridian report`'s (every section, every picture embedded, nothing left beside it).
// A version-1 weather keeps the report to seconds: its sky needs no sky pass per quarter hour
// (docs/report.md), which takes most of a minute on lavapipe.
TEST_F(ViewCli, ReportButtonWritesThePageInTheBackground) {
    ASSERT_EQ(bakeExit_, 0) << *bakeOutput_;
    const fs::path page = fs::path(bakeFile()).replace_extension(".report.html");
    fs::remove(page);
    CommandResult v = runView(fmt::format(
        "--bake {} --time 10 --weather {} --camera {} --resolution 320x200 --frames 12 "
        "--validation --write-report-at 1 --write-report-at 3 "
        "--report-args \"--resolution 64x36 --mc-probes 2 --mc-samples 32\"",
        bakeFile().string(), (testDataDir() / "weather" / "clear_v1.json").string(), kCamera));
    ASSERT_EQ(v.exitCode, 0) << v.output;
    EXPECT_NE(v.output.find("in the background"), std::string::npos) << v.output;
    EXPECT_NE(v.output.find("a report is already being written"), std::string::npos) << v.output;
    EXPECT_NE(v.output.find("step 4 of 5"), std::string::npos) << v.output; // the child's log
    const size_t wrote = v.output.find("view: wrote " + page.string());
    ASSERT_NE(wrote, std::string::npos) << v.output;
    int meanwhile = -1;
    const size_t paren = v.output.find(" (", wrote);
    ASSERT_NE(paren, std::string::npos);
    std::sscanf(v.output.c_str() + paren, " (%d frames presented meanwhile)", &meanwhile);
    EXPECT_GE(meanwhile, 2) << "the viewer froze while the report was written";

    ASSERT_TRUE(fs::exists(page));
    const std::string html = readTextFile(page);
    EXPECT_EQ(html.rfind("</html>"), html.find_last_not_of(" \n") - 6) << "the page is cut short";
    for (const char* section :
         {"The light over the day", "Baked irradiance, top down", "What the probes add",
          "How right is the light", "Bake stages and memory"})
        EXPECT_NE(html.find(section), std::string::npos) << section;
    size_t images = 0;
    for (size_t at = html.find("<img"); at != std::string::npos; at = html.find("<img", at + 1))
        images += html.compare(html.find("src=\"", at) + 5, 22, "data:image/png;base64,") == 0;
    EXPECT_EQ(images, 4 * size_t(probes::readBake(bakeFile()).timeCount()) +
                          2); // the maps, the 2 GI differences
    for (const auto& e : fs::directory_iterator(page.parent_path()))
        EXPECT_EQ(e.path().filename().string().find(".town.report.html."), std::string::npos)
            << "scratch left: " << e.path();
}

// F12 (the hook presses it before frame 1) with --renderdoc: a real capture of that frame, its
// offscreen passes, overlays and panel, through RenderDoc's in-application API (the library is a
// declared test dependency, scripts/install-deps.sh).
TEST_F(ViewCli, F12CapturesAFrameThroughRenderDoc) {
    ASSERT_EQ(bakeExit_, 0) << *bakeOutput_;
    const fs::path dir = testOutDir("view_cli") / "captures";
    fs::remove_all(dir);
    CommandResult r = runView(
        fmt::format("--bake {} --time 10 --camera {} --resolution 160x120 --frames 3 --renderdoc "
                    "{} --renderdoc-capture-at 1",
                    bakeFile().string(), kCamera, dir.string()));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const fs::path rdc = dir / "view-0001.rdc";
    EXPECT_NE(r.output.find("captured " + rdc.string()), std::string::npos) << r.output;
    ASSERT_TRUE(fs::exists(rdc)) << r.output;
    EXPECT_GT(fs::file_size(rdc), 100u * 1024u);
    const std::vector<uint8_t> bytes = readFile(rdc);
    EXPECT_EQ(std::string(bytes.begin(), bytes.begin() + 4), "RDOC");
    EXPECT_FALSE(fs::exists(dir / "view-0002.rdc")) << "one frame, one capture";
}

TEST_F(ViewCli, BadInputsAreErrors) {
    ASSERT_EQ(bakeExit_, 0) << *bakeOutput_;
    CommandResult r = runMeridian("view --bake /nonexistent.mbake --frames 1");
    EXPECT_NE(r.exitCode, 0);
    EXPECT_NE(r.output.find("/nonexistent.mbake"), std::string::npos) << r.output;
    r = runMeridian(fmt::format("view --bake {} --screenshot x.png", bakeFile().string()));
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_NE(r.output.find("--frames"), std::string::npos) << r.output;
    // The light tools' hooks: checked before any window opens.
    r = runMeridian(fmt::format("view --bake {} --probe-plot p.json", bakeFile().string()));
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_NE(r.output.find("--frames"), std::string::npos) << r.output;
    for (const char* cursor : {"5", "nan,5", "3,-1", "1,2,3"}) {
        r = runMeridian(
            fmt::format("view --bake {} --frames 1 --cursor {}", bakeFile().string(), cursor));
        EXPECT_EQ(r.exitCode, 2) << cursor << ": " << r.output;
        EXPECT_NE(r.output.find("--cursor"), std::string::npos) << r.output;
    }
}

// ---- The rebake worker, without a window ----

// A box of `half` extents standing on z = base, as its own mesh (the world "edit").
void addBox(World& w, vec3 centre, vec3 half, float base) {
    Mesh m;
    m.material = 0;
    const vec3 lo(centre.x - half.x, centre.y - half.y, base),
        hi(centre.x + half.x, centre.y + half.y, base + 2 * half.z);
    auto quad = [&](vec3 a, vec3 b, vec3 c, vec3 d) {
        const uint32_t i = uint32_t(m.positions.size());
        const vec3 n = glm::normalize(glm::cross(b - a, c - a));
        for (vec3 p : {a, b, c, d}) {
            m.positions.push_back(p);
            m.normals.push_back(n);
        }
        for (vec2 uv : {vec2(0, 0), vec2(1, 0), vec2(1, 1), vec2(0, 1)}) m.uvs.push_back(uv);
        for (uint32_t k : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(i + k);
    };
    quad({lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}); // top
    quad({lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, lo.y, hi.z}, {lo.x, lo.y, hi.z}); // -y
    quad({hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z}, {lo.x, hi.y, hi.z}, {hi.x, hi.y, hi.z}); // +y
    quad({hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {hi.x, hi.y, hi.z}, {hi.x, lo.y, hi.z}); // +x
    quad({lo.x, hi.y, lo.z}, {lo.x, lo.y, lo.z}, {lo.x, lo.y, hi.z}, {lo.x, hi.y, hi.z}); // -x
    w.meshes.push_back(m);
    Instance inst;
    inst.mesh = uint32_t(w.meshes.size() - 1);
    w.instances.push_back(inst);
}

bool sameSector(const probes::Sector& a, const probes::Sector& b) {
    if (a.index != b.index || a.texture != b.texture || a.probes.size() != b.probes.size())
        return false;
    for (size_t i = 0; i < a.probes.size(); ++i)
        if (a.probes[i].z != b.probes[i].z || a.probes[i].state != b.probes[i].state ||
            a.probes[i].linkDx != b.probes[i].linkDx || a.probes[i].linkDy != b.probes[i].linkDy)
            return false;
    return true;
}

probes::Bake offlineBake(std::shared_ptr<const World> world, const probes::BakeSettings& settings) {
    auto inputs = tools::makeBakeInputs(world, world->location);
    bake::BakeRunOptions run;
    run.quiet = true;
    run.threads = 2;
    return bake::bakeWorld(inputs->scene(), settings, run).bake;
}

// Records what the streamer uploads.
struct RecordingSink final : runtime::SectorSink {
    std::vector<std::pair<int, probes::Sector>> uploads;
    int clears = 0;
    void uploadSector(int slot, const probes::Sector& s) override { uploads.push_back({slot, s}); }
    void clearSlot(int) override { ++clears; }
};

// The world changed in one sector (a box was put there): the background rebake of that sector
// gives exactly the sector an offline bake of the changed world has, every other sector keeps
// its old bytes, and the streamer re-uploads that one sector only.
TEST(RebakeWorker, RebakesOneSectorLikeAnOfflineBake) {
    auto before = std::make_shared<const World>(loadScene(SceneSpec{"town", 80.0f, 3}));
    probes::BakeSettings settings;
    settings.spacing = 4.0f;
    const probes::Bake original = offlineBake(before, settings);
    ASSERT_GE(original.sectors.size(), 2u);

    // The edit: a 3 m box in the street beside the sector's middle probe (the centroid of the
    // probes may fall inside a block, where no probe would see it).
    const probes::Sector& target = original.sectors[0];
    std::vector<vec3> probes;
    for (uint32_t v = 0; v < settings.sectorProbes; ++v)
        for (uint32_t u = 0; u < settings.sectorProbes; ++u) {
            const probes::ProbeInfo& p = target.probes[v * settings.sectorProbes + u];
            if (p.state != probes::ProbeState::Baked) continue;
            probes.push_back(probes::columnPosition(
                original, target.index * int(settings.sectorProbes) + ivec2(int(u), int(v)), p.z));
        }
    ASSERT_GT(probes.size(), 0u);
    const vec3 centroid = probes[probes.size() / 2] + vec3(2.0f, 0.0f, 0.0f);
    const size_t count = probes.size();
    World changed = *before;
    addBox(changed, centroid, vec3(1.5f, 1.5f, 1.5f), centroid.z - settings.probeHeight - 0.5f);
    changed.identity.contentHash = hashWorld(changed);
    auto after = std::make_shared<const World>(changed);
    const probes::Bake reference = offlineBake(after, settings);
    const int refAt = reference.findSector(target.index);
    ASSERT_GE(refAt, 0);
    ASSERT_FALSE(sameSector(reference.sectors[size_t(refAt)], target))
        << "the edit must change the sector for this test to mean anything; box at " << centroid.x
        << "," << centroid.y << "," << centroid.z << " from " << count << " probes; triangles "
        << before->triangleCount() << " -> " << after->triangleCount() << "; sectors "
        << original.sectors.size() << " -> " << reference.sectors.size();

    auto shared = std::make_shared<const probes::Bake>(original);
    tools::EditableSectorSource source(shared);
    RecordingSink sink;
    runtime::SectorStreamer streamer(source, sink);
    streamer.update(vec3(vec2(tools::sectorRegion(original, target.index).min) + 1.0f, 0.0f));
    sink.uploads.clear();
    sink.clears = 0;

    tools::RebakeWorker worker(after, original.location, 2);
    worker.request(source.bake(), target.index);
    std::optional<tools::RebakeResult> r = worker.wait();
    ASSERT_TRUE(r.has_value());
    ASSERT_EQ(r->error, "");
    EXPECT_TRUE(r->changed);
    EXPECT_EQ(r->sector, target.index);
    source.replaceSector(r->sector, r->data);
    EXPECT_EQ(source.edits(), 1u);
    EXPECT_TRUE(streamer.reloadSector(r->sector));

    const probes::Bake& now = *source.bake();
    ASSERT_EQ(now.sectors.size(), original.sectors.size());
    for (size_t i = 0; i < now.sectors.size(); ++i) {
        const probes::Sector& s = now.sectors[i];
        if (s.index == target.index)
            EXPECT_TRUE(sameSector(s, reference.sectors[size_t(refAt)]))
                << "the rebaked sector differs from the offline bake of the changed world";
        else
            EXPECT_TRUE(sameSector(s, original.sectors[i]))
                << "sector (" << s.index.x << ", " << s.index.y << ") changed";
    }
    // The swap re-uploaded exactly that sector, with the new bytes, and cleared nothing.
    ASSERT_EQ(sink.uploads.size(), 1u);
    EXPECT_EQ(sink.uploads[0].first, runtime::slotOfSector(target.index));
    EXPECT_TRUE(sameSector(sink.uploads[0].second, reference.sectors[size_t(refAt)]));
    EXPECT_EQ(sink.clears, 0);
    // The bake handed to the worker was not modified (copy on write).
    EXPECT_TRUE(sameSector(shared->sectors[0], target));

    // Saving the edit (atomically, probes::writeBake) and reading it back gives the same bake.
    const fs::path file = testOutDir("rebake") / "edited.mbake";
    probes::writeBake(file, now);
    const probes::Bake back = probes::readBake(file);
    ASSERT_EQ(back.sectors.size(), now.sectors.size());
    for (size_t i = 0; i < back.sectors.size(); ++i)
        EXPECT_TRUE(sameSector(back.sectors[i], now.sectors[i]));
    for (const auto& e : fs::directory_iterator(file.parent_path()))
        EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
}

// Rebaking against the world the bake was made from changes nothing: no edit, no upload.
TEST(RebakeWorker, UnchangedWorldMeansNoSwap) {
    auto world = std::make_shared<const World>(loadScene(SceneSpec{"town", 80.0f, 3}));
    probes::BakeSettings settings;
    settings.spacing = 4.0f;
    auto original = std::make_shared<const probes::Bake>(offlineBake(world, settings));
    tools::EditableSectorSource source(original);
    tools::RebakeWorker worker(world, original->location, 1);
    worker.request(source.bake(), original->sectors.back().index);
    std::optional<tools::RebakeResult> r = worker.wait();
    ASSERT_TRUE(r.has_value());
    ASSERT_EQ(r->error, "");
    EXPECT_FALSE(r->changed);
    source.replaceSector(r->sector, r->data);
    EXPECT_EQ(source.edits(), 0u);
    EXPECT_EQ(source.bake(), original);      // the same object: nothing was copied
    EXPECT_FALSE(worker.wait().has_value()); // nothing queued any more
}

} // namespace
} // namespace meridian::test
