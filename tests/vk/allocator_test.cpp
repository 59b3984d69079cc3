// The device-memory allocator: sub-allocation, alignment, coalescing, dedicated blocks.
#include <gtest/gtest.h>

#include "engine/vk/allocator.hpp"
#include "engine/vk/resources.hpp"
#include "gpu_fixture.hpp"

namespace eng::test {
namespace {

class Allocator : public GpuTest {};

TEST_F(Allocator, SubAllocatesAlignedAndCoalescesOnFree) {
    vk::Allocator allocator(context().physical_device(), context().device(), 1 << 20);
    VkMemoryRequirements req{1000, 256, ~0u};
    std::vector<vk::Allocation> list;
    for (int i = 0; i < 50; ++i) {
        list.push_back(allocator.allocate(req, vk::MemoryUsage::GpuOnly, true));
        EXPECT_EQ(list.back().offset % 256, 0u);
    }
    // 50 allocations of 1000 bytes rounded to 1024 fit in one 1 MiB block.
    EXPECT_EQ(allocator.stats().blocks, 1u);
    EXPECT_EQ(allocator.stats().allocations, 50u);
    for (size_t i = 0; i < list.size(); ++i) {
        for (size_t j = i + 1; j < list.size(); ++j) {
            const bool disjoint = list[i].offset + list[i].size <= list[j].offset ||
                                  list[j].offset + list[j].size <= list[i].offset;
            ASSERT_TRUE(disjoint) << i << " and " << j << " overlap";
        }
    }
    for (size_t i = 0; i < list.size(); i += 2) allocator.free(list[i]);
    for (size_t i = 1; i < list.size(); i += 2) allocator.free(list[i]);
    EXPECT_EQ(allocator.stats().used_bytes, 0u);
    // Fully coalesced: one allocation of the whole block fits again.
    VkMemoryRequirements big{(1 << 20) / 2, 256, ~0u};
    vk::Allocation whole = allocator.allocate(big, vk::MemoryUsage::GpuOnly, true);
    EXPECT_EQ(whole.offset, 0u);
    EXPECT_EQ(allocator.stats().blocks, 1u);
    allocator.free(whole);
}

TEST_F(Allocator, LargeRequestsGetTheirOwnBlockWhichIsReleased) {
    vk::Allocator allocator(context().physical_device(), context().device(), 1 << 20);
    vk::Allocation big = allocator.allocate({3 << 20, 64, ~0u}, vk::MemoryUsage::Upload, true);
    EXPECT_NE(big.mapped, nullptr);
    EXPECT_EQ(allocator.stats().blocks, 1u);
    allocator.free(big);
    EXPECT_EQ(allocator.stats().blocks, 0u);
}

TEST_F(Allocator, ImagesAndBuffersNeverShareABlock) {
    vk::Allocator allocator(context().physical_device(), context().device(), 1 << 20);
    auto buffer = allocator.allocate({4096, 256, ~0u}, vk::MemoryUsage::GpuOnly, true);
    auto image = allocator.allocate({4096, 256, ~0u}, vk::MemoryUsage::GpuOnly, false);
    EXPECT_NE(buffer.block, image.block);
    allocator.free(buffer);
    allocator.free(image);
}

TEST_F(Allocator, AnAbsurdImageSizeIsAClearError) {
    try {
        vk::Image image(context(), {VK_IMAGE_TYPE_3D,
                                    VK_FORMAT_R16G16B16A16_SFLOAT,
                                    {100000, 4, 4},
                                    1,
                                    1,
                                    VK_IMAGE_USAGE_SAMPLED_BIT,
                                    false,
                                    "lpv"});
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("'lpv'"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("device limit"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace eng::test
