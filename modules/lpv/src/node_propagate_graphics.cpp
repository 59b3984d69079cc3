// lpv.propagate.graphics-gather and lpv.propagate.graphics-scatter: the paper's "GS" propagation.
// Each iteration is one graphics pass of a multi-pass node (a CPU loop of render passes) that
// renders into the 2D-array views of layered 3D volumes (cascades side by side along X, one layer
// per slice), ping-ponging two volume sets.
//
// Reads lpv.injected.r/g/b/m (the first iteration's source) and lpv.gv as sampled textures
// (texelFetch). Writes lpv.accum.r/g/b/m: the injected light plus every iteration's result.
//
// Per pass k, 8 colour targets: 0-3 the next volume's R, G, B and mask (cleared), 4-7 the
// accumulation's (additive blending; cleared by pass 0, loaded by the later passes).
//   gather:  N instances of one full-screen triangle, the geometry shader routes instance i to
//            layer i; each fragment is a destination cell gathering from its 6 neighbours (pass 0
//            writes injected + step into the accumulation).
//   scatter: one point per source cell of every cascade (N^3 * cascades, no vertex buffer); the
//            geometry shader emits a point per neighbour inside the cascade carrying its
//            contribution, additively blended into the next volume and the accumulation (pass 0
//            also emits a point at the source carrying the injected light, to the accumulation
//            only).
#include "engine/graph/node_context.hpp"
#include "engine/util/error.hpp"
#include "volumes.hpp"

namespace lpv {

using eng::rg::Attachment;
using eng::rg::ImageHandle;

namespace {

// What every pass of both forms reads and renders: sources as textures, the next volume and the
// accumulation as the 8 colour targets, in slot order.
struct GraphicsPropagation {
    std::vector<Volume> src;  // per pass
    ImageHandle gv;
    Volume acc;  // the last pass's accumulation
};

// Declares the K passes of a graphics propagation node. Blended targets are declared as cleared
// where a pass clears them: a cleared target does not read its previous contents, blending or
// not (Attachment::blended would declare a read of a version that, for a fresh transient, nobody
// wrote).
void declare_passes(eng::rg::RenderGraph& graph, eng::rg::NodeBuilder& node, GraphicsPropagation& d,
                    const Volume& injected, ImageHandle gv, const Frame& f, const char* prefix) {
    const uint32_t k_count = f.settings.propagations;
    const eng::rg::ImageInfo info = f.volume_info();
    Volume ping, pong, acc;
    for (int i = 0; i < kVolumeImages; ++i) {
        ping.c[i] =
            graph.create_image(f.names(fmt::format("{}.a.{}", prefix, kVolumeSuffix[i])), info);
        pong.c[i] =
            graph.create_image(f.names(fmt::format("{}.b.{}", prefix, kVolumeSuffix[i])), info);
        acc.c[i] = graph.create_image(f.names.accum[size_t(i)], info);
    }
    d.gv = gv;
    Volume src = injected;
    for (uint32_t k = 0; k < k_count; ++k) {
        eng::rg::NodeBuilder p = node.pass(k);
        Volume& dst = (k % 2 == 0) ? ping : pong;
        Volume s;
        for (int i = 0; i < kVolumeImages; ++i) s.c[i] = p.read(src.c[i]);
        p.read(d.gv);
        for (int i = 0; i < kVolumeImages; ++i) dst.c[i] = p.color(dst.c[i], Attachment::cleared());
        for (int i = 0; i < kVolumeImages; ++i) {
            acc.c[i] = p.color(acc.c[i], k == 0 ? Attachment::cleared() : Attachment::blended());
        }
        d.src.push_back(s);
        src = dst;
    }
    d.acc = acc;
}

// Records the K passes: the sources and the GV as textures; pass 0 with `first_desc` and, for
// shaders that read it, the push constant `first` set.
void record_passes(eng::rg::NodeContext& ctx, const GraphicsPropagation& d,
                   const eng::vk::GraphicsPipelineDesc& first_desc,
                   const eng::vk::GraphicsPipelineDesc& desc, VkSampler point,
                   const Uniforms& uniforms, uint32_t vertices, uint32_t instances) {
    const auto block = ctx.uniform(uniforms);
    for (uint32_t k = 0; k < ctx.pass_count(); ++k) {
        ctx.begin_pass(k);
        const Volume& s = d.src[k];
        const auto& pipeline = ctx.graphics_pipeline(k == 0 ? first_desc : desc);
        ctx.bind(pipeline, {{0, block},
                            {1, s.c[0], point},
                            {2, s.c[1], point},
                            {3, s.c[2], point},
                            {4, s.c[3], point},
                            {5, d.gv, point}});
        if (pipeline.push_constant_size > 0) ctx.push(uint32_t(k == 0 ? 1 : 0));
        ctx.draw(vertices, instances);
        ctx.end_pass();
    }
}

}  // namespace

void LpvModule::add_propagate_graphics_gather(eng::rg::RenderGraph& graph, const FramePtr& f) {
    const std::string node = f->names("propagate.graphics-gather");
    require_features(node, {eng::vk::Feature::GeometryShader, eng::vk::Feature::IndependentBlend});
    auto& bb = graph.blackboard();
    const Volume injected = blackboard_volume(bb, f->names.injected);
    const uint32_t k_count = f->settings.propagations;
    if (nothing_to_propagate(bb, f->names, k_count)) return;
    const uint32_t n = f->settings.grid;
    const GraphicsPropagation& data = graph.add_multipass_node<GraphicsPropagation>(
        node, eng::rg::NodeKind::Graphics, k_count,
        [&](eng::rg::NodeBuilder& b, GraphicsPropagation& d) {
            declare_passes(graph, b, d, injected, bb.image(f->names.gv), *f, "gather.gs");
        },
        [this, f, n](const GraphicsPropagation& d, eng::rg::NodeContext& ctx) {
            eng::vk::GraphicsPipelineDesc desc;
            desc.vertex = "lpv/layer.vert";
            desc.geometry = "lpv/layer.geom";
            desc.fragment = std::string("lpv/propagate_gather.") + f->propagation_prefix() + "frag";
            // Every fragment overwrites its cell of the next volume and adds to the accumulation.
            desc.blend.assign(kVolumeImages, eng::vk::blend_disabled());
            desc.blend.resize(2 * kVolumeImages, eng::vk::blend_additive());
            eng::vk::GraphicsPipelineDesc first = desc;
            first.fragment =
                std::string("lpv/propagate_gather.") + f->propagation_prefix() + "first.frag";
            record_passes(ctx, d, first, desc, point_.handle(), f->uniforms, 3,
                          n);  // a triangle per slice
        });
    publish_accum(bb, f->names, data.acc);
}

void LpvModule::add_propagate_graphics_scatter(eng::rg::RenderGraph& graph, const FramePtr& f) {
    const std::string node = f->names("propagate.graphics-scatter");
    require_features(node, {eng::vk::Feature::GeometryShader, eng::vk::Feature::IndependentBlend});
    auto& bb = graph.blackboard();
    const Volume injected = blackboard_volume(bb, f->names.injected);
    const uint32_t k_count = f->settings.propagations;
    if (nothing_to_propagate(bb, f->names, k_count)) return;
    const uint32_t n = f->settings.grid, count = f->settings.cascades;
    const GraphicsPropagation& data = graph.add_multipass_node<GraphicsPropagation>(
        node, eng::rg::NodeKind::Graphics, k_count,
        [&](eng::rg::NodeBuilder& b, GraphicsPropagation& d) {
            declare_passes(graph, b, d, injected, bb.image(f->names.gv), *f, "scatter.gs");
        },
        [this, f, n, count](const GraphicsPropagation& d, eng::rg::NodeContext& ctx) {
            eng::vk::GraphicsPipelineDesc desc;
            desc.vertex = "lpv/propagate_scatter.vert";
            desc.geometry =
                std::string("lpv/propagate_scatter.") + f->propagation_prefix() + "geom";
            desc.fragment = "lpv/propagate_scatter.frag";
            desc.topology = VK_PRIMITIVE_TOPOLOGY_POINT_LIST;
            // Several sources write one destination: blending sums them (in primitive order).
            desc.blend.assign(2 * kVolumeImages, eng::vk::blend_additive());
            record_passes(ctx, d, desc, desc, point_.handle(), f->uniforms, n * n * n * count,
                          1);  // a point per source cell
        });
    publish_accum(bb, f->names, data.acc);
}

}  // namespace lpv
