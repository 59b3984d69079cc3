#include "engine/vk/allocator.hpp"

#include "engine/vk/check.hpp"

namespace eng::vk {
namespace {

VkDeviceSize align_up(VkDeviceSize value, VkDeviceSize alignment) {
    return (value + alignment - 1) / alignment * alignment;
}

}  // namespace

Allocator::Allocator(VkPhysicalDevice physical, VkDevice device, VkDeviceSize block_size,
                     DeviceFaults* faults)
    : device_(device), block_size_(block_size), faults_(faults) {
    vkGetPhysicalDeviceMemoryProperties(physical, &memory_properties_);
}

Allocator::~Allocator() {
    for (Block& block : blocks_) {
        if (block.memory != VK_NULL_HANDLE) vkFreeMemory(device_, block.memory, nullptr);
    }
}

uint32_t Allocator::find_memory_type(uint32_t type_bits, MemoryUsage usage) const {
    // Preferred property sets, best first; the first memory type allowed by type_bits wins.
    std::vector<VkMemoryPropertyFlags> wanted;
    switch (usage) {
        case MemoryUsage::GpuOnly:
            wanted = {VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, 0};
            break;
        case MemoryUsage::Upload:
            wanted = {VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT};
            break;
        case MemoryUsage::Readback:
            wanted = {VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT |
                          VK_MEMORY_PROPERTY_HOST_CACHED_BIT,
                      VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT};
            break;
    }
    for (VkMemoryPropertyFlags flags : wanted) {
        for (uint32_t i = 0; i < memory_properties_.memoryTypeCount; ++i) {
            if ((type_bits & (1u << i)) &&
                (memory_properties_.memoryTypes[i].propertyFlags & flags) == flags) {
                return i;
            }
        }
    }
    throw VulkanError(VK_ERROR_FEATURE_NOT_PRESENT,
                      fmt::format("no memory type for type bits 0x{:x} and usage {}", type_bits,
                                  static_cast<int>(usage)));
}

bool Allocator::try_place(Block& block, VkDeviceSize size, VkDeviceSize alignment,
                          VkDeviceSize& offset) {
    for (size_t i = 0; i < block.free.size(); ++i) {
        Range& range = block.free[i];
        const VkDeviceSize start = align_up(range.offset, alignment);
        if (start + size > range.offset + range.size) continue;
        const VkDeviceSize end = start + size;
        const Range before{range.offset, start - range.offset};
        const Range after{end, range.offset + range.size - end};
        block.free.erase(block.free.begin() + static_cast<std::ptrdiff_t>(i));
        auto at = block.free.begin() + static_cast<std::ptrdiff_t>(i);
        if (after.size > 0) at = block.free.insert(at, after);
        if (before.size > 0) block.free.insert(at, before);
        offset = start;
        return true;
    }
    return false;
}

uint32_t Allocator::new_block(uint32_t memory_type, VkDeviceSize size, bool linear,
                              bool dedicated) {
    VkMemoryAllocateInfo info{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    info.allocationSize = size;
    info.memoryTypeIndex = memory_type;
    Block block;
    const VkResult result = vkAllocateMemory(device_, &info, nullptr, &block.memory);
    if (result == VK_ERROR_OUT_OF_DEVICE_MEMORY || result == VK_ERROR_OUT_OF_HOST_MEMORY) {
        out_of_memory(result, size, memory_type);
    }
    check(result, "vkAllocateMemory", fmt::format("memory block of {} MiB", size >> 20));
    block.size = size;
    block.memory_type = memory_type;
    block.linear = linear;
    block.dedicated = dedicated;
    block.free.push_back({0, size});
    if (memory_properties_.memoryTypes[memory_type].propertyFlags &
        VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) {
        ENG_VK_CHECK(vkMapMemory(device_, block.memory, 0, VK_WHOLE_SIZE, 0, &block.mapped));
    }
    for (uint32_t i = 0; i < blocks_.size(); ++i) {
        if (blocks_[i].memory == VK_NULL_HANDLE) {
            blocks_[i] = std::move(block);
            return i;
        }
    }
    blocks_.push_back(std::move(block));
    return static_cast<uint32_t>(blocks_.size() - 1);
}

void Allocator::out_of_memory(VkResult result, VkDeviceSize size, uint32_t memory_type) const {
    // Nothing was allocated: the caller's resource creation fails and the device stays usable,
    // so a host can free something (or lower its settings) and try again.
    VkDeviceSize reserved = 0;
    uint32_t blocks = 0;
    for (const Block& b : blocks_) {
        if (b.memory == VK_NULL_HANDLE) continue;
        reserved += b.size;
        ++blocks;
    }
    throw VulkanError(
        result,
        fmt::format("out of {} memory: a {} MiB block (memory type {}) could not be allocated "
                    "({}), with {} MiB in {} blocks allocated already. Lower the resolution or "
                    "the GI settings (--grid, --cascades, --rsm)",
                    result == VK_ERROR_OUT_OF_HOST_MEMORY ? "host" : "device",
                    (size + (1 << 20) - 1) >> 20, memory_type, result_name(result), reserved >> 20,
                    blocks));
}

Allocation Allocator::allocate(const VkMemoryRequirements& requirements, MemoryUsage usage,
                               bool linear) {
    std::lock_guard lock(mutex_);
    const uint32_t type = find_memory_type(requirements.memoryTypeBits, usage);
    // An injected fault fails the request as if the block it needs could not be allocated.
    if (faults_) {
        if (const VkResult r = faults_->take(Fault::OutOfDeviceMemory); r != VK_SUCCESS) {
            out_of_memory(r, std::max(requirements.size, block_size_), type);
        }
    }
    const VkDeviceSize alignment = std::max<VkDeviceSize>(requirements.alignment, 1);
    uint32_t block_index = UINT32_MAX;
    VkDeviceSize offset = 0;

    if (requirements.size > block_size_ / 2) {
        block_index = new_block(type, requirements.size, linear, true);
        try_place(blocks_[block_index], requirements.size, alignment, offset);
    } else {
        for (uint32_t i = 0; i < blocks_.size() && block_index == UINT32_MAX; ++i) {
            Block& b = blocks_[i];
            if (b.memory == VK_NULL_HANDLE || b.dedicated || b.memory_type != type ||
                b.linear != linear) {
                continue;
            }
            if (try_place(b, requirements.size, alignment, offset)) block_index = i;
        }
        if (block_index == UINT32_MAX) {
            block_index = new_block(type, block_size_, linear, false);
            try_place(blocks_[block_index], requirements.size, alignment, offset);
        }
    }

    Block& block = blocks_[block_index];
    ++block.live;
    Allocation a;
    a.memory = block.memory;
    a.offset = offset;
    a.size = requirements.size;
    a.memory_type = type;
    a.block = block_index;
    a.mapped = block.mapped ? static_cast<char*>(block.mapped) + offset : nullptr;
    a.host_coherent = (memory_properties_.memoryTypes[type].propertyFlags &
                       VK_MEMORY_PROPERTY_HOST_COHERENT_BIT) != 0;
    return a;
}

void Allocator::free(Allocation& allocation) {
    if (!allocation) return;
    std::lock_guard lock(mutex_);
    Block& block = blocks_.at(allocation.block);
    // Insert the range back in offset order and merge with its neighbours.
    auto it = block.free.begin();
    while (it != block.free.end() && it->offset < allocation.offset) ++it;
    it = block.free.insert(it, Range{allocation.offset, allocation.size});
    if (it + 1 != block.free.end() && it->offset + it->size == (it + 1)->offset) {
        it->size += (it + 1)->size;
        block.free.erase(it + 1);
    }
    if (it != block.free.begin() && (it - 1)->offset + (it - 1)->size == it->offset) {
        (it - 1)->size += it->size;
        block.free.erase(it);
    }
    if (--block.live == 0 && block.dedicated) {
        vkFreeMemory(device_, block.memory, nullptr);
        block = Block{};
    }
    allocation = Allocation{};
}

AllocatorStats Allocator::stats() const {
    std::lock_guard lock(mutex_);
    AllocatorStats s;
    for (const Block& b : blocks_) {
        if (b.memory == VK_NULL_HANDLE) continue;
        ++s.blocks;
        s.allocations += b.live;
        s.reserved_bytes += b.size;
        VkDeviceSize free_bytes = 0;
        for (const Range& r : b.free) free_bytes += r.size;
        s.used_bytes += b.size - free_bytes;
    }
    return s;
}

}  // namespace eng::vk
