// lpv.rsm: the reflective shadow maps of every cascade in one instanced draw (tile c of one wide
// texture holds cascade c's light view; the paper found this faster than layering with a
// geometry shader). Reads nothing from the graph; writes rsm.flux, rsm.normal, rsm.depth.
#include "engine/graph/node_context.hpp"
#include "engine/util/error.hpp"
#include "lpv/lpv_module.hpp"

namespace lpv {

using eng::rg::Attachment;
using eng::rg::ImageHandle;
using eng::rg::ImageInfo;

void LpvModule::add_rsm(eng::rg::RenderGraph& graph) {
    if (!frame_.scene) eng::fail("lpv.rsm needs a scene (set_frame)");
    const uint32_t size = settings.rsm_size, count = settings.cascades;
    struct Data {
        ImageHandle flux, normal, depth;
    };
    const Data& data = graph.add_graphics_node<Data>(
        "lpv.rsm",
        [&](eng::rg::NodeBuilder& b, Data& d) {
            const auto info = [&](VkFormat f) {
                return ImageInfo::image_2d(f, size * count, size);
            };
            d.flux = b.color(b.create_image(names::kRsmFlux, info(VK_FORMAT_R16G16B16A16_SFLOAT)),
                             Attachment::cleared());
            d.normal =
                b.color(b.create_image(names::kRsmNormal, info(VK_FORMAT_R16G16B16A16_SFLOAT)),
                        Attachment::cleared());
            d.depth = b.depth(b.create_image(names::kRsmDepth, info(VK_FORMAT_D32_SFLOAT)),
                              Attachment::cleared_depth(1.0f));
        },
        [this, count](const Data&, eng::rg::NodeContext& ctx) {
            eng::vk::GraphicsPipelineDesc desc;
            desc.vertex = "lpv/rsm.vert";
            desc.fragment = "lpv/rsm.frag";
            desc.vertex_input = eng::scene::GpuScene::vertex_input();
            desc.depth_test = desc.depth_write = true;
            desc.depth_compare = VK_COMPARE_OP_LESS;
            const eng::scene::GpuScene& s = *frame_.scene;
            ctx.bind(ctx.graphics_pipeline(desc),
                     {{0, ctx.uniform(uniforms_)},
                      eng::rg::Binding::texture(1, s.texture(-1), s.sampler())});
            s.draw(
                ctx,
                [&](const eng::scene::Draw&, const eng::scene::Material& m) {
                    ctx.push_bindings({eng::rg::Binding::texture(1, s.texture(m.base_color_texture),
                                                                 s.sampler())});
                    ctx.push(m.base_color);
                },
                count);
        });
    auto& bb = graph.blackboard();
    bb.put(names::kRsmFlux, data.flux);
    bb.put(names::kRsmNormal, data.normal);
    bb.put(names::kRsmDepth, data.depth);
}

}  // namespace lpv
