// Barriers from each resource's record of its last use (sync.h).
#include "gfx/sync.h"

#include "gfx/commands.h"

namespace meridian::gfx {

namespace {

constexpr VkAccessFlags2 kWriteAccess =
    VK_ACCESS_2_SHADER_WRITE_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT |
    VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT |
    VK_ACCESS_2_TRANSFER_WRITE_BIT | VK_ACCESS_2_HOST_WRITE_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT;

constexpr VkPipelineStageFlags2 kAllStages = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
constexpr VkAccessFlags2 kAllAccess = VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT;

bool stagesCovered(VkPipelineStageFlags2 have, VkPipelineStageFlags2 want) {
    return (have & kAllStages) || (want & ~have) == 0;
}

bool accessCovered(VkAccessFlags2 have, VkAccessFlags2 want) {
    if (have & VK_ACCESS_2_MEMORY_READ_BIT) want &= kWriteAccess; // every read is covered
    return (want & ~have) == 0;
}

// The shared rule of images and buffers: fills the scopes (and layouts) of the barrier `next`
// needs and updates `state`. `image`: layouts take part.
bool plan(SyncState& s, const Use& next, bool image, VkPipelineStageFlags2& srcStage,
          VkAccessFlags2& srcAccess, VkImageLayout& oldLayout) {
    const bool writes = (next.access & kWriteAccess) != 0;
    const bool transition = image && (next.discard || next.layout != s.layout);
    if (!writes && !transition) {
        // A read. Nothing to wait for when the resource was never written through the record
        // (host-written mapped memory is visible at submission) or when the write is already
        // visible to this stage and access.
        const bool written = s.writeStages != VK_PIPELINE_STAGE_2_NONE;
        if (!written || (stagesCovered(s.visibleStages, next.stage) &&
                         accessCovered(s.visibleAccess, next.access))) {
            s.readStages |= next.stage;
            return false;
        }
        srcStage = s.writeStages;
        srcAccess = s.writeAccess;
        oldLayout = s.layout;
        s.visibleStages |= next.stage;
        s.visibleAccess |= next.access;
        s.readStages |= next.stage;
        return true;
    }
    // A write or a layout transition: after the last write and every read since.
    srcStage = s.writeStages | s.readStages;
    srcAccess = s.writeAccess;
    oldLayout = next.discard ? VK_IMAGE_LAYOUT_UNDEFINED : s.layout;
    if (image) s.layout = next.layout;
    if (writes) {
        s.writeStages = next.stage;
        s.writeAccess = next.access & kWriteAccess;
        s.visibleStages = VK_PIPELINE_STAGE_2_NONE;
        s.visibleAccess = VK_ACCESS_2_NONE;
        s.readStages = VK_PIPELINE_STAGE_2_NONE;
    } else {
        // The transition is the write now; a later reader chains after this barrier's stage.
        s.writeStages = next.stage;
        s.writeAccess = VK_ACCESS_2_NONE;
        s.visibleStages = next.stage;
        s.visibleAccess = next.access;
        s.readStages = next.stage;
    }
    return true;
}

} // namespace

bool planImageUse(SyncState& state, const Use& next, VkImageMemoryBarrier2& out) {
    VkPipelineStageFlags2 srcStage = VK_PIPELINE_STAGE_2_NONE;
    VkAccessFlags2 srcAccess = VK_ACCESS_2_NONE;
    VkImageLayout oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    if (!plan(state, next, true, srcStage, srcAccess, oldLayout)) return false;
    out = imageBarrier(VK_NULL_HANDLE, srcStage, srcAccess, oldLayout, next.stage, next.access,
                       next.layout);
    return true;
}

bool planBufferUse(SyncState& state, const Use& next, VkBufferMemoryBarrier2& out) {
    VkPipelineStageFlags2 srcStage = VK_PIPELINE_STAGE_2_NONE;
    VkAccessFlags2 srcAccess = VK_ACCESS_2_NONE;
    VkImageLayout unused = VK_IMAGE_LAYOUT_UNDEFINED;
    Use buffer = next;
    buffer.discard = false; // buffers have no layout to drop
    if (!plan(state, buffer, false, srcStage, srcAccess, unused)) return false;
    out = bufferBarrier(VK_NULL_HANDLE, srcStage, srcAccess, next.stage, next.access);
    return true;
}

Barriers& Barriers::use(const Image& image, const Use& next) {
    VkImageMemoryBarrier2 b{};
    if (planImageUse(image.sync, next, b)) {
        // The barriers of one vkCmdPipelineBarrier2 form no dependency with each other: a second
        // use of the same image in a batch is issued in a barrier command after the first.
        for (const VkImageMemoryBarrier2& earlier : images_)
            if (earlier.image == image.image) {
                flush();
                break;
            }
        b.image = image.image;
        b.subresourceRange = {image.aspect, 0, VK_REMAINING_MIP_LEVELS, 0,
                              VK_REMAINING_ARRAY_LAYERS};
        images_.push_back(b);
    }
    return *this;
}

Barriers& Barriers::use(const Buffer& buffer, const Use& next) {
    VkBufferMemoryBarrier2 b{};
    if (planBufferUse(buffer.sync, next, b)) {
        for (const VkBufferMemoryBarrier2& earlier : buffers_)
            if (earlier.buffer == buffer.buffer) {
                flush();
                break;
            }
        b.buffer = buffer.buffer;
        buffers_.push_back(b);
    }
    return *this;
}

void Barriers::flush() {
    if (images_.empty() && buffers_.empty()) return;
    pipelineBarrier(cmd_, images_, buffers_);
    images_.clear();
    buffers_.clear();
}

void use(VkCommandBuffer cmd, const Image& image, const Use& next) {
    Barriers(cmd).use(image, next);
}

void use(VkCommandBuffer cmd, const Buffer& buffer, const Use& next) {
    Barriers(cmd).use(buffer, next);
}

SyncState visibleToAll(VkImageLayout layout) {
    return {layout, kAllStages, VK_ACCESS_2_NONE, kAllStages, kAllAccess, kAllStages};
}

void publish(VkCommandBuffer cmd, const Image& image, VkImageLayout layout) {
    Barriers(cmd).use(image, {kAllStages, kAllAccess, layout});
    image.sync = visibleToAll(layout);
}

void publish(VkCommandBuffer cmd, const Buffer& buffer) {
    Barriers(cmd).use(buffer, {kAllStages, kAllAccess});
    buffer.sync = visibleToAll();
}

} // namespace meridian::gfx
