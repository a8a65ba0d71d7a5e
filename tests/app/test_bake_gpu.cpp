// The GPU bake gives the CPU bake's bytes (docs/baker.md, "GPU bake"): the town baked with the
// shadow lattice, the per-time relight and the projection on Vulkan compute (lavapipe here,
// validation on) equals the CPU bake byte for byte, in many sub-batches (a tiny device budget)
// and in one, and every unquantized value is the same float; the lattice tiles the GPU renders
// equal the CPU rasterizer's bit for bit. Small settings keep it to seconds. `bake --device`: a bad
// value is a usage error, auto says what it chose, and the GPU path's host copies count in the
// memory estimate.
#include "bake/baker.h"
#include "core/sun.h"
#include "gfx/testing.h"
#include "scene/navmesh.h"
#include "scene/raytrace.h"
#include "scene/scene.h"
#include "support/cli.h"
#include "tools/bake_gpu.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>

namespace meridian::tools {
namespace {

using bake::BakeRunOptions;
using bake::BakeScene;

struct Town {
    World world;
    std::unique_ptr<FlatScene> flat;
    std::unique_ptr<scene::RayScene> rays;
    std::unique_ptr<scene::NavMesh> navmesh;
    BakeScene scene() const {
        BakeScene s;
        s.world = &world;
        s.flat = flat.get();
        s.rays = rays.get();
        s.navmesh = navmesh.get();
        const GeoLocation location = world.location;
        s.lightDirection = [location](double hour) { return mainLight(location, hour).direction; };
        return s;
    }
};

const Town& town() {
    static const Town* t = [] {
        auto* w = new Town;
        w->world = scene::loadScene(scene::SceneSpec{"town", 60.0f, 1});
        w->flat = std::make_unique<FlatScene>(flatten(w->world));
        w->rays = std::make_unique<scene::RayScene>(*w->flat, &w->world);
        w->navmesh = std::make_unique<scene::NavMesh>(scene::NavMesh::build(w->world));
        return w;
    }();
    return *t;
}

probes::BakeSettings smallSettings() {
    probes::BakeSettings s;
    s.spacing = 4.0f;
    s.sectorProbes = 4; // several sectors, so several shadow maps per time
    s.faceResolution = 8;
    s.times = {7.0f, 12.0f, 18.5f};
    return s;
}

size_t differingBytes(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
    size_t n = a.size() == b.size() ? 0 : std::max(a.size(), b.size());
    for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) n += a[i] != b[i];
    return n;
}

size_t differingFloats(const std::vector<bake::ProbeFloat>& a,
                       const std::vector<bake::ProbeFloat>& b) {
    size_t n = 0;
    for (size_t i = 0; i < a.size() && i < b.size(); ++i)
        for (size_t t = 0; t < a[i].times.size() && t < b[i].times.size(); ++t)
            n += std::memcmp(&a[i].times[t], &b[i].times[t], sizeof(probes::ProbeIrradiance)) != 0;
    return n;
}

class GpuBake : public gfx::testing::GpuTest {};

void expectSameBake(gfx::Context& ctx, const probes::BakeSettings& s, uint32_t bounces,
                    size_t budget, bool manySubBatches) {
    BakeRunOptions run;
    run.threads = 2;
    run.quiet = true;
    run.bounces = bounces;
    run.keepFloat = true;
    run.keepOneBounce = true; // the one-bounce bake of the same run, from the GPU's sums too
    const bake::BakeResult cpu = bake::bakeWorld(town().scene(), s, run);
    GpuShading gpu(ctx, budget);
    run.device = &gpu;
    const bake::BakeResult onGpu = bake::bakeWorld(town().scene(), s, run);
    const std::string what =
        fmt::format("bounces {}, ambient {}, budget {} bytes", bounces, s.ambient, budget);
    ASSERT_GT(cpu.stats.probes, 20u) << what << ": too few probes to mean anything";
    if (manySubBatches) {
        EXPECT_GT(gpu.subBatches(), 2u) << what << ": the budget split nothing";
    }
    EXPECT_LE(gpu.peakBytes(), std::max<size_t>(budget, 1)) << what;
    EXPECT_GT(gpu.tilesRendered(), 0u)
        << what << ": the shadow lattice was not rendered on the GPU";
    const std::vector<uint8_t> a = serializeBake(cpu.bake), b = serializeBake(onGpu.bake);
    const size_t bytes = differingBytes(a, b),
                 floats = differingFloats(cpu.irradiance, onGpu.irradiance);
    std::printf("%s: %zu probes, %zu sub-batches, %zu of %zu file bytes and %zu of %zu probe "
                "times differ\n",
                what.c_str(), size_t(cpu.stats.probes), gpu.subBatches(), bytes, a.size(), floats,
                cpu.irradiance.size() * s.times.size());
    EXPECT_EQ(bytes, 0u) << what;
    EXPECT_EQ(floats, 0u) << what;
    ASSERT_TRUE(cpu.oneBounce && onGpu.oneBounce) << what;
    EXPECT_EQ(differingBytes(serializeBake(*cpu.oneBounce), serializeBake(*onGpu.oneBounce)), 0u)
        << what << ": the one-bounce bake";
}

TEST_F(GpuBake, EqualsTheCpuBakeInManySubBatches) {
    probes::BakeSettings s = smallSettings();
    s.ambient = 0.05f;    // the ambient term is shaded (and bounced) on the GPU too
    s.shadowTexel = 0.5f; // sector maps of ~0.3 MiB (their tiles and triangles about as much),
                          // so that a sector splits under 1 MiB
    expectSameBake(ctx(), s, 4, size_t(1) << 20, true);
}

TEST_F(GpuBake, EqualsTheCpuBakeAtTheDefaultBudget) {
    expectSameBake(ctx(), smallSettings(), bake::kDefaultBounces, kGpuBatchBudgetBytes, false);
}

// The lattice tiles the GPU renders (bake_shadow.comp) equal the CPU rasterizer's bit for bit:
// the whole 60 m town at 0.25 m texels, for three suns.
TEST_F(GpuBake, ShadowTilesEqualTheCpuRasterizerBitForBit) {
    const Town& w = town();
    GpuShading gpu(ctx());
    for (float hour : {7.0f, 12.0f, 18.5f}) {
        const vec3 l = glm::normalize(mainLight(w.world.location, hour).direction);
        const bake::detail::ShadowTiles tiles(*w.rays, w.flat->bounds, l, 0.25f);
        const bake::detail::ShadowRaster raster =
            tiles.bin(bake::detail::ShadowTiles::tilesOf({tiles.cover(w.flat->bounds)}));
        const std::vector<float> got = gpu.renderTiles(raster);
        const size_t perTile = size_t(64) * 64;
        ASSERT_EQ(got.size(), raster.tiles.size() * perTile);
        std::vector<float> want(got.size());
        for (size_t i = 0; i < raster.tiles.size(); ++i)
            bake::detail::rasterizeTile(raster, i, &want[i * perTile]);
        size_t differ = 0, covered = 0;
        for (size_t k = 0; k < got.size(); ++k) {
            differ += std::memcmp(&got[k], &want[k], sizeof(float)) != 0;
            covered += std::isfinite(want[k]);
        }
        std::printf("hour %.1f: %zu tiles, %zu triangles binned, %zu of %zu texels covered, %zu "
                    "differ\n",
                    hour, raster.tiles.size(), raster.triangles.size(), covered, got.size(),
                    differ);
        EXPECT_GT(covered, got.size() / 4) << hour;
        EXPECT_EQ(differ, 0u) << hour;
    }
}

TEST(BakeDevice, ChoiceIsPrintedBadValueIsAUsageErrorGpuCountsInTheEstimate) {
    const std::filesystem::path dir = test::testOutDir("bake_device");
    const std::string out = (dir / "town.mbake").string();
    const std::string small = "bake --size 40 --times 12 --face-resolution 8 --bounces 1 ";
    const test::CommandResult bad = test::runMeridian(small + "--device tpu --out " + out);
    EXPECT_EQ(bad.exitCode, 2) << bad.output;
    EXPECT_NE(bad.output.find("--device"), std::string::npos) << bad.output;
    EXPECT_EQ(test::lineCount(bad.output), 1u) << bad.output;
    EXPECT_FALSE(std::filesystem::exists(out));
    // auto names the device it looked at and what it chose (the CPU on lavapipe).
    const test::CommandResult chosen = test::runMeridian(small + "--device auto --out " + out);
    EXPECT_EQ(chosen.exitCode, 0) << chosen.output;
    EXPECT_NE(chosen.output.find("bake: device "), std::string::npos) << chosen.output;
    EXPECT_NE(chosen.output.find("(auto: "), std::string::npos) << chosen.output;
    // 200 MiB holds this bake on the CPU (about 52 MiB) but not with the GPU path's 256 MiB of
    // host copies: refused before any work, naming the term.
    const test::CommandResult gpu =
        test::runMeridian(small + "--device gpu --memory-limit 200M --out " + out + ".gpu");
    EXPECT_EQ(gpu.exitCode, 1) << gpu.output;
    EXPECT_NE(gpu.output.find("GPU sub-batch 256.0 MiB"), std::string::npos) << gpu.output;
    EXPECT_FALSE(std::filesystem::exists(out + ".gpu"));
    EXPECT_EQ(test::runMeridian(small + "--device cpu --memory-limit 200M --out " + out).exitCode,
              0);
}

} // namespace
} // namespace meridian::tools
