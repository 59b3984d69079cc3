// lpv.rsm: the reflective shadow maps of every cascade in one instanced draw per mesh (tile c of
// one wide texture holds cascade c's light view; the paper found this faster than layering with a
// geometry shader). Reads nothing from the graph but a 1x1 white texture of its own (for meshes
// without one); draws the frame's geometry (engine/frame/geometry.hpp); writes rsm.flux,
// rsm.normal, rsm.depth.
#include "engine/graph/node_context.hpp"
#include "engine/util/error.hpp"
#include "frame.hpp"
#include "geometry_pass.hpp"

namespace lpv {

using eng::rg::Attachment;
using eng::rg::ImageHandle;
using eng::rg::ImageInfo;
using eng::rg::Usage;

void LpvModule::add_rsm(eng::rg::RenderGraph& graph, const FramePtr& f) {
    const std::string node = f->names("rsm");
    if (!f->geometry) eng::fail("{} needs geometry (FrameInputs::scene or ::geometry)", node);
    const uint32_t size = f->settings.rsm_size, count = f->settings.cascades;

    struct White {
        ImageHandle image;
    };
    const White& white = graph.add_transfer_node<White>(
        node + ".white",
        [&](eng::rg::NodeBuilder& b, White& d) {
            d.image = b.write(b.create_image(node + ".white",
                                             ImageInfo::image_2d(VK_FORMAT_R8G8B8A8_UNORM, 1, 1)),
                              Usage::TransferDst);
        },
        [](const White& d, eng::rg::NodeContext& ctx) {
            const VkClearColorValue one{{1.0f, 1.0f, 1.0f, 1.0f}};
            const VkImageSubresourceRange all{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
            vkCmdClearColorImage(ctx.cmd(), ctx.image(d.image),
                                 VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &one, 1, &all);
        });

    struct Data {
        ImageHandle white, flux, normal, depth;
        ImageHandle transmitted;  // Settings::translucency
    };
    const bool translucency = f->settings.translucency;
    const Data& data = graph.add_graphics_node<Data>(
        node,
        [&](eng::rg::NodeBuilder& b, Data& d) {
            const auto info = [&](VkFormat format) {
                return ImageInfo::image_2d(format, size * count, size);
            };
            d.white = b.read(white.image);
            d.flux = b.color(b.create_image(f->names.rsm_flux, info(VK_FORMAT_R16G16B16A16_SFLOAT)),
                             Attachment::cleared());
            d.normal =
                b.color(b.create_image(f->names.rsm_normal, info(VK_FORMAT_R16G16B16A16_SFLOAT)),
                        Attachment::cleared());
            if (translucency) {
                d.transmitted = b.color(
                    b.create_image(f->names.rsm_transmitted, info(VK_FORMAT_R16G16B16A16_SFLOAT)),
                    Attachment::cleared());
            }
            d.depth = b.depth(b.create_image(f->names.rsm_depth, info(VK_FORMAT_D32_SFLOAT)),
                              Attachment::cleared_depth(1.0f));
        },
        [this, f, count, node, translucency](const Data& d, eng::rg::NodeContext& ctx) {
            eng::vk::GraphicsPipelineDesc desc;
            desc.vertex = "lpv/rsm.vert";
            desc.fragment = translucency ? "lpv/rsm.translucency.frag" : "lpv/rsm.frag";
            desc.depth_test = desc.depth_write = true;
            desc.depth_compare = VK_COMPARE_OP_LESS;
            ModuleGeometryPass pass(ctx, node, desc, {0, ctx.uniform(f->uniforms)}, count, true);
            pass.set_white(d.white, point_.handle());
            f->geometry->draw(pass);
        });
    auto& bb = graph.blackboard();
    bb.put(f->names.rsm_flux, data.flux);
    bb.put(f->names.rsm_normal, data.normal);
    bb.put(f->names.rsm_depth, data.depth);
    if (translucency) bb.put(f->names.rsm_transmitted, data.transmitted);
}

}  // namespace lpv
