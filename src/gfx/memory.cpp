// The block allocator described in memory.h and docs/gfx.md.
#include "gfx/memory.h"

#include "core/error.h"
#include "core/log.h"

#include <algorithm>

namespace meridian::gfx {

RangeAllocator makeRangeAllocator(VkDeviceSize size) {
    RangeAllocator ranges;
    ranges.size = size;
    if (size > 0) ranges.free.push_back({0, size});
    return ranges;
}

std::optional<VkDeviceSize> rangeAllocate(RangeAllocator& ranges, VkDeviceSize size,
                                          VkDeviceSize alignment) {
    if (size == 0) return std::nullopt;
    if (alignment == 0) alignment = 1;
    for (size_t i = 0; i < ranges.free.size(); ++i) {
        RangeAllocator::Range r = ranges.free[i];
        VkDeviceSize start = (r.offset + alignment - 1) & ~(alignment - 1);
        VkDeviceSize end = start + size;
        if (end > r.offset + r.size || end < start) continue;
        // Split the free range into the padding before `start` and the rest after `end`.
        std::vector<RangeAllocator::Range> pieces;
        if (start > r.offset) pieces.push_back({r.offset, start - r.offset});
        if (end < r.offset + r.size) pieces.push_back({end, r.offset + r.size - end});
        ranges.free.erase(ranges.free.begin() + i);
        ranges.free.insert(ranges.free.begin() + i, pieces.begin(), pieces.end());
        return start;
    }
    return std::nullopt;
}

void rangeFree(RangeAllocator& ranges, VkDeviceSize offset, VkDeviceSize size) {
    if (size == 0) return;
    auto it = std::lower_bound(
        ranges.free.begin(), ranges.free.end(), offset,
        [](const RangeAllocator::Range& r, VkDeviceSize value) { return r.offset < value; });
    if (it != ranges.free.end() && offset + size > it->offset)
        fail("rangeFree: [{}, {}) overlaps the free range at {}", offset, offset + size,
             it->offset);
    if (it != ranges.free.begin() && std::prev(it)->offset + std::prev(it)->size > offset)
        fail("rangeFree: [{}, {}) overlaps a free range (double free)", offset, offset + size);
    it = ranges.free.insert(it, {offset, size});
    // Merge with the next range, then with the previous one.
    auto next = std::next(it);
    if (next != ranges.free.end() && it->offset + it->size == next->offset) {
        it->size += next->size;
        ranges.free.erase(next);
    }
    if (it != ranges.free.begin()) {
        auto prev = std::prev(it);
        if (prev->offset + prev->size == it->offset) {
            prev->size += it->size;
            ranges.free.erase(it);
        }
    }
}

VkDeviceSize rangeFreeBytes(const RangeAllocator& ranges) {
    VkDeviceSize total = 0;
    for (const auto& r : ranges.free) total += r.size;
    return total;
}

void initAllocator(Allocator& allocator, VkDevice device, VkPhysicalDevice physicalDevice) {
    allocator.device = device;
    vkGetPhysicalDeviceMemoryProperties(physicalDevice, &allocator.properties);
}

void destroyAllocator(Allocator& allocator) {
    uint32_t live = allocator.dedicatedCount;
    for (MemoryBlock& block : allocator.blocks) {
        if (block.memory == VK_NULL_HANDLE) continue;
        live += block.liveAllocations;
        vkFreeMemory(allocator.device, block.memory, nullptr);
    }
    if (live > 0) logWarn("gfx: {} device memory allocations were never freed", live);
    allocator.blocks.clear();
    allocator.dedicatedCount = 0;
    allocator.dedicatedBytes = 0;
}

uint32_t findMemoryType(const VkPhysicalDeviceMemoryProperties& properties, uint32_t typeBits,
                        VkMemoryPropertyFlags required, VkMemoryPropertyFlags preferred) {
    int fallback = -1;
    for (uint32_t i = 0; i < properties.memoryTypeCount; ++i) {
        if (!(typeBits & (1u << i))) continue;
        VkMemoryPropertyFlags flags = properties.memoryTypes[i].propertyFlags;
        if ((flags & required) != required) continue;
        if ((flags & preferred) == preferred) return i;
        if (fallback < 0) fallback = int(i);
    }
    if (fallback < 0)
        fail("gfx: no memory type has flags {:#x} (allowed types {:#x})", uint32_t(required),
             typeBits);
    return uint32_t(fallback);
}

namespace {

void usageFlags(MemoryUsage usage, VkMemoryPropertyFlags& required,
                VkMemoryPropertyFlags& preferred) {
    switch (usage) {
    case MemoryUsage::GpuOnly:
        required = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
        preferred = 0;
        break;
    case MemoryUsage::Upload:
        // Device-local and host-visible (resizable BAR, UMA, lavapipe) is best for uploads.
        required = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
        preferred = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
        break;
    case MemoryUsage::Readback:
        // Uncached reads are very slow on the CPU; cached memory is what read-back wants.
        required = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
        preferred = VK_MEMORY_PROPERTY_HOST_CACHED_BIT;
        break;
    }
}

VkDeviceMemory allocateDeviceMemory(Allocator& allocator, VkDeviceSize size, uint32_t type,
                                    const VkMemoryDedicatedAllocateInfo* dedicated, void** mapped) {
    // More than the heap holds is invalid usage in vkAllocateMemory, not an error code.
    uint32_t heap = allocator.properties.memoryTypes[type].heapIndex;
    VkDeviceSize heapSize = allocator.properties.memoryHeaps[heap].size;
    if (size > heapSize)
        fail("gfx: cannot allocate {} bytes of device memory: memory heap {} holds {} bytes", size,
             heap, heapSize);
    VkMemoryAllocateInfo info{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    info.pNext = dedicated;
    info.allocationSize = size;
    info.memoryTypeIndex = type;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VK_CHECK(vkAllocateMemory(allocator.device, &info, nullptr, &memory));
    *mapped = nullptr;
    if (allocator.properties.memoryTypes[type].propertyFlags &
        VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) {
        VkResult result = vkMapMemory(allocator.device, memory, 0, VK_WHOLE_SIZE, 0, mapped);
        if (result != VK_SUCCESS) {
            vkFreeMemory(allocator.device, memory, nullptr);
            vkFail("vkMapMemory", result);
        }
    }
    return memory;
}

} // namespace

Allocation allocateMemory(Allocator& allocator, const VkMemoryRequirements& requirements,
                          MemoryUsage usage, bool linear,
                          const VkMemoryDedicatedAllocateInfo* dedicated) {
    VkMemoryPropertyFlags required = 0, preferred = 0;
    usageFlags(usage, required, preferred);
    uint32_t type =
        findMemoryType(allocator.properties, requirements.memoryTypeBits, required, preferred);
    Allocation a;
    a.memoryType = type;
    a.size = requirements.size;

    if (dedicated || requirements.size >= allocator.dedicatedThreshold) {
        a.memory = allocateDeviceMemory(allocator, requirements.size, type, dedicated, &a.mapped);
        a.offset = 0;
        a.block = -1;
        allocator.dedicatedCount++;
        allocator.dedicatedBytes += requirements.size;
        return a;
    }

    auto place = [&](int32_t index) -> bool {
        MemoryBlock& block = allocator.blocks[size_t(index)];
        if (block.memory == VK_NULL_HANDLE || block.memoryType != type || block.linear != linear)
            return false;
        auto offset = rangeAllocate(block.ranges, requirements.size, requirements.alignment);
        if (!offset) return false;
        a.memory = block.memory;
        a.offset = *offset;
        a.block = index;
        a.mapped = block.mapped ? static_cast<char*>(block.mapped) + *offset : nullptr;
        block.liveAllocations++;
        return true;
    };
    for (size_t i = 0; i < allocator.blocks.size(); ++i)
        if (place(int32_t(i))) return a;

    // No room: a new block, in a free slot if there is one.
    MemoryBlock block;
    block.memoryType = type;
    block.linear = linear;
    block.memory =
        allocateDeviceMemory(allocator, allocator.blockSize, type, nullptr, &block.mapped);
    block.ranges = makeRangeAllocator(allocator.blockSize);
    int32_t index = -1;
    for (size_t i = 0; i < allocator.blocks.size(); ++i)
        if (allocator.blocks[i].memory == VK_NULL_HANDLE) index = int32_t(i);
    if (index < 0) {
        allocator.blocks.push_back(std::move(block));
        index = int32_t(allocator.blocks.size() - 1);
    } else {
        allocator.blocks[size_t(index)] = std::move(block);
    }
    if (!place(index)) fail("gfx: {} bytes do not fit a fresh memory block", requirements.size);
    return a;
}

void freeMemory(Allocator& allocator, Allocation& allocation) {
    if (allocation.memory == VK_NULL_HANDLE) return;
    if (allocation.block < 0) {
        vkFreeMemory(allocator.device, allocation.memory, nullptr);
        allocator.dedicatedCount--;
        allocator.dedicatedBytes -= allocation.size;
        allocation = {};
        return;
    }
    MemoryBlock& block = allocator.blocks.at(size_t(allocation.block));
    rangeFree(block.ranges, allocation.offset, allocation.size);
    block.liveAllocations--;
    if (block.liveAllocations == 0) {
        // Keep one empty block per memory type and kind, so that a staging buffer made and
        // freed per upload does not allocate 64 MiB each time; free any further empty ones.
        bool otherEmpty = false;
        for (const MemoryBlock& other : allocator.blocks)
            if (&other != &block && other.memory != VK_NULL_HANDLE &&
                other.memoryType == block.memoryType && other.linear == block.linear &&
                other.liveAllocations == 0)
                otherEmpty = true;
        if (otherEmpty) {
            vkFreeMemory(allocator.device, block.memory, nullptr);
            block = {};
        }
    }
    allocation = {};
}

AllocatorStats allocatorStats(const Allocator& allocator) {
    AllocatorStats stats;
    for (const MemoryBlock& block : allocator.blocks) {
        if (block.memory == VK_NULL_HANDLE) continue;
        stats.blocks++;
        stats.blockBytes += block.ranges.size;
        stats.usedBytes += block.ranges.size - rangeFreeBytes(block.ranges);
    }
    stats.dedicated = allocator.dedicatedCount;
    stats.dedicatedBytes = allocator.dedicatedBytes;
    return stats;
}

} // namespace meridian::gfx
