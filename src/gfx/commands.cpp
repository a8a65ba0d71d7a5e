// Command buffers, barriers and dynamic rendering (commands.h).
#include "gfx/commands.h"

#include "core/error.h"

#include <vector>

namespace meridian::gfx {

void submitOnce(Context& ctx, const std::function<void(VkCommandBuffer)>& record) {
    VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    alloc.commandPool = ctx.commandPool;
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = 1;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VK_CHECK(vkAllocateCommandBuffers(ctx.device, &alloc, &cmd));
    VkFence fence = VK_NULL_HANDLE;
    try {
        VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
        begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
        VK_CHECK(vkBeginCommandBuffer(cmd, &begin));
        record(cmd);
        VK_CHECK(vkEndCommandBuffer(cmd));
        VkFenceCreateInfo fenceInfo{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        VK_CHECK(vkCreateFence(ctx.device, &fenceInfo, nullptr, &fence));
        VkCommandBufferSubmitInfo cmdInfo{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
        cmdInfo.commandBuffer = cmd;
        VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
        submit.commandBufferInfoCount = 1;
        submit.pCommandBufferInfos = &cmdInfo;
        VK_CHECK(vkQueueSubmit2(ctx.queue, 1, &submit, fence));
        VK_CHECK(vkWaitForFences(ctx.device, 1, &fence, VK_TRUE, UINT64_MAX));
    } catch (...) {
        if (fence) {
            // The submission (if it happened) must finish before its command buffer is freed.
            vkQueueWaitIdle(ctx.queue);
            vkDestroyFence(ctx.device, fence, nullptr);
        }
        vkFreeCommandBuffers(ctx.device, ctx.commandPool, 1, &cmd);
        throw;
    }
    vkDestroyFence(ctx.device, fence, nullptr);
    vkFreeCommandBuffers(ctx.device, ctx.commandPool, 1, &cmd);
}

Frame createFrame(Context& ctx) {
    Frame frame;
    VkCommandPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    poolInfo.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
    poolInfo.queueFamilyIndex = ctx.queueFamily;
    VK_CHECK(vkCreateCommandPool(ctx.device, &poolInfo, nullptr, &frame.pool));
    try {
        VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
        alloc.commandPool = frame.pool;
        alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        alloc.commandBufferCount = 1;
        VK_CHECK(vkAllocateCommandBuffers(ctx.device, &alloc, &frame.cmd));
        VkFenceCreateInfo fenceInfo{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        VK_CHECK(vkCreateFence(ctx.device, &fenceInfo, nullptr, &frame.fence));
    } catch (...) {
        destroyFrame(ctx, frame);
        throw;
    }
    return frame;
}

void destroyFrame(Context& ctx, Frame& frame) {
    if (frame.fence) {
        waitFrame(ctx, frame);
        vkDestroyFence(ctx.device, frame.fence, nullptr);
    }
    if (frame.pool) vkDestroyCommandPool(ctx.device, frame.pool, nullptr);
    frame = {};
}

void waitFrame(Context& ctx, Frame& frame) {
    if (!frame.submitted) return;
    VK_CHECK(vkWaitForFences(ctx.device, 1, &frame.fence, VK_TRUE, UINT64_MAX));
    frame.submitted = false;
}

VkCommandBuffer beginFrame(Context& ctx, Frame& frame) {
    waitFrame(ctx, frame);
    VK_CHECK(vkResetFences(ctx.device, 1, &frame.fence));
    VK_CHECK(vkResetCommandPool(ctx.device, frame.pool, 0));
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(frame.cmd, &begin));
    return frame.cmd;
}

void submitFrame(Context& ctx, Frame& frame, std::span<const VkSemaphoreSubmitInfo> wait,
                 std::span<const VkSemaphoreSubmitInfo> signal) {
    VK_CHECK(vkEndCommandBuffer(frame.cmd));
    VkCommandBufferSubmitInfo cmdInfo{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
    cmdInfo.commandBuffer = frame.cmd;
    VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
    submit.waitSemaphoreInfoCount = uint32_t(wait.size());
    submit.pWaitSemaphoreInfos = wait.data();
    submit.commandBufferInfoCount = 1;
    submit.pCommandBufferInfos = &cmdInfo;
    submit.signalSemaphoreInfoCount = uint32_t(signal.size());
    submit.pSignalSemaphoreInfos = signal.data();
    VK_CHECK(vkQueueSubmit2(ctx.queue, 1, &submit, frame.fence));
    frame.submitted = true;
}

VkImageMemoryBarrier2 imageBarrier(VkImage image, VkPipelineStageFlags2 srcStage,
                                   VkAccessFlags2 srcAccess, VkImageLayout oldLayout,
                                   VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess,
                                   VkImageLayout newLayout, VkImageAspectFlags aspect,
                                   uint32_t baseMip, uint32_t mipCount, uint32_t baseLayer,
                                   uint32_t layerCount) {
    VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
    b.srcStageMask = srcStage;
    b.srcAccessMask = srcAccess;
    b.dstStageMask = dstStage;
    b.dstAccessMask = dstAccess;
    b.oldLayout = oldLayout;
    b.newLayout = newLayout;
    b.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = image;
    b.subresourceRange = {aspect, baseMip, mipCount, baseLayer, layerCount};
    return b;
}

VkImageMemoryBarrier2 imageBarrier(const Image& image, VkPipelineStageFlags2 srcStage,
                                   VkAccessFlags2 srcAccess, VkImageLayout oldLayout,
                                   VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess,
                                   VkImageLayout newLayout) {
    return imageBarrier(image.image, srcStage, srcAccess, oldLayout, dstStage, dstAccess, newLayout,
                        image.aspect);
}

VkBufferMemoryBarrier2 bufferBarrier(VkBuffer buffer, VkPipelineStageFlags2 srcStage,
                                     VkAccessFlags2 srcAccess, VkPipelineStageFlags2 dstStage,
                                     VkAccessFlags2 dstAccess, VkDeviceSize offset,
                                     VkDeviceSize size) {
    VkBufferMemoryBarrier2 b{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER_2};
    b.srcStageMask = srcStage;
    b.srcAccessMask = srcAccess;
    b.dstStageMask = dstStage;
    b.dstAccessMask = dstAccess;
    b.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.buffer = buffer;
    b.offset = offset;
    b.size = size;
    return b;
}

VkMemoryBarrier2 memoryBarrier(VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                               VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess) {
    VkMemoryBarrier2 b{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
    b.srcStageMask = srcStage;
    b.srcAccessMask = srcAccess;
    b.dstStageMask = dstStage;
    b.dstAccessMask = dstAccess;
    return b;
}

void pipelineBarrier(VkCommandBuffer cmd, std::span<const VkImageMemoryBarrier2> images,
                     std::span<const VkBufferMemoryBarrier2> buffers,
                     std::span<const VkMemoryBarrier2> memory) {
    VkDependencyInfo info{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    info.memoryBarrierCount = uint32_t(memory.size());
    info.pMemoryBarriers = memory.data();
    info.bufferMemoryBarrierCount = uint32_t(buffers.size());
    info.pBufferMemoryBarriers = buffers.data();
    info.imageMemoryBarrierCount = uint32_t(images.size());
    info.pImageMemoryBarriers = images.data();
    vkCmdPipelineBarrier2(cmd, &info);
}

void pipelineBarrier(VkCommandBuffer cmd, std::initializer_list<VkImageMemoryBarrier2> images) {
    pipelineBarrier(cmd, std::span<const VkImageMemoryBarrier2>(images.begin(), images.size()));
}

void pipelineBarrier(VkCommandBuffer cmd, const VkImageMemoryBarrier2& image) {
    pipelineBarrier(cmd, std::span<const VkImageMemoryBarrier2>(&image, 1));
}

void pipelineBarrier(VkCommandBuffer cmd, const VkBufferMemoryBarrier2& buffer) {
    pipelineBarrier(cmd, {}, std::span<const VkBufferMemoryBarrier2>(&buffer, 1));
}

void pipelineBarrier(VkCommandBuffer cmd, const VkMemoryBarrier2& memory) {
    pipelineBarrier(cmd, {}, {}, std::span<const VkMemoryBarrier2>(&memory, 1));
}

void setViewportScissor(VkCommandBuffer cmd, VkExtent2D extent) {
    VkViewport viewport{0.0f, 0.0f, float(extent.width), float(extent.height), 0.0f, 1.0f};
    VkRect2D scissor{{0, 0}, extent};
    vkCmdSetViewport(cmd, 0, 1, &viewport);
    vkCmdSetScissor(cmd, 0, 1, &scissor);
}

void beginRendering(VkCommandBuffer cmd, VkExtent2D extent, std::span<const ColorTarget> colors,
                    const DepthTarget& depth, uint32_t layers) {
    std::vector<VkRenderingAttachmentInfo> attachments;
    for (const ColorTarget& c : colors) {
        VkRenderingAttachmentInfo a{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        a.imageView = c.view;
        a.imageLayout = c.layout;
        a.loadOp = c.load;
        a.storeOp = c.store;
        a.clearValue.color = c.clear;
        attachments.push_back(a);
    }
    VkRenderingAttachmentInfo depthInfo{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    depthInfo.imageView = depth.view;
    depthInfo.imageLayout = depth.layout;
    depthInfo.loadOp = depth.load;
    depthInfo.storeOp = depth.store;
    depthInfo.clearValue.depthStencil = {depth.clear, 0};
    VkRenderingInfo info{VK_STRUCTURE_TYPE_RENDERING_INFO};
    info.renderArea = {{0, 0}, extent};
    info.layerCount = layers;
    info.colorAttachmentCount = uint32_t(attachments.size());
    info.pColorAttachments = attachments.data();
    info.pDepthAttachment = depth.view ? &depthInfo : nullptr;
    vkCmdBeginRendering(cmd, &info);
    setViewportScissor(cmd, extent);
}

void beginRendering(VkCommandBuffer cmd, VkExtent2D extent,
                    std::initializer_list<ColorTarget> colors, const DepthTarget& depth,
                    uint32_t layers) {
    beginRendering(cmd, extent, std::span<const ColorTarget>(colors.begin(), colors.size()), depth,
                   layers);
}

void endRendering(VkCommandBuffer cmd) {
    vkCmdEndRendering(cmd);
}

} // namespace meridian::gfx
