// `render --renderdoc-capture FILE.rdc` (issue 19): the library is loaded at run time
// (gfx/renderdoc.h); without it the command names it and how to install it, and renders nothing;
// the made-up library is $MERIDIAN_RENDERDOC_LIBRARY pointing nowhere. With the library (Debian's
// librenderdoc, installed by scripts/install-deps.sh: its absence fails the test) a real capture
// is taken; on lavapipe RenderDoc 1.24's layer reports Vulkan 1.2, and the renderer runs on 1.2 +
// VK_KHR_dynamic_rendering + VK_KHR_synchronization2 (docs/renderer.md, "Frame capture
// (RenderDoc)").
#include "core/file.h"
#include "core/image.h"
#include "support/cli.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

namespace meridian::test {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string renderArgs(const fs::path& dir, const std::string& png = "frame.png") {
    return "render --bake " + (testDataDir() / "example" / "example.mbake").string() +
           " --time 12 --resolution 64x36 --out " + (dir / png).string();
}

TEST(RenderDoc, WithoutTheLibraryItSaysSoAndRendersNothing) {
    const fs::path dir = testOutDir("renderdoc");
    // The child inherits the variable; this test's process is its own (CTest runs each case
    // alone), so no other test sees it.
    setenv("MERIDIAN_RENDERDOC_LIBRARY", "/nonexistent/librenderdoc.so", 1);
    const CommandResult r =
        runMeridian(renderArgs(dir) + " --renderdoc-capture " + (dir / "frame.rdc").string());
    unsetenv("MERIDIAN_RENDERDOC_LIBRARY");
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_THAT(r.output, HasSubstr("cannot load /nonexistent/librenderdoc.so"));
    EXPECT_THAT(r.output, HasSubstr("Debian: librenderdoc"));
    EXPECT_FALSE(fs::exists(dir / "frame.png"));
    EXPECT_FALSE(fs::exists(dir / "frame.rdc"));
}

// A real capture: RenderDoc's API reported one (RenderDocCapture::end fails the command
// otherwise), the .rdc is RenderDoc's file (its "RDOC" magic) and holds a frame's worth of data,
// and the frame rendered under the capture layer is the frame rendered without it.
TEST(RenderDoc, RenderTakesARealCapture) {
    const fs::path dir = testOutDir("renderdoc") / "real";
    fs::create_directories(dir);
    const fs::path rdc = dir / "frame.rdc";
    fs::remove(rdc);
    const CommandResult r = runMeridian(renderArgs(dir) + " --renderdoc-capture " + rdc.string());
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_THAT(r.output, HasSubstr("renderdoc: captured one frame -> " + rdc.string()));
    ASSERT_TRUE(fs::exists(rdc));
    EXPECT_GT(fs::file_size(rdc), 100u * 1024u) << "a frame's resources and commands";
    const std::vector<uint8_t> bytes = readFile(rdc);
    ASSERT_GE(bytes.size(), 4u);
    EXPECT_EQ(std::string(bytes.begin(), bytes.begin() + 4), "RDOC");
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().extension(), e.path() == rdc ? ".rdc" : ".png") << e.path();

    const Image8 captured = readPng(dir / "frame.png");
    const fs::path plain = dir / "plain.png";
    const CommandResult p = runMeridian(renderArgs(dir, plain.filename().string()));
    ASSERT_EQ(p.exitCode, 0) << p.output;
    const Image8 reference = readPng(plain);
    ASSERT_EQ(captured.rgba.size(), reference.rgba.size());
    int worst = 0;
    for (size_t i = 0; i < captured.rgba.size(); ++i)
        worst = std::max(worst, std::abs(int(captured.rgba[i]) - int(reference.rgba[i])));
    EXPECT_LE(worst, 2) << "the frame under the capture layer differs";
}

TEST(RenderDoc, ACaptureFileMustEndInRdc) {
    const fs::path dir = testOutDir("renderdoc");
    const CommandResult r =
        runMeridian(renderArgs(dir) + " --renderdoc-capture " + (dir / "frame.png").string());
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_THAT(r.output, HasSubstr("must end in .rdc"));
}

} // namespace
} // namespace meridian::test
