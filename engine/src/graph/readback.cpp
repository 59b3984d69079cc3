#include "engine/graph/readback.hpp"

#include "engine/graph/node_context.hpp"
#include "engine/util/error.hpp"

namespace eng::rg {

ImageReadback::ImageReadback(vk::Context& context, const ImageInfo& info, std::string name)
    : info_(info), name_(std::move(name)) {
    const uint32_t texel = vk::format_texel_size(info.format);
    if (texel == 0) fail("readback '{}': format {} cannot be read back", name_, int(info.format));
    const VkDeviceSize bytes = VkDeviceSize(texel) * info.extent.width * info.extent.height *
                               info.extent.depth * info.array_layers;
    buffer_ = vk::Buffer(context, {bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                   vk::MemoryUsage::Readback, "readback " + name_});
}

void ImageReadback::add_to(RenderGraph& graph, ImageHandle image) {
    const ImageInfo& info = graph.resource(image.index).image;
    if (!(info.format == info_.format && info.extent.width == info_.extent.width &&
          info.extent.height == info_.extent.height && info.extent.depth == info_.extent.depth &&
          info.array_layers == info_.array_layers)) {
        fail("readback '{}' was made for another image shape than '{}'", name_,
             graph.resource(image.index).name);
    }
    ImportedBuffer imp;
    imp.buffer = buffer_.handle();
    imp.info.size = buffer_.size();
    imp.final = ResourceState{VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_HOST_BIT,
                              VK_ACCESS_2_HOST_READ_BIT};
    BufferHandle dst = graph.import_buffer("readback " + name_, imp);
    const ImageInfo shape = info_;
    NodeBuilder copy = graph.add_node(
        "readback " + name_, NodeKind::Transfer, [image, dst, shape](NodeContext& ctx) {
            VkBufferImageCopy region{};
            const VkImageAspectFlags aspect = vk::aspect_of(shape.format);
            region.imageSubresource = {aspect, 0, 0, shape.array_layers};
            region.imageExtent = shape.extent;
            vkCmdCopyImageToBuffer(ctx.cmd(), ctx.image(image), ctx.layout(image), ctx.buffer(dst),
                                   1, &region);
        });
    copy.read(image, Usage::TransferSrc);
    (void)copy.write(dst, Usage::TransferDst);
}

img::Image ImageReadback::image() const {
    buffer_.invalidate();
    const size_t bytes =
        size_t(vk::format_texel_size(info_.format)) * info_.extent.width * info_.extent.height;
    return img::decode({static_cast<const std::byte*>(buffer_.mapped()), bytes}, info_.format,
                       info_.extent.width, info_.extent.height);
}

}  // namespace eng::rg
