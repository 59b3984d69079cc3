#pragma once
// A small device-memory allocator (Debian bookworm ships no VMA). Memory comes in blocks per
// memory type; allocations are first-fit with alignment from a sorted free list that coalesces on
// free. Buffers (linear) and images (optimal tiling) never share a block, which sidesteps
// bufferImageGranularity. Host-visible blocks stay mapped. Large requests get their own block.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "engine/vk/faults.hpp"

namespace eng::vk {

enum class MemoryUsage {
    GpuOnly,   // device local
    Upload,    // host visible + coherent, written by the CPU (staging, per-frame constants)
    Readback,  // host visible, cached where possible, read by the CPU
};

struct Allocation {
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkDeviceSize offset = 0;
    VkDeviceSize size = 0;
    void* mapped = nullptr;  // offset already applied; null when not host visible
    uint32_t memory_type = 0;
    uint32_t block = UINT32_MAX;
    bool host_coherent = true;

    explicit operator bool() const { return memory != VK_NULL_HANDLE; }
};

struct AllocatorStats {
    uint32_t blocks = 0;
    uint32_t allocations = 0;
    VkDeviceSize reserved_bytes = 0;
    VkDeviceSize used_bytes = 0;
};

class Allocator {
public:
    static constexpr VkDeviceSize kDefaultBlockSize = 64ull << 20;

    // `faults` (may be null): where an injected out-of-memory fault comes from.
    Allocator(VkPhysicalDevice physical, VkDevice device,
              VkDeviceSize block_size = kDefaultBlockSize, DeviceFaults* faults = nullptr);
    ~Allocator();
    Allocator(const Allocator&) = delete;
    Allocator& operator=(const Allocator&) = delete;

    // `linear`: buffer (true) or optimally tiled image (false).
    Allocation allocate(const VkMemoryRequirements& requirements, MemoryUsage usage, bool linear);
    void free(Allocation& allocation);

    AllocatorStats stats() const;
    uint32_t find_memory_type(uint32_t type_bits, MemoryUsage usage) const;

private:
    struct Range {
        VkDeviceSize offset;
        VkDeviceSize size;
    };
    struct Block {
        VkDeviceMemory memory = VK_NULL_HANDLE;
        VkDeviceSize size = 0;
        uint32_t memory_type = 0;
        bool linear = false;
        bool dedicated = false;
        void* mapped = nullptr;
        std::vector<Range> free;  // sorted by offset, coalesced
        uint32_t live = 0;
    };

    bool try_place(Block& block, VkDeviceSize size, VkDeviceSize alignment, VkDeviceSize& offset);
    uint32_t new_block(uint32_t memory_type, VkDeviceSize size, bool linear, bool dedicated);
    [[noreturn]] void out_of_memory(VkResult result, VkDeviceSize size, uint32_t memory_type) const;

    VkDevice device_;
    VkPhysicalDeviceMemoryProperties memory_properties_{};
    VkDeviceSize block_size_;
    DeviceFaults* faults_ = nullptr;
    std::vector<Block> blocks_;
    mutable std::mutex mutex_;
};

}  // namespace eng::vk
