// Command recording: one-shot submissions, a per-frame command context, sync2 barriers, and
// dynamic-rendering helpers.
//
// Synchronization policy: this layer never synchronizes for you. Every barrier is written at its
// call site with imageBarrier()/bufferBarrier() naming the source and destination stage, access
// and (for images) layout; a comment says why where it is not obvious. The only exceptions are
// the blocking helpers of transfer.h, which wait for the device and leave their resources in the
// layouts they document.
#pragma once

#include "gfx/resources.h"

#include <functional>
#include <initializer_list>
#include <span>

namespace meridian::gfx {

// Records `record` into a fresh command buffer, submits it to the queue and waits for it.
void submitOnce(Context& ctx, const std::function<void(VkCommandBuffer)>& record);

// A command buffer with its own pool and fence, reused frame after frame.
struct Frame {
    VkCommandPool pool = VK_NULL_HANDLE;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE; // signalled when the last submission finished
    bool submitted = false;
};
Frame createFrame(Context& ctx);
void destroyFrame(Context& ctx, Frame& frame); // waits for it first
// Waits for the previous submission of this frame, resets its pool and begins recording.
VkCommandBuffer beginFrame(Context& ctx, Frame& frame);
// Ends recording and submits. Semaphores are optional (a windowed viewer passes its own).
void submitFrame(Context& ctx, Frame& frame, std::span<const VkSemaphoreSubmitInfo> wait = {},
                 std::span<const VkSemaphoreSubmitInfo> signal = {});
// Blocks until the last submission of the frame has finished (no-op if none is pending).
void waitFrame(Context& ctx, Frame& frame);

// --- barriers (synchronization2) ---

VkImageMemoryBarrier2
imageBarrier(VkImage image, VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
             VkImageLayout oldLayout, VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess,
             VkImageLayout newLayout, VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT,
             uint32_t baseMip = 0, uint32_t mipCount = VK_REMAINING_MIP_LEVELS,
             uint32_t baseLayer = 0, uint32_t layerCount = VK_REMAINING_ARRAY_LAYERS);
// The same for all mips and layers of `image`, with its aspect.
VkImageMemoryBarrier2 imageBarrier(const Image& image, VkPipelineStageFlags2 srcStage,
                                   VkAccessFlags2 srcAccess, VkImageLayout oldLayout,
                                   VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess,
                                   VkImageLayout newLayout);
VkBufferMemoryBarrier2 bufferBarrier(VkBuffer buffer, VkPipelineStageFlags2 srcStage,
                                     VkAccessFlags2 srcAccess, VkPipelineStageFlags2 dstStage,
                                     VkAccessFlags2 dstAccess, VkDeviceSize offset = 0,
                                     VkDeviceSize size = VK_WHOLE_SIZE);
VkMemoryBarrier2 memoryBarrier(VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                               VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess);

// One vkCmdPipelineBarrier2 with all of them.
void pipelineBarrier(VkCommandBuffer cmd, std::span<const VkImageMemoryBarrier2> images,
                     std::span<const VkBufferMemoryBarrier2> buffers = {},
                     std::span<const VkMemoryBarrier2> memory = {});
void pipelineBarrier(VkCommandBuffer cmd, std::initializer_list<VkImageMemoryBarrier2> images);
void pipelineBarrier(VkCommandBuffer cmd, const VkImageMemoryBarrier2& image);
void pipelineBarrier(VkCommandBuffer cmd, const VkBufferMemoryBarrier2& buffer);
void pipelineBarrier(VkCommandBuffer cmd, const VkMemoryBarrier2& memory);

// --- dynamic rendering ---

struct ColorTarget {
    VkImageView view = VK_NULL_HANDLE;
    VkAttachmentLoadOp load = VK_ATTACHMENT_LOAD_OP_CLEAR;
    VkClearColorValue clear{{0.0f, 0.0f, 0.0f, 0.0f}};
    VkAttachmentStoreOp store = VK_ATTACHMENT_STORE_OP_STORE;
    VkImageLayout layout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
};
struct DepthTarget {
    VkImageView view = VK_NULL_HANDLE; // null: no depth attachment
    VkAttachmentLoadOp load = VK_ATTACHMENT_LOAD_OP_CLEAR;
    float clear = 1.0f;
    VkAttachmentStoreOp store = VK_ATTACHMENT_STORE_OP_STORE;
    VkImageLayout layout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
};

// vkCmdBeginRendering over (0,0)-extent, and sets the viewport and scissor to the whole extent.
// The viewport is Vulkan's own: y down in framebuffer space, depth 0..1 (no flip).
void beginRendering(VkCommandBuffer cmd, VkExtent2D extent, std::span<const ColorTarget> colors,
                    const DepthTarget& depth = {}, uint32_t layers = 1);
void beginRendering(VkCommandBuffer cmd, VkExtent2D extent,
                    std::initializer_list<ColorTarget> colors, const DepthTarget& depth = {},
                    uint32_t layers = 1);
void endRendering(VkCommandBuffer cmd);
void setViewportScissor(VkCommandBuffer cmd, VkExtent2D extent);

} // namespace meridian::gfx
