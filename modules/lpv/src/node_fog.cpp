// Fog (Settings::fog): built and kept with the volumes, lpv.fog.source, the march's source (the
// LPV light's DC coefficients and the sun's visibility from every cell, from the RSM's depth, in
// one volume: shaders/lpv/fog_source.comp); every frame, lpv.fog, the ray march that attenuates
// the composed frame and adds what the fog scatters towards the camera (shaders/lpv/fog.comp).
#include "engine/frame/gbuffer.hpp"
#include "engine/graph/node_context.hpp"
#include "engine/util/error.hpp"
#include "frame.hpp"
#include "volumes.hpp"

namespace lpv {

using eng::rg::ImageHandle;

void LpvModule::add_fog_volumes(eng::rg::RenderGraph& graph, const FramePtr& f) {
    auto& bb = graph.blackboard();
    const uint32_t n = f->settings.grid, count = f->settings.cascades;
    // The march's source, one texel per cell (shaders/lpv/fog_source.comp): one filtered fetch
    // per step instead of four. Atrium 1024x600, fog 0.02: lpv.fog took 126 ms with four, 71 with
    // one (and 2.9 for the copy; 4 interleaved runs; the same image). Built with the volumes, so
    // that a reusing frame reads the kept one and a partial build copies only its cascades.
    struct Source {
        ImageHandle acc[3], depth, out;
    };
    const Source& source = graph.add_compute_node<Source>(
        f->names("fog.source"),
        [&](eng::rg::NodeBuilder& b, Source& d) {
            for (int i = 0; i < 3; ++i) d.acc[i] = b.read(bb.image(f->names.accum[size_t(i)]));
            d.depth = b.read(bb.image(f->names.rsm_depth));
            d.out = b.write(b.create_image(f->names.fog_source, f->volume_info()));
        },
        [this, f, n, count](const Source& d, eng::rg::NodeContext& ctx) {
            const VkSampler point = point_.handle();
            ctx.bind(
                ctx.compute_pipeline("lpv/fog_source." + std::string(f->format_suffix()) + ".comp"),
                {{0, ctx.uniform(f->uniforms)},
                 {1, d.acc[0], point},
                 {2, d.acc[1], point},
                 {3, d.acc[2], point},
                 {4, d.depth, point},
                 {5, d.out}});
            ctx.dispatch_threads(n * count, n, n);
        });
    bb.put(f->names.fog_source, source.out);
}

void LpvModule::add_fog(eng::rg::RenderGraph& graph) {
    const FramePtr f = frame_for_setup("fog");
    if (!(f->settings.fog > 0.0f)) return;
    auto& bb = graph.blackboard();
    const std::string node = f->names("fog");
    const Bindings& io = f->bindings;
    const VkExtent2D r = f->resolution;
    eng::frame::check_gbuffer_image(graph, io.depth, eng::frame::kDepthFormat, r, node);
    eng::frame::check_gbuffer_image(graph, io.frame, eng::frame::kHdrFormat, r, node);
    if (!bb.has(f->names.fog_source)) {
        eng::fail(
            "{}: '{}' is not on the blackboard; add the GI (LpvModule::add) with the fog on "
            "before the fog",
            node, f->names.fog_source);
    }
    struct Data {
        ImageHandle frame, depth, source, out;
        ImageHandle half_samples;  // Resolve::Half: the march's samples
    };
    // At the resolve's resolution: at half, the march runs at one pixel of every 2x2 block and
    // a second pass gives every pixel its own attenuation (shaders/lpv/fog.comp).
    const bool half = f->settings.resolve == Resolve::Half;
    const Data& data = graph.add_multipass_node<Data>(
        node, eng::rg::NodeKind::Compute, half ? 2 : 1,
        [&](eng::rg::NodeBuilder& node_builder, Data& d) {
            eng::rg::NodeBuilder b = node_builder.pass(0);
            d.depth = b.read(bb.image(io.depth));
            d.source = b.read(bb.image(f->names.fog_source));
            if (half) {
                d.half_samples = b.write(b.create_image(
                    node + ".half",
                    eng::rg::ImageInfo::image_2d(eng::frame::kHdrFormat, (r.width + 1) / 2,
                                                 (r.height + 1) / 2)));
                b = node_builder.pass(1);
                b.read(d.depth);
                b.read(d.half_samples, eng::rg::Usage::StorageRead);
            }
            d.frame = b.read(bb.image(io.frame));
            d.out = b.write(b.create_image(
                node, eng::rg::ImageInfo::image_2d(eng::frame::kHdrFormat, r.width, r.height)));
        },
        [this, f, r, half](const Data& d, eng::rg::NodeContext& ctx) {
            const VkSampler point = point_.handle(), linear = linear_.handle();
            const auto uniforms = ctx.uniform(f->uniforms);
            std::vector<eng::rg::Binding> march{{0, uniforms},
                                                {3, d.depth, point},
                                                {4, d.source, linear},
                                                {8, half ? d.half_samples : d.out}};
            if (!half) march.push_back({1, d.frame, point});
            // The second pass gives every pixel its own attenuation, so it runs at every pixel.
            record_at_resolution(ctx, r, half, half ? "lpv/fog.half.comp" : "lpv/fog.comp", march,
                                 {"lpv/fog.upsample.comp",
                                  {{0, uniforms},
                                   {1, d.frame, point},
                                   {3, d.depth, point},
                                   {4, d.half_samples},
                                   {8, d.out}},
                                  false});
        });
    bb.put(io.frame, data.out);
}

}  // namespace lpv
