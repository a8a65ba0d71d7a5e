// `render --renderdoc-capture FILE.rdc` (issue 19): the library is loaded at run time
// (gfx/renderdoc.h); without it the command names it and how to install it, and renders nothing;
// the made-up library is $MERIDIAN_RENDERDOC_LIBRARY pointing nowhere. A successful capture is not
// tested here: on lavapipe, Debian's RenderDoc 1.24 layer offers Vulkan 1.2 and the renderer needs
// 1.3 (docs/renderer.md, "Frame capture (RenderDoc)").
#include "support/cli.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

namespace meridian::test {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string renderArgs(const fs::path& dir) {
    return "render --bake " + (testDataDir() / "example" / "example.mbake").string() +
           " --time 12 --resolution 64x36 --out " + (dir / "frame.png").string();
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

TEST(RenderDoc, ACaptureFileMustEndInRdc) {
    const fs::path dir = testOutDir("renderdoc");
    const CommandResult r =
        runMeridian(renderArgs(dir) + " --renderdoc-capture " + (dir / "frame.png").string());
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_THAT(r.output, HasSubstr("must end in .rdc"));
}

} // namespace
} // namespace meridian::test
