// The export's BC6H blocks (src/probes/bc6h.*) read by a real decoder: the Vulkan driver's
// (lavapipe's, on this machine) BC6H decoding, reached through vkCmdBlitImage from a
// VK_FORMAT_BC6H_UFLOAT_BLOCK image to an RGBA16F one. Every texel must come back as the encoder
// reports and as the test's own specification decoder (support/texture_check.h) reads it, so
// neither a misreading shared by encoder and test decoder nor a wrong bit layout can pass.
#include "gfx/gfx.h"
#include "gfx/testing.h"
#include "probes/bc6h.h"
#include "support/texture_check.h"

#include <array>
#include <cmath>
#include <cstring>
#include <random>

namespace meridian {
namespace {

class Bc6hGpu : public gfx::testing::GpuTest {};

TEST_F(Bc6hGpu, DriverDecodesTheEncodersBlocks) {
    gfx::Context& c = ctx();
    constexpr uint32_t kBlocksX = 8, kBlocksY = 8, kW = kBlocksX * 4, kH = kBlocksY * 4;
    // Blocks of every kind the export meets: smooth, several octaves, zeros, large values.
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<uint8_t> blocks;
    std::vector<float> expected(size_t(kW) * kH * 3);
    for (uint32_t by = 0; by < kBlocksY; ++by)
        for (uint32_t bx = 0; bx < kBlocksX; ++bx) {
            const float base = std::exp2(-12.0f + 14.0f * unit(rng));
            const float octaves = float((by * kBlocksX + bx) % 7);
            std::array<float, 16> value{}, weight{};
            for (int t = 0; t < 16; ++t) {
                value[t] = (bx == 3 && t < 4) ? 0.0f : base * std::exp2(octaves * unit(rng));
                weight[t] = 1.0f;
            }
            const probes::Bc6hBlock b = probes::encodeBc6hGreyBlock(value, weight);
            float spec[16][3];
            std::string why;
            ASSERT_TRUE(test::decodeBc6hUnsigned(b.bytes.data(), spec, &why)) << why;
            blocks.insert(blocks.end(), b.bytes.begin(), b.bytes.end());
            for (int t = 0; t < 16; ++t)
                for (int k = 0; k < 3; ++k) {
                    ASSERT_EQ(spec[t][k], b.decoded[t]);
                    const uint32_t x = bx * 4 + t % 4, y = by * 4 + t / 4;
                    expected[(size_t(y) * kW + x) * 3 + k] = b.decoded[t];
                }
        }

    gfx::Image src = gfx::createImage(
        c, {.format = VK_FORMAT_BC6H_UFLOAT_BLOCK, .width = kW, .height = kH, .name = "bc6h"});
    gfx::Image dst = gfx::createImage(c, {.format = VK_FORMAT_R16G16B16A16_SFLOAT,
                                          .width = kW,
                                          .height = kH,
                                          .name = "bc6h decoded"});
    gfx::Buffer staging = gfx::createBuffer(c, {.size = blocks.size(),
                                                .usage = VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                                                .memory = gfx::MemoryUsage::Upload,
                                                .name = "bc6h blocks"});
    std::memcpy(staging.data, blocks.data(), blocks.size());
    gfx::submitOnce(c, [&](VkCommandBuffer cmd) {
        // Barriers from each image's recorded last use (gfx/sync.h): the old contents go.
        gfx::Barriers(cmd)
            .use(src, gfx::transferWrite().discarding())
            .use(dst, gfx::transferWrite().discarding());
        VkBufferImageCopy region{};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {kW, kH, 1};
        vkCmdCopyBufferToImage(cmd, staging.buffer, src.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                               1, &region);
        // The blit reads what the copy wrote.
        gfx::use(cmd, src, gfx::transferRead());
        VkImageBlit blit{};
        blit.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        blit.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        blit.srcOffsets[1] = {int32_t(kW), int32_t(kH), 1};
        blit.dstOffsets[1] = {int32_t(kW), int32_t(kH), 1};
        vkCmdBlitImage(cmd, src.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, dst.image,
                       VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &blit, VK_FILTER_NEAREST);
    });
    // The read-back waits for the blit's write (the image's record).
    const std::vector<float> back = gfx::readImageFloat(c, dst);
    ASSERT_EQ(back.size(), size_t(kW) * kH * 4);
    int mismatches = 0;
    for (uint32_t y = 0; y < kH; ++y)
        for (uint32_t x = 0; x < kW; ++x)
            for (int k = 0; k < 3; ++k) {
                const float want = expected[(size_t(y) * kW + x) * 3 + k];
                const float got = back[(size_t(y) * kW + x) * 4 + k];
                if (got != want && ++mismatches <= 10)
                    ADD_FAILURE() << "texel (" << x << ", " << y << ") channel " << k << ": driver "
                                  << got << ", encoder " << want;
            }
    EXPECT_EQ(mismatches, 0);
    gfx::destroyBuffer(c, staging);
    gfx::destroyImage(c, dst);
    gfx::destroyImage(c, src);
}

} // namespace
} // namespace meridian
