#include "engine/vk/resources.hpp"

#include <utility>

#include "engine/vk/check.hpp"
#include "engine/vk/context.hpp"

namespace eng::vk {

bool is_depth_format(VkFormat format) {
    switch (format) {
        case VK_FORMAT_D16_UNORM:
        case VK_FORMAT_D32_SFLOAT:
        case VK_FORMAT_D24_UNORM_S8_UINT:
        case VK_FORMAT_D32_SFLOAT_S8_UINT:
        case VK_FORMAT_X8_D24_UNORM_PACK32:
            return true;
        default:
            return false;
    }
}

VkImageAspectFlags aspect_of(VkFormat format) {
    return is_depth_format(format) ? VK_IMAGE_ASPECT_DEPTH_BIT : VK_IMAGE_ASPECT_COLOR_BIT;
}

uint32_t format_texel_size(VkFormat format) {
    switch (format) {
        case VK_FORMAT_R8_UNORM:
        case VK_FORMAT_R8_UINT:
            return 1;
        case VK_FORMAT_R16_SFLOAT:
        case VK_FORMAT_R16_UNORM:
        case VK_FORMAT_D16_UNORM:
            return 2;
        case VK_FORMAT_R8G8B8A8_UNORM:
        case VK_FORMAT_R8G8B8A8_SRGB:
        case VK_FORMAT_B8G8R8A8_UNORM:
        case VK_FORMAT_B8G8R8A8_SRGB:
        case VK_FORMAT_A2B10G10R10_UNORM_PACK32:
        case VK_FORMAT_R32_SFLOAT:
        case VK_FORMAT_R32_UINT:
        case VK_FORMAT_R32_SINT:
        case VK_FORMAT_R16G16_SFLOAT:
        case VK_FORMAT_B10G11R11_UFLOAT_PACK32:
        case VK_FORMAT_D32_SFLOAT:
        case VK_FORMAT_D24_UNORM_S8_UINT:
        case VK_FORMAT_R8G8B8A8_SNORM:
            return 4;
        case VK_FORMAT_R16G16B16A16_SFLOAT:
        case VK_FORMAT_R32G32_SFLOAT:
            return 8;
        case VK_FORMAT_R32G32B32A32_SFLOAT:
        case VK_FORMAT_R32G32B32A32_UINT:
        case VK_FORMAT_R32G32B32A32_SINT:
            return 16;
        default:
            return 0;
    }
}

// --- Buffer ----------------------------------------------------------------------------------

Buffer::Buffer(Context& context, const BufferDesc& desc) : context_(&context), desc_(desc) {
    if (desc.size == 0) fail("buffer '{}': size must be positive", desc.name);
    VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = desc.size;
    info.usage = desc.usage;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    ENG_VK_CHECK_NAMED(vkCreateBuffer(context.device(), &info, nullptr, &buffer_), desc.name);
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(context.device(), buffer_, &req);
    try {
        allocation_ = context.allocator().allocate(req, desc.memory, true);
        ENG_VK_CHECK_NAMED(
            vkBindBufferMemory(context.device(), buffer_, allocation_.memory, allocation_.offset),
            desc.name);
    } catch (...) {
        release();
        throw;
    }
    context.name(buffer_, desc.name);
}

Buffer::~Buffer() {
    release();
}

void Buffer::release() {
    if (!context_) return;
    if (buffer_) vkDestroyBuffer(context_->device(), buffer_, nullptr);
    context_->allocator().free(allocation_);
    buffer_ = VK_NULL_HANDLE;
    context_ = nullptr;
}

Buffer::Buffer(Buffer&& other) noexcept {
    *this = std::move(other);
}

Buffer& Buffer::operator=(Buffer&& other) noexcept {
    if (this != &other) {
        release();
        context_ = std::exchange(other.context_, nullptr);
        buffer_ = std::exchange(other.buffer_, VK_NULL_HANDLE);
        allocation_ = std::exchange(other.allocation_, Allocation{});
        desc_ = std::move(other.desc_);
    }
    return *this;
}

void Buffer::flush() const {
    if (allocation_.host_coherent || !allocation_.mapped) return;
    VkMappedMemoryRange range{VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE};
    range.memory = allocation_.memory;
    range.offset = allocation_.offset;
    range.size = VK_WHOLE_SIZE;
    vkFlushMappedMemoryRanges(context_->device(), 1, &range);
}

void Buffer::invalidate() const {
    if (allocation_.host_coherent || !allocation_.mapped) return;
    VkMappedMemoryRange range{VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE};
    range.memory = allocation_.memory;
    range.offset = allocation_.offset;
    range.size = VK_WHOLE_SIZE;
    vkInvalidateMappedMemoryRanges(context_->device(), 1, &range);
}

// --- Image -----------------------------------------------------------------------------------

namespace {

VkImageView make_view(Context& context, VkImage image, VkImageViewType type, VkFormat format,
                      uint32_t mips, uint32_t base_layer, uint32_t layers,
                      const std::string& name) {
    VkImageViewCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    info.image = image;
    info.viewType = type;
    info.format = format;
    info.subresourceRange = {aspect_of(format), 0, mips, base_layer, layers};
    VkImageView view = VK_NULL_HANDLE;
    ENG_VK_CHECK_NAMED(vkCreateImageView(context.device(), &info, nullptr, &view), name);
    context.name(view, name);
    return view;
}

}  // namespace

Image::Image(Context& context, const ImageDesc& desc) : context_(&context), desc_(desc) {
    const VkExtent3D e = desc.extent;
    if (e.width == 0 || e.height == 0 || e.depth == 0) {
        fail("image '{}': extent {}x{}x{} must be positive", desc.name, e.width, e.height, e.depth);
    }
    const auto& limits = context.info().limits;
    const uint32_t max_dim =
        desc.type == VK_IMAGE_TYPE_3D ? limits.maxImageDimension3D : limits.maxImageDimension2D;
    if (e.width > max_dim || e.height > max_dim || e.depth > max_dim) {
        fail("image '{}': extent {}x{}x{} exceeds the device limit of {} per dimension", desc.name,
             e.width, e.height, e.depth, max_dim);
    }
    if (desc.layered_3d && desc.type != VK_IMAGE_TYPE_3D) {
        fail("image '{}': layered_3d is only meaningful for 3D images", desc.name);
    }
    VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    info.flags = desc.layered_3d ? VK_IMAGE_CREATE_2D_ARRAY_COMPATIBLE_BIT : 0;
    info.imageType = desc.type;
    info.format = desc.format;
    info.extent = e;
    info.mipLevels = desc.mip_levels;
    info.arrayLayers = desc.array_layers;
    info.samples = VK_SAMPLE_COUNT_1_BIT;
    info.tiling = VK_IMAGE_TILING_OPTIMAL;
    info.usage = desc.usage;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    ENG_VK_CHECK_NAMED(vkCreateImage(context.device(), &info, nullptr, &image_), desc.name);
    try {
        VkMemoryRequirements req;
        vkGetImageMemoryRequirements(context.device(), image_, &req);
        allocation_ = context.allocator().allocate(req, MemoryUsage::GpuOnly, false);
        ENG_VK_CHECK_NAMED(
            vkBindImageMemory(context.device(), image_, allocation_.memory, allocation_.offset),
            desc.name);
        context.name(image_, desc.name);

        VkImageViewType type = VK_IMAGE_VIEW_TYPE_2D;
        if (desc.type == VK_IMAGE_TYPE_3D)
            type = VK_IMAGE_VIEW_TYPE_3D;
        else if (desc.array_layers > 1)
            type = VK_IMAGE_VIEW_TYPE_2D_ARRAY;
        view_ = make_view(context, image_, type, desc.format, desc.mip_levels, 0, desc.array_layers,
                          desc.name + " view");
        if (desc.layered_3d) {
            // A 2D-array view of a 3D image covers one mip level; its layers are the slices.
            layered_view_ = make_view(context, image_, VK_IMAGE_VIEW_TYPE_2D_ARRAY, desc.format, 1,
                                      0, e.depth, desc.name + " slices");
        } else if (desc.array_layers > 1) {
            layered_view_ = view_;
        }
        layer_views_.assign(layer_count(), VK_NULL_HANDLE);
    } catch (...) {
        release();
        throw;
    }
}

uint32_t Image::layer_count() const {
    return desc_.layered_3d ? desc_.extent.depth : desc_.array_layers;
}

VkImageView Image::layer_view(uint32_t layer) {
    if (layer >= layer_views_.size()) {
        fail("image '{}': layer {} out of range ({} layers)", desc_.name, layer, layer_count());
    }
    if (!layer_views_[layer]) {
        layer_views_[layer] = make_view(*context_, image_, VK_IMAGE_VIEW_TYPE_2D, desc_.format, 1,
                                        layer, 1, fmt::format("{} layer {}", desc_.name, layer));
    }
    return layer_views_[layer];
}

Image::~Image() {
    release();
}

void Image::release() {
    if (!context_) return;
    VkDevice device = context_->device();
    for (VkImageView v : layer_views_) {
        if (v) vkDestroyImageView(device, v, nullptr);
    }
    if (layered_view_ && layered_view_ != view_) vkDestroyImageView(device, layered_view_, nullptr);
    if (view_) vkDestroyImageView(device, view_, nullptr);
    if (image_) vkDestroyImage(device, image_, nullptr);
    context_->allocator().free(allocation_);
    layer_views_.clear();
    view_ = layered_view_ = VK_NULL_HANDLE;
    image_ = VK_NULL_HANDLE;
    context_ = nullptr;
}

Image::Image(Image&& other) noexcept {
    *this = std::move(other);
}

Image& Image::operator=(Image&& other) noexcept {
    if (this != &other) {
        release();
        context_ = std::exchange(other.context_, nullptr);
        image_ = std::exchange(other.image_, VK_NULL_HANDLE);
        view_ = std::exchange(other.view_, VK_NULL_HANDLE);
        layered_view_ = std::exchange(other.layered_view_, VK_NULL_HANDLE);
        layer_views_ = std::move(other.layer_views_);
        allocation_ = std::exchange(other.allocation_, Allocation{});
        desc_ = std::move(other.desc_);
    }
    return *this;
}

// --- Sampler ---------------------------------------------------------------------------------

Sampler::Sampler(Context& context, const SamplerDesc& desc) : context_(&context) {
    VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    info.magFilter = info.minFilter = desc.filter;
    info.mipmapMode = desc.mipmap;
    info.addressModeU = info.addressModeV = info.addressModeW = desc.address;
    info.borderColor = desc.border;
    info.compareEnable = desc.compare;
    info.compareOp = desc.compare_op;
    info.maxLod = VK_LOD_CLAMP_NONE;
    if (desc.max_anisotropy > 1.0f && context.has(Feature::SamplerAnisotropy)) {
        info.anisotropyEnable = VK_TRUE;
        info.maxAnisotropy = desc.max_anisotropy;
    }
    ENG_VK_CHECK_NAMED(vkCreateSampler(context.device(), &info, nullptr, &sampler_), desc.name);
    context.name(sampler_, desc.name);
}

Sampler::~Sampler() {
    if (context_ && sampler_) vkDestroySampler(context_->device(), sampler_, nullptr);
}

Sampler::Sampler(Sampler&& other) noexcept {
    *this = std::move(other);
}

Sampler& Sampler::operator=(Sampler&& other) noexcept {
    if (this != &other) {
        if (context_ && sampler_) vkDestroySampler(context_->device(), sampler_, nullptr);
        context_ = std::exchange(other.context_, nullptr);
        sampler_ = std::exchange(other.sampler_, VK_NULL_HANDLE);
    }
    return *this;
}

}  // namespace eng::vk
