// Barriers from the resources' records (gfx/sync.h): the rules on the record alone, then on the
// device with the validation layer's synchronization validation, which must report a missing
// barrier (or every zero-message check of the GPU tests would prove nothing about hazards) and
// must stay silent when use() writes them.
#include "gfx/gfx.h"
#include "gfx/testing.h"

#include <gmock/gmock.h>

namespace meridian::gfx {
namespace {

using ::testing::HasSubstr;

constexpr VkPipelineStageFlags2 kCompute = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
constexpr VkPipelineStageFlags2 kFragment = VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT;
constexpr VkImageLayout kReadOnly = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;

TEST(SyncRecord, FirstWriteWaitsOnNothingAndDiscards) {
    SyncState s;
    VkImageMemoryBarrier2 b{};
    ASSERT_TRUE(planImageUse(s, colorAttachment().discarding(), b));
    EXPECT_EQ(b.srcStageMask, VK_PIPELINE_STAGE_2_NONE);
    EXPECT_EQ(b.srcAccessMask, VK_ACCESS_2_NONE);
    EXPECT_EQ(b.oldLayout, VK_IMAGE_LAYOUT_UNDEFINED);
    EXPECT_EQ(b.newLayout, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
    EXPECT_EQ(s.layout, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
    EXPECT_EQ(s.writeStages, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT);
}

TEST(SyncRecord, ReaderWaitsOnTheProducer) {
    SyncState s;
    VkImageMemoryBarrier2 b{};
    planImageUse(s, colorAttachment().discarding(), b);
    ASSERT_TRUE(planImageUse(s, sampled(kFragment), b));
    // The consumer named only itself; the source scope is the attachment write.
    EXPECT_EQ(b.srcStageMask, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT);
    EXPECT_EQ(b.srcAccessMask, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
    EXPECT_EQ(b.oldLayout, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
    EXPECT_EQ(b.newLayout, kReadOnly);
    EXPECT_EQ(b.dstStageMask, kFragment);
    EXPECT_EQ(b.dstAccessMask, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
}

TEST(SyncRecord, ReadAfterReadNeedsNoBarrierInTheSameStage) {
    SyncState s;
    VkImageMemoryBarrier2 b{};
    planImageUse(s, storageWrite(kCompute), b);
    ASSERT_TRUE(planImageUse(s, sampled(kFragment), b));
    EXPECT_FALSE(planImageUse(s, sampled(kFragment), b));
}

TEST(SyncRecord, ReaderInAnotherStageChainsAfterTheTransition) {
    SyncState s;
    VkImageMemoryBarrier2 b{};
    planImageUse(s, colorAttachment().discarding(), b);
    planImageUse(s, sampled(kFragment), b); // transition to read-only, visible to fragment
    // Compute was not in that barrier's destination: it waits, chained after the fragment stage
    // where the transition was released, without another transition.
    ASSERT_TRUE(planImageUse(s, sampled(kCompute), b));
    EXPECT_EQ(b.srcStageMask, kFragment);
    EXPECT_EQ(b.oldLayout, kReadOnly);
    EXPECT_EQ(b.newLayout, kReadOnly);
    EXPECT_EQ(b.dstStageMask, kCompute);
    EXPECT_FALSE(planImageUse(s, sampled(kCompute | kFragment), b));
}

TEST(SyncRecord, WriteWaitsOnEveryReadSinceTheLastWrite) {
    SyncState s;
    VkImageMemoryBarrier2 b{};
    planImageUse(s, storageWrite(kCompute), b);
    planImageUse(s, sampled(kFragment, VK_IMAGE_LAYOUT_GENERAL), b);
    planImageUse(s, sampled(VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT, VK_IMAGE_LAYOUT_GENERAL), b);
    ASSERT_TRUE(planImageUse(s, storageWrite(kCompute).discarding(), b));
    EXPECT_EQ(b.srcStageMask, kCompute | kFragment | VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT);
    EXPECT_EQ(b.srcAccessMask, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
    EXPECT_EQ(b.oldLayout, VK_IMAGE_LAYOUT_UNDEFINED); // discarded
    EXPECT_EQ(b.newLayout, VK_IMAGE_LAYOUT_GENERAL);
}

TEST(SyncRecord, WriteAfterWriteAndBuffers) {
    SyncState s;
    VkBufferMemoryBarrier2 b{};
    EXPECT_TRUE(planBufferUse(s, transferWrite(), b)); // first write: empty source scope
    EXPECT_EQ(b.srcStageMask, VK_PIPELINE_STAGE_2_NONE);
    ASSERT_TRUE(planBufferUse(s, storageReadWrite(kCompute), b));
    EXPECT_EQ(b.srcStageMask, VK_PIPELINE_STAGE_2_TRANSFER_BIT);
    EXPECT_EQ(b.srcAccessMask, VK_ACCESS_2_TRANSFER_WRITE_BIT);
    ASSERT_TRUE(planBufferUse(s, indirectRead(), b));
    EXPECT_EQ(b.srcStageMask, kCompute);
    EXPECT_EQ(b.srcAccessMask, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
    EXPECT_EQ(b.dstAccessMask, VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT);
}

TEST(SyncRecord, PublishedIsVisibleToEveryRead) {
    SyncState s = visibleToAll(kReadOnly);
    VkImageMemoryBarrier2 b{};
    EXPECT_FALSE(planImageUse(s, sampled(kFragment), b));
    EXPECT_FALSE(planImageUse(s, sampled(kCompute), b));
    ASSERT_TRUE(planImageUse(s, transferWrite().discarding(), b));
    EXPECT_EQ(b.srcStageMask & VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
              VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT);
}

// Two fills of one buffer: without a barrier a write-after-write hazard.
void fillTwice(Context& c, const Buffer& buffer, bool withUse) {
    submitOnce(c, [&](VkCommandBuffer cmd) {
        if (withUse) use(cmd, buffer, transferWrite());
        vkCmdFillBuffer(cmd, buffer.buffer, 0, VK_WHOLE_SIZE, 1u);
        if (withUse) use(cmd, buffer, transferWrite());
        vkCmdFillBuffer(cmd, buffer.buffer, 0, VK_WHOLE_SIZE, 2u);
    });
}

TEST(SynchronizationValidation, ReportsAMissingBarrier) {
    ContextPtr owner = createContext({.validation = true});
    Context& c = *owner;
    Buffer buffer = createBuffer(
        c, {256, VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUsage::GpuOnly, "hazard buffer"});
    const uint32_t before = validationMessageCount(c);
    ::testing::internal::CaptureStderr(); // the hazard is expected; keep the log quiet
    fillTwice(c, buffer, false);
    ::testing::internal::GetCapturedStderr();
    EXPECT_GE(validationMessageCount(c), before + 1);
    const std::vector<std::string> messages = validationMessages(c);
    ASSERT_FALSE(messages.empty());
    EXPECT_THAT(messages.back(), HasSubstr("SYNC-HAZARD-WRITE-AFTER-WRITE"));
    destroyBuffer(c, buffer);
}

class Sync : public testing::GpuTest {};

TEST_F(Sync, UseWritesTheBarrierTheLayerAsksFor) {
    // The same two fills with use() before each: no message (the fixture fails on any), and
    // the read-back waits on the second fill from the buffer's record.
    Context& c = ctx();
    Buffer buffer = createBuffer(
        c, {256, VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUsage::GpuOnly, "hazard-free buffer"});
    fillTwice(c, buffer, true);
    EXPECT_EQ(buffer.sync.writeStages, VK_PIPELINE_STAGE_2_TRANSFER_BIT);
    const std::vector<uint32_t> words = readBufferAs<uint32_t>(c, buffer);
    ASSERT_EQ(words.size(), 64u);
    for (uint32_t w : words) ASSERT_EQ(w, 2u);
    destroyBuffer(c, buffer);
}

} // namespace
} // namespace meridian::gfx
