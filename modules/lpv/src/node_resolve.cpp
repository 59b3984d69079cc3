// lpv.resolve: indirect diffuse light from the accumulated volumes at every pixel of the
// G-buffer (see shaders/lpv/resolve.comp). Reads the G-buffer under the instance's bindings
// (checked against the frame contract, engine/frame/gbuffer.hpp); writes the indirect layer
// (lighting.indirect by default), which direct.compose adds.
#include <optional>

#include "engine/frame/gbuffer.hpp"
#include "engine/graph/node_context.hpp"
#include "engine/util/error.hpp"
#include "frame.hpp"
#include "volumes.hpp"

namespace lpv {

using eng::rg::ImageHandle;

void LpvModule::add_resolve(eng::rg::RenderGraph& graph, const FramePtr& f) {
    auto& bb = graph.blackboard();
    const VkExtent2D r = f->resolution;
    const std::string node = f->names("resolve");
    const Bindings& io = f->bindings;
    if (r.width == 0 || r.height == 0) {
        eng::fail(
            "{}: the frame's resolution is {}x{}; give FrameInputs::resolution (the "
            "G-buffer's size)",
            node, r.width, r.height);
    }
    eng::frame::check_gbuffer_image(graph, io.albedo, eng::frame::kAlbedoFormat, r, node);
    eng::frame::check_gbuffer_image(graph, io.normal, eng::frame::kNormalFormat, r, node);
    eng::frame::check_gbuffer_image(graph, io.depth, eng::frame::kDepthFormat, r, node);
    // A host's own target, imported and put under the binding, is written in place; anything
    // else already there is another instance's output.
    std::optional<ImageHandle> target;
    if (bb.has(io.indirect)) {
        const ImageHandle h = bb.image(io.indirect);
        if (graph.resource(h.index).lifetime != eng::rg::Lifetime::Imported) {
            eng::fail(
                "{}: '{}' is already on the blackboard (another GI instance's output?); "
                "give each instance its own Bindings::indirect",
                node, io.indirect);
        }
        eng::frame::check_gbuffer_image(graph, io.indirect, eng::frame::kHdrFormat, r, node);
        target = h;
    }
    struct Data {
        ImageHandle albedo, normal, depth, acc[kVolumeImages], out;
    };
    const Data& data = graph.add_compute_node<Data>(
        node,
        [&](eng::rg::NodeBuilder& b, Data& d) {
            d.albedo = b.read(bb.image(io.albedo));
            d.normal = b.read(bb.image(io.normal));
            d.depth = b.read(bb.image(io.depth));
            for (int i = 0; i < kVolumeImages; ++i) {
                d.acc[i] = b.read(bb.image(f->names.accum[size_t(i)]));
            }
            d.out = b.write(target ? *target
                                   : b.create_image(io.indirect, eng::rg::ImageInfo::image_2d(
                                                                     eng::frame::kHdrFormat,
                                                                     r.width, r.height)));
        },
        [this, f, r](const Data& d, eng::rg::NodeContext& ctx) {
            // Damping is a build of its own (resolve.comp says why).
            const char* shader =
                f->settings.damping ? "lpv/resolve.damping.comp" : "lpv/resolve.comp";
            ctx.bind(ctx.compute_pipeline(shader), {{0, ctx.uniform(f->uniforms)},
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
    bb.put(io.indirect, data.out);
}

}  // namespace lpv
