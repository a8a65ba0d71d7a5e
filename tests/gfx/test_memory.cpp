// The allocator: first-fit ranges with alignment and merging (pure arithmetic), and block
// sub-allocation on the device.
#include "gfx/gfx.h"
#include "gfx/testing.h"

#include <random>

namespace meridian::gfx {
namespace {

TEST(RangeAllocator, FirstFitWithAlignment) {
    RangeAllocator r = makeRangeAllocator(1024);
    EXPECT_EQ(rangeAllocate(r, 100, 1), VkDeviceSize(0));
    EXPECT_EQ(rangeAllocate(r, 10, 256), VkDeviceSize(256)); // padding [100, 256) stays free
    EXPECT_EQ(rangeAllocate(r, 100, 4), VkDeviceSize(100));  // first fit goes into the padding
    EXPECT_EQ(rangeFreeBytes(r), 1024u - 210u);
    EXPECT_FALSE(rangeAllocate(r, 2000, 1).has_value());
    EXPECT_FALSE(rangeAllocate(r, 0, 1).has_value());
}

TEST(RangeAllocator, FreeMergesNeighbours) {
    RangeAllocator r = makeRangeAllocator(300);
    auto a = rangeAllocate(r, 100, 1), b = rangeAllocate(r, 100, 1), c = rangeAllocate(r, 100, 1);
    ASSERT_TRUE(a && b && c);
    EXPECT_TRUE(r.free.empty());
    rangeFree(r, *a, 100);
    rangeFree(r, *c, 100);
    EXPECT_EQ(r.free.size(), 2u);
    EXPECT_FALSE(rangeAllocate(r, 150, 1).has_value()); // fragmented
    rangeFree(r, *b, 100);
    ASSERT_EQ(r.free.size(), 1u);
    EXPECT_EQ(r.free[0].offset, 0u);
    EXPECT_EQ(r.free[0].size, 300u);
    EXPECT_THROW(rangeFree(r, 50, 10), Error); // double free
}

TEST(RangeAllocator, RandomAllocationsNeverOverlap) {
    RangeAllocator r = makeRangeAllocator(1 << 20);
    std::mt19937 rng(7);
    struct Live {
        VkDeviceSize offset, size;
    };
    std::vector<Live> live;
    for (int step = 0; step < 5000; ++step) {
        if (!live.empty() && rng() % 3 == 0) {
            size_t i = rng() % live.size();
            rangeFree(r, live[i].offset, live[i].size);
            live.erase(live.begin() + i);
            continue;
        }
        VkDeviceSize size = 1 + rng() % 4000, align = VkDeviceSize(1) << (rng() % 9);
        auto offset = rangeAllocate(r, size, align);
        if (!offset) continue;
        EXPECT_EQ(*offset % align, 0u);
        for (const Live& l : live)
            ASSERT_TRUE(*offset + size <= l.offset || l.offset + l.size <= *offset);
        live.push_back({*offset, size});
    }
    for (const Live& l : live) rangeFree(r, l.offset, l.size);
    ASSERT_EQ(r.free.size(), 1u);
    EXPECT_EQ(r.free[0].size, VkDeviceSize(1) << 20);
}

class Memory : public testing::GpuTest {};

TEST_F(Memory, SmallBuffersShareABlockLargeOnesAreDedicated) {
    Context& c = ctx();
    AllocatorStats before = allocatorStats(c.allocator);
    std::vector<Buffer> small;
    for (int i = 0; i < 20; ++i)
        small.push_back(createBuffer(c, {4096, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT}));
    AllocatorStats mid = allocatorStats(c.allocator);
    EXPECT_LE(mid.blocks, before.blocks + 1) << "20 small buffers need at most one new block";
    for (size_t i = 1; i < small.size(); ++i) {
        if (small[i].allocation.memory == small[0].allocation.memory) {
            EXPECT_NE(small[i].allocation.offset, small[0].allocation.offset);
        }
    }
    Buffer big =
        createBuffer(c, {c.allocator.dedicatedThreshold, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT});
    EXPECT_EQ(big.allocation.block, -1);
    EXPECT_EQ(allocatorStats(c.allocator).dedicated, before.dedicated + 1);
    destroyBuffer(c, big);
    for (Buffer& b : small) destroyBuffer(c, b);
    AllocatorStats after = allocatorStats(c.allocator);
    EXPECT_EQ(after.usedBytes, before.usedBytes);
    EXPECT_EQ(after.dedicated, before.dedicated);
}

TEST_F(Memory, MappedBufferUploadAndReadBack) {
    Context& c = ctx();
    std::vector<uint32_t> values(1000);
    for (uint32_t i = 0; i < values.size(); ++i) values[i] = i * i;
    for (MemoryUsage usage : {MemoryUsage::GpuOnly, MemoryUsage::Upload, MemoryUsage::Readback}) {
        Buffer b = createBuffer(c, {values.size() * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, usage});
        if (usage != MemoryUsage::GpuOnly) {
            EXPECT_NE(b.data, nullptr);
        }
        uploadBuffer(c, b, std::span<const uint32_t>(values));
        EXPECT_EQ(readBufferAs<uint32_t>(c, b), values);
        std::vector<uint8_t> part = readBuffer(c, b, 8, 8);
        uint32_t v[2];
        std::memcpy(v, part.data(), 8);
        EXPECT_EQ(v[0], 4u);
        EXPECT_EQ(v[1], 9u);
        EXPECT_THROW(uploadBuffer(c, b, values.data(), 8, values.size() * 4), Error);
        destroyBuffer(c, b);
    }
}

} // namespace
} // namespace meridian::gfx
