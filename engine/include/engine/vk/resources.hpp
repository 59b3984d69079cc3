#pragma once
// RAII buffers, images and samplers. Every object is named through debug utils at creation.
// Uploads and readbacks go through staging buffers (see transfer.hpp).
#include <vulkan/vulkan.h>

#include <string>

#include "engine/vk/allocator.hpp"

namespace eng::vk {

class Context;

struct BufferDesc {
    VkDeviceSize size = 0;
    VkBufferUsageFlags usage = 0;
    MemoryUsage memory = MemoryUsage::GpuOnly;
    std::string name;
};

class Buffer {
public:
    Buffer() = default;
    Buffer(Context& context, const BufferDesc& desc);
    ~Buffer();
    Buffer(Buffer&& other) noexcept;
    Buffer& operator=(Buffer&& other) noexcept;
    Buffer(const Buffer&) = delete;
    Buffer& operator=(const Buffer&) = delete;

    VkBuffer handle() const { return buffer_; }
    VkDeviceSize size() const { return desc_.size; }
    const BufferDesc& desc() const { return desc_; }
    // Host pointer for Upload/Readback memory; null for GpuOnly.
    void* mapped() const { return allocation_.mapped; }
    // Makes host writes visible (non-coherent memory) / device writes visible to the host.
    void flush() const;
    void invalidate() const;
    explicit operator bool() const { return buffer_ != VK_NULL_HANDLE; }

private:
    void release();
    Context* context_ = nullptr;
    VkBuffer buffer_ = VK_NULL_HANDLE;
    Allocation allocation_;
    BufferDesc desc_;
};

struct ImageDesc {
    VkImageType type = VK_IMAGE_TYPE_2D;
    VkFormat format = VK_FORMAT_R8G8B8A8_UNORM;
    VkExtent3D extent{1, 1, 1};
    uint32_t mip_levels = 1;
    uint32_t array_layers = 1;
    VkImageUsageFlags usage = 0;
    // 3D images that are rendered into slice by slice (layered rendering) get
    // VK_IMAGE_CREATE_2D_ARRAY_COMPATIBLE_BIT and a 2D-array view over their depth.
    bool layered_3d = false;
    std::string name;
};

bool is_depth_format(VkFormat format);
VkImageAspectFlags aspect_of(VkFormat format);
uint32_t format_texel_size(VkFormat format);  // bytes per texel; 0 for compressed/unknown

class Image {
public:
    Image() = default;
    Image(Context& context, const ImageDesc& desc);
    ~Image();
    Image(Image&& other) noexcept;
    Image& operator=(Image&& other) noexcept;
    Image(const Image&) = delete;
    Image& operator=(const Image&) = delete;

    VkImage handle() const { return image_; }
    // The view matching the image type (2D, 2D array, 3D).
    VkImageView view() const { return view_; }
    // For layered 3D images: all depth slices as a 2D array (layered rendering target).
    VkImageView layered_view() const { return layered_view_; }
    // One 2D view per array layer (2D arrays) or depth slice (layered 3D), created on demand.
    VkImageView layer_view(uint32_t layer);
    const ImageDesc& desc() const { return desc_; }
    VkFormat format() const { return desc_.format; }
    VkExtent3D extent() const { return desc_.extent; }
    uint32_t layer_count() const;  // array layers, or depth slices for layered 3D images
    explicit operator bool() const { return image_ != VK_NULL_HANDLE; }

private:
    void release();
    Context* context_ = nullptr;
    VkImage image_ = VK_NULL_HANDLE;
    VkImageView view_ = VK_NULL_HANDLE;
    VkImageView layered_view_ = VK_NULL_HANDLE;
    std::vector<VkImageView> layer_views_;
    Allocation allocation_;
    ImageDesc desc_;
};

struct SamplerDesc {
    VkFilter filter = VK_FILTER_LINEAR;
    VkSamplerMipmapMode mipmap = VK_SAMPLER_MIPMAP_MODE_LINEAR;
    VkSamplerAddressMode address = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    VkBorderColor border = VK_BORDER_COLOR_FLOAT_OPAQUE_WHITE;
    bool compare = false;  // depth comparison (shadow maps)
    VkCompareOp compare_op = VK_COMPARE_OP_LESS_OR_EQUAL;
    float max_anisotropy = 1.0f;
    std::string name;
};

class Sampler {
public:
    Sampler() = default;
    Sampler(Context& context, const SamplerDesc& desc);
    ~Sampler();
    Sampler(Sampler&& other) noexcept;
    Sampler& operator=(Sampler&& other) noexcept;
    Sampler(const Sampler&) = delete;
    Sampler& operator=(const Sampler&) = delete;
    VkSampler handle() const { return sampler_; }

private:
    Context* context_ = nullptr;
    VkSampler sampler_ = VK_NULL_HANDLE;
};

}  // namespace eng::vk
