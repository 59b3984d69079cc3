// lpv.resolve: indirect diffuse light from the accumulated volumes at every pixel of the
// G-buffer (see shaders/lpv/resolve.comp). Writes lighting.indirect, which direct.compose adds.
#include "engine/frame/gbuffer.hpp"
#include "engine/graph/node_context.hpp"
#include "lpv/lpv_module.hpp"
#include "volumes.hpp"

namespace lpv {

using eng::rg::ImageHandle;
namespace dn = eng::frame;

void LpvModule::add_resolve(eng::rg::RenderGraph& graph) {
    auto& bb = graph.blackboard();
    const VkExtent2D r = frame_.resolution;
    struct Data {
        ImageHandle albedo, normal, depth, acc[kVolumeImages], out;
    };
    const Data& data = graph.add_compute_node<Data>(
        "lpv.resolve",
        [&](eng::rg::NodeBuilder& b, Data& d) {
            d.albedo = b.read(bb.image(dn::kAlbedo));
            d.normal = b.read(bb.image(dn::kNormal));
            d.depth = b.read(bb.image(dn::kDepth));
            for (int i = 0; i < kVolumeImages; ++i) d.acc[i] = b.read(bb.image(names::kAccum[i]));
            d.out = b.write(b.create_image(
                dn::kIndirect,
                eng::rg::ImageInfo::image_2d(eng::frame::kHdrFormat, r.width, r.height)));
        },
        [this, r](const Data& d, eng::rg::NodeContext& ctx) {
            ctx.bind(ctx.compute_pipeline("lpv/resolve.comp"), {{0, ctx.uniform(uniforms_)},
                                                                {1, d.albedo, point_.handle()},
                                                                {2, d.normal, point_.handle()},
                                                                {3, d.depth, point_.handle()},
                                                                {4, d.acc[0], linear_.handle()},
                                                                {5, d.acc[1], linear_.handle()},
                                                                {6, d.acc[2], linear_.handle()},
                                                                {7, d.acc[3], linear_.handle()},
                                                                {8, d.out}});
            ctx.dispatch_threads(r.width, r.height);
        });
    bb.put(dn::kIndirect, data.out);
}

}  // namespace lpv
