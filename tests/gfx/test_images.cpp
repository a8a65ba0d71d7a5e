// Image round trips (upload, GPU copy to a second image, read back) for 2D, 3D, cube, 2D arrays
// and depth, and texel encoding.
#include "gfx/gfx.h"
#include "gfx/testing.h"

#include <random>

namespace meridian::gfx {
namespace {

class Images : public testing::GpuTest {};

// Uploads random texels to one image of `desc`, copies it on the GPU to a second one, reads the
// second back: the bytes must be the same.
void roundTrip(Context& c, ImageDesc desc, uint32_t mip = 0) {
    SCOPED_TRACE(formatName(desc.format));
    Image a = createImage(c, desc);
    Image b = createImage(c, desc);
    size_t size = imageMipBytes(a, mip);
    std::vector<uint8_t> data(size);
    std::mt19937 rng{static_cast<uint32_t>(size)};
    if (formatInfo(desc.format).type == ChannelType::Float16 ||
        formatInfo(desc.format).type == ChannelType::Float32 ||
        formatInfo(desc.format).type == ChannelType::Depth32) {
        // Random bits would include NaNs (and depth must be in [0, 1]): use real values.
        std::uniform_real_distribution<float> value(0.0f, 1.0f);
        std::vector<float> values(size / formatInfo(desc.format).bytesPerChannel);
        for (float& v : values) v = value(rng);
        data = encodeTexels(desc.format, values);
    } else {
        for (uint8_t& v : data) v = uint8_t(rng());
    }
    uploadImage(c, a, data.data(), data.size(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, mip);
    submitOnce(c, [&](VkCommandBuffer cmd) {
        // Only this mip of b is written and read back: a barrier of its own (b's record is the
        // whole image's, so it is set by hand to what the copy leaves).
        pipelineBarrier(cmd, imageBarrier(b.image, VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE,
                                          VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_COPY_BIT,
                                          VK_ACCESS_2_TRANSFER_WRITE_BIT,
                                          VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, b.aspect, mip, 1));
        VkImageCopy region{};
        region.srcSubresource = {a.aspect, mip, 0, a.layers};
        region.dstSubresource = {b.aspect, mip, 0, b.layers};
        region.extent = {std::max(a.extent.width >> mip, 1u), std::max(a.extent.height >> mip, 1u),
                         std::max(a.extent.depth >> mip, 1u)};
        vkCmdCopyImage(cmd, a.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, b.image,
                       VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
    });
    b.sync = SyncState{.layout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                       .writeStages = VK_PIPELINE_STAGE_2_COPY_BIT,
                       .writeAccess = VK_ACCESS_2_TRANSFER_WRITE_BIT};
    // readImage waits for the copy's write from b's record.
    std::vector<uint8_t> back = readImage(c, b, mip);
    ASSERT_EQ(back.size(), data.size());
    EXPECT_TRUE(back == data) << "round trip changed the texels";
    destroyImage(c, b);
    destroyImage(c, a);
}

TEST_F(Images, RoundTrip2D) {
    roundTrip(ctx(), {ImageKind::Image2D, VK_FORMAT_R8G8B8A8_UNORM, 37, 19, 1, 1, 1,
                      VK_IMAGE_USAGE_SAMPLED_BIT, "2d rgba8"});
    roundTrip(ctx(), {ImageKind::Image2D, VK_FORMAT_R32_SFLOAT, 16, 8, 1, 1, 1,
                      VK_IMAGE_USAGE_SAMPLED_BIT, "2d r32f"});
}

TEST_F(Images, RoundTrip2DMipLevel) {
    roundTrip(ctx(),
              {ImageKind::Image2D, VK_FORMAT_R16G16B16A16_SFLOAT, 32, 16, 1, 1, 0,
               VK_IMAGE_USAGE_SAMPLED_BIT, "2d rgba16f mips"},
              2);
}

TEST_F(Images, RoundTrip3D) {
    roundTrip(ctx(), {ImageKind::Image3D, VK_FORMAT_R16G16B16A16_SFLOAT, 16, 9, 12, 1, 1,
                      VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_STORAGE_BIT, "3d rgba16f"});
}

TEST_F(Images, RoundTripCube) {
    roundTrip(ctx(), {ImageKind::Cube, VK_FORMAT_R32G32B32A32_SFLOAT, 8, 8, 1, 6, 1,
                      VK_IMAGE_USAGE_SAMPLED_BIT, "cube rgba32f"});
}

TEST_F(Images, RoundTripArrayAndDepth) {
    roundTrip(ctx(), {ImageKind::Array2D, VK_FORMAT_R8G8B8A8_UNORM, 8, 4, 1, 5, 1,
                      VK_IMAGE_USAGE_SAMPLED_BIT, "array rgba8"});
    roundTrip(ctx(), {ImageKind::Image2D, VK_FORMAT_D32_SFLOAT, 16, 16, 1, 1, 1,
                      VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, "depth"});
}

TEST_F(Images, CubeHasSixLayersAndACubeView) {
    Context& c = ctx();
    Image cube = createImage(c, {ImageKind::Cube, VK_FORMAT_R16G16B16A16_SFLOAT, 4, 4, 1, 1, 0,
                                 VK_IMAGE_USAGE_SAMPLED_BIT, "cube"});
    EXPECT_EQ(cube.layers, 6u);
    EXPECT_EQ(cube.mips, 3u);
    EXPECT_NE(cube.view, VkImageView(VK_NULL_HANDLE));
    VkImageView face = createImageView(c, cube, VK_IMAGE_VIEW_TYPE_2D, 1, 1, 4, 1);
    EXPECT_NE(face, VkImageView(VK_NULL_HANDLE));
    destroyImageView(c, face);
    destroyImage(c, cube);
    EXPECT_THROW(createImage(c, {ImageKind::Cube, VK_FORMAT_R8G8B8A8_UNORM, 4, 2}), Error);
    EXPECT_THROW(createImage(c, {ImageKind::Image2D, VK_FORMAT_R8G8B8A8_UNORM, 4, 4, 1, 1, 4}),
                 Error);
}

TEST_F(Images, UploadSizeMismatchThrows) {
    Context& c = ctx();
    Image img = createImage(c, {ImageKind::Image2D, VK_FORMAT_R8G8B8A8_UNORM, 4, 4});
    std::vector<uint8_t> data(4 * 4 * 4 - 1);
    EXPECT_THROW(uploadImage(c, img, data.data(), data.size()), Error);
    EXPECT_THROW(readImage(c, img), Error); // never written: UNDEFINED
    destroyImage(c, img);
}

TEST(TexelCoding, EncodeDecodeRoundTrips) {
    std::vector<float> values = {0.0f, 0.25f, 0.5f, 1.0f, 0.125f, 3.0f, -2.0f, 1024.0f};
    for (VkFormat f : {VK_FORMAT_R16G16B16A16_SFLOAT, VK_FORMAT_R32G32B32A32_SFLOAT}) {
        std::vector<float> back = decodeTexels(f, encodeTexels(f, values));
        EXPECT_EQ(back, values) << formatName(f); // all exact in half precision
    }
    std::vector<float> unorm =
        decodeTexels(VK_FORMAT_R8G8B8A8_UNORM, encodeTexels(VK_FORMAT_R8G8B8A8_UNORM, values));
    EXPECT_FLOAT_EQ(unorm[1], 64.0f / 255.0f); // round(0.25 * 255) = 64
    EXPECT_FLOAT_EQ(unorm[3], 1.0f);
    EXPECT_FLOAT_EQ(unorm[5], 1.0f); // clamped
    EXPECT_FLOAT_EQ(unorm[6], 0.0f); // clamped
    EXPECT_THROW(formatInfo(VK_FORMAT_BC1_RGB_UNORM_BLOCK), Error);
}

} // namespace
} // namespace meridian::gfx
