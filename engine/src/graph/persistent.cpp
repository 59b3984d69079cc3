#include "engine/graph/persistent.hpp"

#include "engine/util/error.hpp"
#include "engine/vk/context.hpp"
#include "engine/vk/transfer.hpp"

namespace eng::rg {

PersistentImage::PersistentImage(vk::Context& context, const ImageInfo& info, std::string name)
    : info_(info), name_(std::move(name)) {
    vk::ImageDesc desc;
    desc.type = info.type;
    desc.format = info.format;
    desc.extent = info.extent;
    desc.mip_levels = info.mip_levels;
    desc.array_layers = info.array_layers;
    desc.layered_3d = info.layered_3d;
    desc.usage = info.extra_usage | VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT |
                 VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    desc.name = name_;
    image_ = vk::Image(context, desc);
    // Zeroed once, outside any frame: the first frame then reads defined contents.
    context.immediate([&](VkCommandBuffer cmd) {
        vk::image_barrier(cmd, image_, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL,
                          VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_CLEAR_BIT,
                          VK_ACCESS_2_TRANSFER_WRITE_BIT);
        const VkImageSubresourceRange all{vk::aspect_of(info.format), 0, VK_REMAINING_MIP_LEVELS, 0,
                                          VK_REMAINING_ARRAY_LAYERS};
        if (vk::is_depth_format(info.format)) {
            const VkClearDepthStencilValue zero{0.0f, 0};
            vkCmdClearDepthStencilImage(cmd, image_.handle(), VK_IMAGE_LAYOUT_GENERAL, &zero, 1,
                                        &all);
        } else {
            const VkClearColorValue zero{};
            vkCmdClearColorImage(cmd, image_.handle(), VK_IMAGE_LAYOUT_GENERAL, &zero, 1, &all);
        }
    });
    state_ = {VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_CLEAR_BIT,
              VK_ACCESS_2_TRANSFER_WRITE_BIT};
}

ImageHandle PersistentImage::import_to(RenderGraph& graph) {
    ImportedImage imp;
    imp.image = image_.handle();
    imp.view = image_.view();
    imp.layered_view = image_.layered_view();
    imp.info = info_;
    imp.usage = image_.desc().usage;
    imp.initial = state_;
    const ImageHandle h = graph.import_image(name_, imp, Lifetime::Persistent);
    resource_ = h.index;
    graph_ = &graph;
    return h;
}

void PersistentImage::frame_compiled(const CompiledGraph& compiled) {
    if (compiled.graph != graph_ || resource_ == kNone) {
        fail("persistent image '{}': frame_compiled() with a graph it was not imported into",
             name_);
    }
    state_ = compiled.final_state_of(ImageHandle{resource_, 0});
    graph_ = nullptr;
    resource_ = kNone;
}

}  // namespace eng::rg
