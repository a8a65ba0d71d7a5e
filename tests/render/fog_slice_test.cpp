// The fog pass's debug slice (readFogSlice, the viewer's "froxel slice" view, docs/viewer.md):
// one depth slice read back alone equals that slice of the whole volume read back, for the
// integrated volume (RGBA) and the density volume (R), and slices past the grid clamp to the last.
#include "render/fog_pass.h"

#include "gfx/testing.h"

#include <gtest/gtest.h>

using namespace meridian;
using namespace meridian::render;

namespace {

class FogSlice : public gfx::testing::GpuTest {};

FogInputs lightFog() {
    FogInputs in;
    in.camera.position = vec3(0.0f, 0.0f, 2.0f);
    in.camera.target = vec3(0.0f, 10.0f, 2.0f);
    in.fog.scattering = vec3(0.02f, 0.024f, 0.028f);
    in.fog.absorption = vec3(0.01f);
    in.fog.heightFalloff = 0.05f; // varies across a slice: rows differ
    in.lightDirection = glm::normalize(vec3(1.0f, 0.2f, 0.5f));
    in.lightIrradiance = vec3(2.0f, 1.8f, 1.5f);
    in.sky = {vec3(0.3f), vec3(0.28f), vec3(0.32f), vec3(0.3f), vec3(0.45f), vec3(0.05f)};
    return in;
}

} // namespace

TEST_F(FogSlice, OneSliceEqualsThatSliceOfTheWholeVolume) {
    FogSettings s;
    s.width = 24;
    s.height = 14;
    s.slices = 10;
    s.temporal = false;
    FogPass pass = createFogPass(ctx(), s);
    gfx::submitOnce(ctx(), [&](VkCommandBuffer cmd) { record(cmd, pass, lightFog()); });
    for (const FogVolume volume : {FogVolume::Integrated, FogVolume::Density}) {
        const std::vector<float> all = readFogVolume(ctx(), pass, volume);
        const size_t channels = all.size() / (size_t(s.width) * s.height * s.slices);
        for (const uint32_t k : {0u, 4u, 9u, 50u}) {
            const ImageF slice = readFogSlice(ctx(), pass, volume, k);
            ASSERT_EQ(slice.width, s.width);
            ASSERT_EQ(slice.height, s.height);
            const uint32_t z = std::min(k, s.slices - 1);
            float first = 0.0f, differ = 0.0f;
            for (uint32_t y = 0; y < s.height; ++y)
                for (uint32_t x = 0; x < s.width; ++x) {
                    const size_t t = (size_t(z) * s.height + y) * s.width + x;
                    for (size_t c = 0; c < channels; ++c)
                        ASSERT_EQ(slice.pixel(x, y)[c], all[t * channels + c])
                            << "slice " << k << " froxel " << x << "," << y << " channel " << c;
                    if (x == 0 && y == 0) first = slice.pixel(x, y)[0];
                    differ = std::max(differ, std::abs(slice.pixel(x, y)[0] - first));
                }
            EXPECT_GT(differ, 0.0f) << "a slice of height fog is not uniform";
        }
    }
    destroy(ctx(), pass);
}
