// lpv.glossy (Settings::glossy): the LPV's light along every glossy pixel's reflected view ray,
// added to the indirect layer after the resolve (shaders/lpv/glossy.comp), at the resolve's
// resolution (Settings::resolve). Reads the G-buffer, the accumulation and the geometry volume
// with its blockers' positions, which the frame keeps with the volumes for this.
#include "engine/frame/gbuffer.hpp"
#include "engine/graph/node_context.hpp"
#include "engine/util/error.hpp"
#include "frame.hpp"
#include "volumes.hpp"

namespace lpv {

using eng::rg::ImageHandle;

void LpvModule::add_glossy(eng::rg::RenderGraph& graph, const FramePtr& f) {
    auto& bb = graph.blackboard();
    const std::string node = f->names("glossy");
    const Bindings& io = f->bindings;
    const VkExtent2D r = f->resolution;
    if (!f->settings.glossy) {
        eng::fail("{}: Settings::glossy is off; turn it on before building the node", node);
    }
    for (const std::string* name :
         {&io.indirect, &f->names.accum[0], &f->names.gv, &f->names.gv_offset}) {
        if (!bb.has(*name)) {
            eng::fail(
                "{}: '{}' is not on the blackboard; build the GI's resolve (stage '{}') before "
                "the glossy reflections",
                node, *name, instance_.stage);
        }
    }
    eng::frame::check_gbuffer_image(graph, io.albedo, eng::frame::kAlbedoFormat, r, node);
    eng::frame::check_gbuffer_image(graph, io.normal, eng::frame::kNormalFormat, r, node);
    eng::frame::check_gbuffer_image(graph, io.depth, eng::frame::kDepthFormat, r, node);
    eng::frame::check_gbuffer_image(graph, io.indirect, eng::frame::kHdrFormat, r, node);
    struct Data {
        ImageHandle albedo, normal, depth, acc[kVolumeImages], gv, gv_offset, indirect;
        ImageHandle half_samples;  // Resolve::Half: pass 0 writes, pass 1 reads
    };
    // At the resolve's resolution: at half, the walk runs at one pixel of every 2x2 block and
    // the resolve's upsampling (its glossy build) interpolates the light for every pixel.
    const bool half = f->settings.resolve == Resolve::Half;
    const Data& data = graph.add_multipass_node<Data>(
        node, eng::rg::NodeKind::Compute, half ? 2 : 1,
        [&](eng::rg::NodeBuilder& node_builder, Data& d) {
            eng::rg::NodeBuilder b = node_builder.pass(0);
            d.normal = b.read(bb.image(io.normal));
            d.depth = b.read(bb.image(io.depth));
            for (int i = 0; i < kVolumeImages; ++i) {
                d.acc[i] = b.read(bb.image(f->names.accum[size_t(i)]));
            }
            d.gv = b.read(bb.image(f->names.gv));
            d.gv_offset = b.read(bb.image(f->names.gv_offset));
            if (half) {
                d.half_samples = b.write(b.create_image(
                    f->names("glossy.half"),
                    eng::rg::ImageInfo::image_2d(VK_FORMAT_R32G32B32A32_UINT, (r.width + 1) / 2,
                                                 (r.height + 1) / 2)));
                b = node_builder.pass(1);
                b.read(d.normal);
                b.read(d.depth);
                b.read(d.half_samples, eng::rg::Usage::StorageRead);
            }
            d.albedo = b.read(bb.image(io.albedo));
            d.indirect = b.modify(bb.image(io.indirect));
        },
        [this, f, r, half](const Data& d, eng::rg::NodeContext& ctx) {
            const auto uniforms = ctx.uniform(f->uniforms);
            const VkSampler point = point_.handle(), linear = linear_.handle();
            std::vector<eng::rg::Binding> walk{{0, uniforms},
                                               {2, d.normal, point},
                                               {3, d.depth, point},
                                               {4, d.acc[0], linear},
                                               {5, d.acc[1], linear},
                                               {6, d.acc[2], linear},
                                               {7, d.gv, point},
                                               {9, d.acc[3], linear},
                                               {10, d.gv_offset, point},
                                               {8, half ? d.half_samples : d.indirect}};
            if (!half) walk.push_back({1, d.albedo, point});
            record_at_resolution(ctx, r, half, half ? "lpv/glossy.half.comp" : "lpv/glossy.comp",
                                 walk,
                                 {"lpv/resolve_upsample.glossy.comp",
                                  upsample_bindings(uniforms, point, d.albedo, d.normal, d.depth,
                                                    d.half_samples, {8, d.indirect})});
        });
    bb.put(io.indirect, data.indirect);
}

}  // namespace lpv
