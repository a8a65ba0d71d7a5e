// Barriers that carry their state: every gfx::Image and gfx::Buffer records its last use
// (SyncState, resources.h), and use(cmd, resource, next) emits the synchronization2 barrier from
// that record to the next use. The call site still says, explicitly, how it is about to use the
// resource (stage, access, layout); it no longer says, or guesses, what the producer was.
//
//   gfx::use(cmd, gbuffer.position, gfx::sampled(VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT));
//   gfx::Barriers(cmd)                            // several uses, one vkCmdPipelineBarrier2
//       .use(ssao.ao, gfx::storageWrite(kCompute).discarding())
//       .use(atlas.irradiance, gfx::sampled(kCompute));
//
// Rules (docs/gfx.md, "Synchronization"):
//   - a write (or a layout change) waits for the last write and for every read since it;
//   - a read waits for the last write unless that write was already made visible to its stage
//     and access; reads after reads need no barrier;
//   - `discard` (the use overwrites everything) transitions from UNDEFINED, so the old contents
//     are dropped, but still waits for the earlier uses (write-after-read across frames).
// A resource handled with use() must not also be handled with the raw barriers of commands.h:
// the record would no longer describe it. The record follows recording order; command buffers are
// submitted in the order they were recorded.
#pragma once

#include "gfx/resources.h"

#include <vector>

namespace meridian::gfx {

// How a command is about to use a resource.
struct Use {
    VkPipelineStageFlags2 stage = VK_PIPELINE_STAGE_2_NONE;
    VkAccessFlags2 access = VK_ACCESS_2_NONE;
    VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED; // images: the layout it needs
    bool discard = false; // overwrites everything: the old contents need not be kept
    // The same use, with the old contents dropped (a target rewritten from scratch).
    constexpr Use discarding() const {
        Use u = *this;
        u.discard = true;
        return u;
    }
};

// The common uses. `stages`: the shader stages that access it.
constexpr Use sampled(VkPipelineStageFlags2 stages,
                      VkImageLayout layout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL) {
    return {stages, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, layout};
}
constexpr Use storageRead(VkPipelineStageFlags2 stages) {
    return {stages, VK_ACCESS_2_SHADER_STORAGE_READ_BIT, VK_IMAGE_LAYOUT_GENERAL};
}
constexpr Use storageWrite(VkPipelineStageFlags2 stages) {
    return {stages, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_IMAGE_LAYOUT_GENERAL};
}
constexpr Use storageReadWrite(VkPipelineStageFlags2 stages) {
    return {stages, VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
            VK_IMAGE_LAYOUT_GENERAL};
}
constexpr Use uniformRead(VkPipelineStageFlags2 stages) {
    return {stages, VK_ACCESS_2_UNIFORM_READ_BIT};
}
// A colour attachment written (and read, with blending or LOAD_OP_LOAD).
constexpr Use colorAttachment(bool blendOrLoad = false) {
    return {VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
            VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT |
                (blendOrLoad ? VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT : VK_ACCESS_2_NONE),
            VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
}
// A depth attachment tested and written (a store op STORE writes it even with depth writes off).
constexpr Use depthAttachment() {
    return {VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT |
                VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
            VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT |
                VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
            VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL};
}
// Copies, clears, fills and updates (TRANSFER covers COPY and CLEAR).
constexpr Use transferWrite(VkImageLayout layout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL) {
    return {VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, layout};
}
constexpr Use transferRead(VkImageLayout layout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL) {
    return {VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_READ_BIT, layout};
}
constexpr Use indirectRead() {
    return {VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT, VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT};
}
constexpr Use hostRead() {
    return {VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT};
}
// Several uses at once (their accesses and stages combined), e.g. an indirect-argument buffer
// that a compute shader also reads.
constexpr Use operator|(const Use& a, const Use& b) {
    return {a.stage | b.stage, a.access | b.access,
            a.layout != VK_IMAGE_LAYOUT_UNDEFINED ? a.layout : b.layout, a.discard && b.discard};
}

// Collects the barriers of several uses and issues them as one vkCmdPipelineBarrier2 (on flush()
// or destruction). Each use() updates the resource's record at once.
class Barriers {
  public:
    explicit Barriers(VkCommandBuffer cmd) : cmd_(cmd) {}
    ~Barriers() { flush(); }
    Barriers(const Barriers&) = delete;
    Barriers& operator=(const Barriers&) = delete;
    Barriers& use(const Image& image, const Use& next);
    Barriers& use(const Buffer& buffer, const Use& next);
    void flush();

  private:
    VkCommandBuffer cmd_;
    std::vector<VkImageMemoryBarrier2> images_;
    std::vector<VkBufferMemoryBarrier2> buffers_;
};

// One use: the barrier it needs (if any), recorded now.
void use(VkCommandBuffer cmd, const Image& image, const Use& next);
void use(VkCommandBuffer cmd, const Buffer& buffer, const Use& next);

// Makes the last write visible to every later access on the queue, leaving the image in `layout`
// (the end of the blocking helpers of transfer.h: they cannot know the next use, and resources
// uploaded once, such as textures, are bound without a use() of their own).
void publish(VkCommandBuffer cmd, const Image& image, VkImageLayout layout);
void publish(VkCommandBuffer cmd, const Buffer& buffer);
// The record publish() leaves: visible to everything, and a later write waits on everything.
SyncState visibleToAll(VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED);

// The barrier use() would emit for `next` and the record after it, without recording anything
// (for tests of the rules). Returns false when no barrier is needed.
bool planImageUse(SyncState& state, const Use& next, VkImageMemoryBarrier2& out);
bool planBufferUse(SyncState& state, const Use& next, VkBufferMemoryBarrier2& out);

} // namespace meridian::gfx
