// `meridian export-scene` as a user runs it: the output loads back with the same geometry, a wrong
// extension is a usage error (exit 2), a bad input one error line (exit 1), and neither leaves a
// file behind.
#include "core/error.h"
#include "scene/scene.h"
#include "support/cli.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

namespace meridian {

using scene::generateTown;
using scene::loadGltf;
using scene::TownParams;

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

void expectSameBounds(const Aabb& a, const Aabb& b, float tol) {
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(a.min[i], b.min[i], tol);
        EXPECT_NEAR(a.max[i], b.max[i], tol);
    }
}

TEST(ExportScene, GltfFileToGlbAndBack) {
    const fs::path dir = test::testOutDir("export_scene_gltf");
    const fs::path in = test::testDataDir() / "gltf" / "lights.gltf";
    const fs::path out = dir / "lights.glb";
    const test::CommandResult r =
        test::runMeridian("export-scene --scene " + in.string() + " --out " + out.string());
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const World original = loadGltf(in);
    const World back = loadGltf(out);
    EXPECT_EQ(back.triangleCount(), original.triangleCount());
    EXPECT_EQ(back.lights.size(), 2u);
    expectSameBounds(back.bounds(), original.bounds(), 1e-4f);
}

TEST(ExportScene, TownRoundTrip) {
    const fs::path dir = test::testOutDir("export_scene_town");
    const fs::path out = dir / "town.gltf";
    const test::CommandResult r =
        test::runMeridian("export-scene --scene town --size 80 --seed 3 --out " + out.string());
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const World town = generateTown(TownParams{3, 80.0f});
    const World back = loadGltf(out);
    EXPECT_EQ(back.triangleCount(), town.triangleCount());
    EXPECT_EQ(back.lights.size(), town.lights.size());
    expectSameBounds(back.bounds(), town.bounds(), 1e-3f);
}

TEST(ExportScene, WrongExtensionIsAUsageErrorAndWritesNothing) {
    const fs::path dir = test::testOutDir("export_scene_bad_ext");
    const test::CommandResult r =
        test::runMeridian("export-scene --scene town --out " + (dir / "town.obj").string());
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_THAT(r.output, HasSubstr(".glb or .gltf"));
    EXPECT_TRUE(fs::is_empty(dir));
}

TEST(ExportScene, BrokenInputIsOneErrorLineAndWritesNothing) {
    const fs::path dir = test::testOutDir("export_scene_broken");
    const fs::path in = test::testDataDir() / "gltf" / "bad_index.gltf";
    const test::CommandResult r = test::runMeridian("export-scene --scene " + in.string() +
                                                    " --out " + (dir / "x.glb").string());
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_THAT(r.output, HasSubstr("meridian: error: " + in.string() +
                                    ": mesh 0 primitive 0: index 17 beyond vertex count 4"));
    EXPECT_TRUE(fs::is_empty(dir));
}

} // namespace
} // namespace meridian
