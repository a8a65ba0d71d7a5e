// Device memory: a small allocator of our own. Each memory type gets 64 MiB blocks that are
// sub-allocated first-fit from a sorted free list (with alignment, neighbours merged on free);
// resources of 32 MiB or more, and those the driver asks to have their own memory, get a
// dedicated VkDeviceMemory. Host-visible memory is always host-coherent and persistently mapped.
// docs/gfx.md describes the policy. Not thread-safe: one thread records and allocates.
#pragma once

#include "gfx/vulkan.h"

#include <cstdint>
#include <optional>
#include <vector>

namespace meridian::gfx {

enum class MemoryUsage {
    GpuOnly,  // DEVICE_LOCAL; filled by copies or shaders
    Upload,   // HOST_VISIBLE | HOST_COHERENT, mapped; CPU writes, GPU reads (staging, constants)
    Readback, // HOST_VISIBLE | HOST_COHERENT, mapped, HOST_CACHED preferred; GPU writes, CPU reads
};

// One sub-allocation (or a dedicated allocation when block < 0).
struct Allocation {
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkDeviceSize offset = 0;
    VkDeviceSize size = 0;
    void* mapped = nullptr; // host address of `offset`, null for memory the CPU cannot see
    uint32_t memoryType = 0;
    int32_t block = -1; // index into Allocator::blocks; -1: dedicated
};

// First-fit allocator over one range [0, size): the part of a block that is pure arithmetic.
struct RangeAllocator {
    struct Range {
        VkDeviceSize offset;
        VkDeviceSize size;
    };
    VkDeviceSize size = 0;
    std::vector<Range> free; // sorted by offset, never adjacent (merged)
};

RangeAllocator makeRangeAllocator(VkDeviceSize size);
// The lowest offset with `alignment` (a power of two) where `size` bytes fit; nullopt if none.
std::optional<VkDeviceSize> rangeAllocate(RangeAllocator& ranges, VkDeviceSize size,
                                          VkDeviceSize alignment);
// Returns [offset, offset + size) to the free list; merges it with free neighbours.
void rangeFree(RangeAllocator& ranges, VkDeviceSize offset, VkDeviceSize size);
VkDeviceSize rangeFreeBytes(const RangeAllocator& ranges);

struct MemoryBlock {
    VkDeviceMemory memory = VK_NULL_HANDLE; // VK_NULL_HANDLE: an unused slot
    uint32_t memoryType = 0;
    bool linear = true; // buffers and linear images; optimal-tiling images use other blocks, so
                        // bufferImageGranularity never has to be honoured between neighbours
    void* mapped = nullptr;
    uint32_t liveAllocations = 0;
    RangeAllocator ranges;
};

struct AllocatorStats {
    uint32_t blocks = 0;
    uint32_t dedicated = 0;
    VkDeviceSize blockBytes = 0;     // reserved in blocks
    VkDeviceSize usedBytes = 0;      // handed out from blocks
    VkDeviceSize dedicatedBytes = 0; // in dedicated allocations
};

struct Allocator {
    VkDevice device = VK_NULL_HANDLE;
    VkPhysicalDeviceMemoryProperties properties{};
    VkDeviceSize blockSize = VkDeviceSize(64) << 20;
    VkDeviceSize dedicatedThreshold = VkDeviceSize(32) << 20; // at least this: own memory
    std::vector<MemoryBlock> blocks;
    uint32_t dedicatedCount = 0;
    VkDeviceSize dedicatedBytes = 0;
};

void initAllocator(Allocator& allocator, VkDevice device, VkPhysicalDevice physicalDevice);
// Frees every block. Allocations still live are a leak of the caller's: logged as a warning.
void destroyAllocator(Allocator& allocator);

// The index of a memory type in `typeBits` that has all `required` flags, preferring one that
// also has `preferred`; throws meridian::Error if there is none.
uint32_t findMemoryType(const VkPhysicalDeviceMemoryProperties& properties, uint32_t typeBits,
                        VkMemoryPropertyFlags required, VkMemoryPropertyFlags preferred);

// Memory for a resource with `requirements`. `linear`: a buffer (or linear image); false for an
// optimal-tiling image. `dedicated`: non-null when the driver prefers (or requires) the resource
// to have its own allocation; it is chained into VkMemoryAllocateInfo. Sizes of at least
// dedicatedThreshold are dedicated as well. Throws meridian::Error naming the Vulkan call that
// failed (vkAllocateMemory, vkMapMemory).
Allocation allocateMemory(Allocator& allocator, const VkMemoryRequirements& requirements,
                          MemoryUsage usage, bool linear,
                          const VkMemoryDedicatedAllocateInfo* dedicated = nullptr);
// Gives the memory back and clears `allocation`; a cleared allocation is ignored.
void freeMemory(Allocator& allocator, Allocation& allocation);

AllocatorStats allocatorStats(const Allocator& allocator);

} // namespace meridian::gfx
