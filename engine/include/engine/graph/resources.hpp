#pragma once
// Virtual resources of the render graph: versioned handles, descriptions, imported resources.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <optional>

namespace eng::rg {

inline constexpr uint32_t kNone = UINT32_MAX;

// A handle names one version of one resource. Writing a resource returns the next version, so the
// order of accesses is explicit: whoever reads version k runs after the writer of version k and
// before the writer of version k + 1.
template <typename Tag>
struct Handle {
    uint32_t index = kNone;
    uint32_t version = 0;
    bool valid() const { return index != kNone; }
    friend bool operator==(Handle, Handle) = default;
};
struct ImageTag;
struct BufferTag;
using ImageHandle = Handle<ImageTag>;
using BufferHandle = Handle<BufferTag>;

struct ImageInfo {
    VkImageType type = VK_IMAGE_TYPE_2D;
    VkFormat format = VK_FORMAT_R8G8B8A8_UNORM;
    VkExtent3D extent{1, 1, 1};
    uint32_t mip_levels = 1;
    uint32_t array_layers = 1;
    // 3D image rendered into slice by slice: gets a 2D-array view over its depth.
    bool layered_3d = false;
    // Usage beyond what the declared accesses imply (the graph derives the rest).
    VkImageUsageFlags extra_usage = 0;

    static ImageInfo image_2d(VkFormat format, uint32_t width, uint32_t height,
                              uint32_t layers = 1);
    static ImageInfo image_3d(VkFormat format, uint32_t width, uint32_t height, uint32_t depth,
                              bool layered = false);
    uint32_t layer_count() const { return layered_3d ? extent.depth : array_layers; }
    bool operator==(const ImageInfo& o) const {
        return type == o.type && format == o.format && extent.width == o.extent.width &&
               extent.height == o.extent.height && extent.depth == o.extent.depth &&
               mip_levels == o.mip_levels && array_layers == o.array_layers &&
               layered_3d == o.layered_3d && extra_usage == o.extra_usage;
    }
};

struct BufferInfo {
    VkDeviceSize size = 0;
    VkBufferUsageFlags extra_usage = 0;
    bool operator==(const BufferInfo&) const = default;
};

// Where a resource stands in the synchronization scheme: its layout and the stages and accesses
// that last touched it.
struct ResourceState {
    VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;
    VkPipelineStageFlags2 stages = VK_PIPELINE_STAGE_2_NONE;
    VkAccessFlags2 access = VK_ACCESS_2_NONE;
};

// An image the caller owns (a host engine's target, a swapchain image, a persistent volume).
// Its version 0 holds the caller's contents in state `initial`; after the graph it is left in
// `final` (nullopt: in the state of its last use; see CompiledGraph::final_state).
struct ImportedImage {
    VkImage image = VK_NULL_HANDLE;
    VkImageView view = VK_NULL_HANDLE;
    VkImageView layered_view = VK_NULL_HANDLE;  // 2D-array view, for layered rendering
    ImageInfo info;
    // The usage the image was created with; when given, every declared access is checked
    // against it (0: not checked).
    VkImageUsageFlags usage = 0;
    ResourceState initial;
    std::optional<ResourceState> final;
};

struct ImportedBuffer {
    VkBuffer buffer = VK_NULL_HANDLE;
    BufferInfo info;
    VkBufferUsageFlags usage = 0;  // as for ImportedImage::usage
    ResourceState initial;
    std::optional<ResourceState> final;
};

enum class Lifetime : uint8_t {
    Transient,   // created by the graph for one frame; may share memory with other transients
    Imported,    // owned by the caller
    Persistent,  // owned by the engine across frames (imported each frame); never aliased
};
const char* lifetime_name(Lifetime lifetime);

enum class LoadOp : uint8_t { Clear, Load, DontCare };

struct Attachment {
    LoadOp load = LoadOp::Clear;
    VkClearValue clear{};
    bool blend = false;        // the pipeline blends into it: previous contents are read
    uint32_t base_layer = 0;   // first array layer / slice rendered
    uint32_t layer_count = 0;  // 0: all layers (array layers, or the slices of a layered 3D image)

    static Attachment cleared(float r = 0, float g = 0, float b = 0, float a = 0);
    static Attachment cleared_depth(float depth = 1.0f);
    static Attachment loaded();
    static Attachment blended(LoadOp load = LoadOp::Load);
};

}  // namespace eng::rg
