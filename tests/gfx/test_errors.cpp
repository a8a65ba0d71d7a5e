// Errors: a failing Vulkan call becomes a meridian::Error naming the call and the result; bad
// shader files and names are reported by path; device selection honours MERIDIAN_DEVICE.
#include "gfx/gfx.h"
#include "gfx/testing.h"

#include "support/cli.h"

#include <gmock/gmock.h>

#include <fstream>

namespace meridian::gfx {
namespace {

using ::testing::HasSubstr;

class Errors : public testing::GpuTest {};

TEST_F(Errors, VkCheckNamesCallAndResult) {
    try {
        VK_CHECK(VkResult(VK_ERROR_OUT_OF_DEVICE_MEMORY));
        FAIL() << "no throw";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "VkResult failed: VK_ERROR_OUT_OF_DEVICE_MEMORY");
    }
    EXPECT_EQ(vkCheck(VK_TIMEOUT, "vkWaitForFences(d)"), VK_TIMEOUT); // status, not an error
    try {
        vkCheck(VK_ERROR_DEVICE_LOST, "vkQueueSubmit2(queue, 1, &submit, fence)");
        FAIL() << "no throw";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "vkQueueSubmit2 failed: VK_ERROR_DEVICE_LOST");
    }
}

TEST_F(Errors, FailedVulkanCallIsReportedByName) {
    Context& c = ctx();
    // No device renders to or stores into a BC1 image: vkGetPhysicalDeviceImageFormatProperties,
    // which createImage asks first, answers VK_ERROR_FORMAT_NOT_SUPPORTED.
    try {
        Image img = createImage(
            c, {ImageKind::Image2D, VK_FORMAT_BC1_RGB_UNORM_BLOCK, 64, 64, 1, 1, 1,
                VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_STORAGE_BIT, "bc1 target"});
        destroyImage(c, img);
        FAIL() << "a BC1 colour attachment was created";
    } catch (const Error& e) {
        EXPECT_THAT(e.what(), HasSubstr("createImage(bc1 target): "
                                        "vkGetPhysicalDeviceImageFormatProperties failed: "
                                        "VK_ERROR_FORMAT_NOT_SUPPORTED"));
    }
}

TEST_F(Errors, AbsurdSizesAreRefusedBeforeInvalidUsage) {
    Context& c = ctx();
    AllocatorStats before = allocatorStats(c.allocator);
    // Past maxBufferSize (4 GiB on lavapipe, more on GPUs; 2^62 is past all of them).
    EXPECT_THROW(
        {
            try {
                createBuffer(c, {VkDeviceSize(1) << 62, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                 MemoryUsage::GpuOnly, "absurd"});
            } catch (const Error& e) {
                EXPECT_THAT(e.what(), HasSubstr("createBuffer(absurd)"));
                EXPECT_THAT(e.what(), HasSubstr("maxBufferSize"));
                throw;
            }
        },
        Error);
    // Within maxBufferSize but larger than the memory heap (lavapipe: a 2 GiB heap, 4 GiB
    // buffers): refused by the allocator, never handed to vkAllocateMemory.
    VkDeviceSize largestHeap = 0;
    for (uint32_t i = 0; i < c.allocator.properties.memoryHeapCount; ++i)
        largestHeap = std::max(largestHeap, c.allocator.properties.memoryHeaps[i].size);
    VkPhysicalDeviceMaintenance4Properties m4{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_4_PROPERTIES};
    VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    props.pNext = &m4;
    vkGetPhysicalDeviceProperties2(c.physicalDevice, &props);
    if (largestHeap + 4096 <= m4.maxBufferSize) {
        try {
            Buffer b = createBuffer(c, {largestHeap + 4096, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT});
            destroyBuffer(c, b);
            ADD_FAILURE() << "a buffer larger than every heap was created";
        } catch (const Error& e) {
            EXPECT_THAT(e.what(), HasSubstr("memory heap"));
        }
    }
    AllocatorStats after = allocatorStats(c.allocator);
    EXPECT_EQ(after.dedicated, before.dedicated) << "a failed allocation left memory behind";
    EXPECT_EQ(after.usedBytes, before.usedBytes);
}

TEST_F(Errors, MissingAndBrokenShadersNameTheFile) {
    Context& c = ctx();
    try {
        loadShader(c, "no_such_shader.comp");
        FAIL() << "no throw";
    } catch (const Error& e) {
        EXPECT_THAT(e.what(), HasSubstr("no_such_shader.comp.spv"));
        EXPECT_THAT(e.what(), HasSubstr("not found"));
    }
    std::filesystem::path dir = test::testOutDir("gfx_broken_shader");
    {
        std::ofstream f(dir / "broken.comp.spv", std::ios::binary);
        f << "this is not SPIR-V at all, just text";
    }
    setenv("MERIDIAN_SHADER_DIR", dir.c_str(), 1);
    try {
        loadShader(c, "broken.comp");
        unsetenv("MERIDIAN_SHADER_DIR");
        FAIL() << "no throw";
    } catch (const Error& e) {
        EXPECT_THAT(e.what(), HasSubstr("broken.comp.spv"));
        EXPECT_THAT(e.what(), HasSubstr("not SPIR-V"));
    }
    unsetenv("MERIDIAN_SHADER_DIR");
    // A SPIR-V header followed by garbage: the reflection rejects it.
    std::vector<uint32_t> words = {0x07230203u, 0x00010600u, 0u, 100u, 0u, 0xdeadbeefu};
    EXPECT_THROW(createShader(c, words, "garbage"), Error);
}

TEST(DeviceChoice, PrefersGpusAndHonoursForcedName) {
    auto device = [](const char* name, VkPhysicalDeviceType type, VkDeviceSize memory) {
        DeviceInfo d;
        d.name = name;
        d.type = type;
        d.deviceLocalBytes = memory;
        d.suitable = true;
        return d;
    };
    std::vector<DeviceInfo> devices = {
        device("llvmpipe (LLVM 15.0.6, 256 bits)", VK_PHYSICAL_DEVICE_TYPE_CPU, 2ull << 30),
        device("Intel UHD 770", VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU, 4ull << 30),
        device("NVIDIA H100", VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU, 80ull << 30),
        device("Old GPU", VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU, 96ull << 30)};
    devices[3].suitable = false;
    devices[3].unsuitable = "Vulkan 1.1 (1.3 needed)";
    unsetenv("MERIDIAN_DEVICE");
    EXPECT_EQ(chooseDevice(devices).name, "NVIDIA H100");
    EXPECT_EQ(chooseDevice(devices, {.device = "LLVMPIPE"}).name, devices[0].name);
    EXPECT_EQ(chooseDevice({devices[0], devices[1]}).name, "Intel UHD 770");
    EXPECT_EQ(chooseDevice({devices[0]}).name, devices[0].name);
    setenv("MERIDIAN_DEVICE", "intel", 1);
    EXPECT_EQ(chooseDevice(devices).name, "Intel UHD 770");
    unsetenv("MERIDIAN_DEVICE");
    EXPECT_THROW(chooseDevice(devices, {.device = "radeon"}), Error);
    try {
        chooseDevice(devices, {.device = "old"});
        FAIL() << "no throw";
    } catch (const Error& e) {
        EXPECT_THAT(e.what(), HasSubstr("1.3 needed"));
    }
    EXPECT_THROW(chooseDevice({devices[3]}), Error);
    EXPECT_THROW(chooseDevice({}), Error);
}

TEST(DeviceChoice, ListsTheDevicesOfThisMachine) {
    std::vector<DeviceInfo> devices = listDevices();
    ASSERT_FALSE(devices.empty());
    DeviceInfo chosen = chooseDevice(devices);
    EXPECT_TRUE(chosen.suitable);
    EXPECT_FALSE(chosen.name.empty());
    EXPECT_GE(chosen.apiVersion, uint32_t(VK_API_VERSION_1_3));
    EXPECT_THAT(describeDefaultDevice(), HasSubstr(chosen.name));
}

TEST(ValidationLayer, CountsMessages) {
    // Deliberately invalid usage (a zero-sized buffer) must be counted, or the zero-message
    // checks of every other GPU test would prove nothing.
    ContextPtr owner = createContext({.validation = true});
    Context& c = *owner;
    EXPECT_EQ(validationMessageCount(c), 0u);
    VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = 0;
    info.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    VkBuffer buffer = VK_NULL_HANDLE;
    ::testing::internal::CaptureStderr(); // the layer's message is expected; keep the log quiet
    VkResult result = vkCreateBuffer(c.device, &info, nullptr, &buffer);
    ::testing::internal::GetCapturedStderr();
    if (result == VK_SUCCESS) vkDestroyBuffer(c.device, buffer, nullptr);
    EXPECT_GE(validationMessageCount(c), 1u);
    ASSERT_FALSE(validationMessages(c).empty());
    EXPECT_THAT(validationMessages(c)[0], HasSubstr("error"));
}

} // namespace
} // namespace meridian::gfx
