// lpv.propagate.graphics-gather and lpv.propagate.graphics-scatter: the paper's "GS" propagation.
// Each iteration is one graphics pass of a multi-pass node (a CPU loop of render passes) that
// renders into the 2D-array views of layered 3D volumes (cascades side by side along X, one layer
// per slice), ping-ponging two volume sets.
//
// Reads lpv.injected.r/g/b/m (the first iteration's source) and lpv.gv as storage images
// (imageLoad: on llvmpipe a texelFetch goes through the whole sampling path, which made the
// gather 1.4x slower). Writes lpv.accum.r/g/b/m: the injected light plus every iteration's result.
//
// Like the compute propagators, each iteration draws only the tiles that have work (tiles.hpp):
// pass 0 resets the tile flags, pass 1 flags the tiles that hold injected light, then per
// iteration k a tile pass (2 + 2k, a compute dispatch outside rendering) lists them as the
// instances of an indirect draw, and the render pass (3 + 2k) draws it. Measured on the atrium
// (1024x600, 8 propagations, lavapipe): the scatter took 320 ms drawing a point per cell, 220 ms
// drawing the listed tiles; the gather 142 ms drawing every slice, 135 ms drawing the listed tiles
// and 100 ms reading the volumes as storage images.
//
// Per render pass k, 8 colour targets: 0-3 the next volume's R, G, B and mask, 4-7 the
// accumulation's (additive blending; the gather's cleared by its first render pass, the
// scatter's copied, both loaded by the later passes).
//   gather:  one quad per listed tile (propagate_tile.vert; the geometry shader routes it to its
//            layer); each fragment is a destination cell gathering from its 6 neighbours (pass 0
//            writes injected + step into the accumulation). The next volume is loaded from
//            iteration 3 on: a tile left out keeps what the volume held, dark (the tile pass
//            lists the tiles that still hold light of two iterations ago, as the compute gather's).
//   scatter: 64 points per listed tile (propagate_scatter.vert: the tiles whose cells hold
//            light), one per source cell; the geometry shader emits a point per neighbour inside
//            the cascade carrying its contribution, additively blended into the next volume
//            (cleared) and the accumulation, which pass 0 starts as a copy of the injected light.
// The fragments flag the tiles they bring light to for the next iteration's list.
#include "engine/graph/node_context.hpp"
#include "engine/util/error.hpp"
#include "tiles.hpp"
#include "volumes.hpp"

namespace lpv {

using eng::rg::Attachment;
using eng::rg::ImageHandle;
using eng::rg::Usage;

namespace {

// Which graphics propagation: the gather's tiles also read their neighbours' flags and keep the
// next volume's stale tiles listed; the scatter's clear the next volume every pass.
enum class Form { Gather, Scatter };

// What every render pass of both forms reads and renders: the sources as storage images, the
// next volume and the accumulation as the 8 colour targets, in slot order; and the tiles.
struct GraphicsPropagation {
    std::vector<Volume> src;  // per iteration
    ImageHandle gv;
    Volume acc;  // the last iteration's accumulation
    TileList tiles;
    Volume copy_from, copy_to;  // the scatter's: the injected light into the accumulation
};

// Points per tile of the scatter, vertices of the gather's quad (a strip).
constexpr uint32_t kScatterTilePoints = 64, kGatherTileVertices = 4;

// Declares the reset and seed passes and per iteration its tile pass and render pass. Blended
// targets are declared as cleared where a pass clears them: a cleared target does not read its
// previous contents, blending or not (Attachment::blended would declare a read of a version that,
// for a fresh transient, nobody wrote).
void declare_passes(eng::rg::RenderGraph& graph, eng::rg::NodeBuilder& node, GraphicsPropagation& d,
                    const Volume& injected, ImageHandle gv, const Frame& f, Form form,
                    const char* prefix) {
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
    d.tiles = TileList(f.settings.grid, f.settings.cascades, k_count, TileRun::Draw,
                       form == Form::Gather ? kGatherTileVertices : kScatterTilePoints);
    eng::rg::NodeBuilder reset = node.pass(0);
    d.tiles.declare_reset(graph, reset, f, prefix);
    if (form == Form::Scatter) {  // the accumulation starts as a copy of the injected light
        for (int i = 0; i < kVolumeImages; ++i) {
            d.copy_from.c[i] = reset.read(injected.c[i], Usage::TransferSrc);
            acc.c[i] = d.copy_to.c[i] = reset.write(acc.c[i], Usage::TransferDst);
        }
    }
    eng::rg::NodeBuilder seed = node.pass(1);
    d.tiles.declare_seed(seed, injected);
    Volume src = injected;
    for (uint32_t k = 0; k < k_count; ++k) {
        eng::rg::NodeBuilder list = node.pass(2 + 2 * k);
        d.tiles.declare_list(list);
        eng::rg::NodeBuilder p = node.pass(3 + 2 * k);
        Volume& dst = (k % 2 == 0) ? ping : pong;
        Volume s;
        for (int i = 0; i < kVolumeImages; ++i) s.c[i] = p.read(src.c[i], Usage::StorageRead);
        p.read(d.gv, Usage::StorageRead);
        // The gather keeps the next volume's unlisted tiles from iteration 3 on (the first two
        // passes find it fresh).
        const bool keep = form == Form::Gather && k >= 2;
        for (int i = 0; i < kVolumeImages; ++i) {
            dst.c[i] = p.color(dst.c[i], keep ? Attachment::blended() : Attachment::cleared());
        }
        const bool fresh = form == Form::Gather && k == 0;
        for (int i = 0; i < kVolumeImages; ++i) {
            acc.c[i] = p.color(acc.c[i], fresh ? Attachment::cleared() : Attachment::blended());
        }
        d.tiles.declare_run(p, VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT,
                            VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT);
        d.src.push_back(s);
        src = dst;
    }
    d.acc = acc;
}

// Records the passes: the sources and the GV as storage images; iteration 0 with `first_desc`.
void record_passes(eng::rg::NodeContext& ctx, const GraphicsPropagation& d, const Frame& f,
                   const eng::vk::GraphicsPipelineDesc& first_desc,
                   const eng::vk::GraphicsPipelineDesc& desc, Form form) {
    const auto block = ctx.uniform(f.uniforms);
    ctx.begin_pass(0);
    d.tiles.record_reset(ctx);
    if (form == Form::Scatter) {
        const eng::rg::ImageInfo& info = ctx.info(d.copy_to.c[0]);
        VkImageCopy region{};
        region.srcSubresource = region.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.extent = info.extent;
        for (int i = 0; i < kVolumeImages; ++i) {
            vkCmdCopyImage(ctx.cmd(), ctx.image(d.copy_from.c[i]), ctx.layout(d.copy_from.c[i]),
                           ctx.image(d.copy_to.c[i]), ctx.layout(d.copy_to.c[i]), 1, &region);
        }
    }
    ctx.end_pass();
    ctx.begin_pass(1);
    d.tiles.record_seed(ctx, block, f);
    ctx.end_pass();
    const std::string tiles = form == Form::Gather ? "lpv/propagate_tiles.draw.comp"
                                                   : "lpv/propagate_tiles.scatter.draw.comp";
    for (uint32_t k = 0; k < f.settings.propagations; ++k) {
        ctx.begin_pass(2 + 2 * k);
        d.tiles.record_list(ctx, block, tiles, k);
        ctx.end_pass();
        ctx.begin_pass(3 + 2 * k);
        const Volume& s = d.src[k];
        ctx.bind(ctx.graphics_pipeline(k == 0 ? first_desc : desc), {{0, block},
                                                                     {1, s.c[0]},
                                                                     {2, s.c[1]},
                                                                     {3, s.c[2]},
                                                                     {4, s.c[3]},
                                                                     {5, d.gv},
                                                                     {6, d.tiles.flags(k)},
                                                                     {7, d.tiles.list(k)}});
        ctx.push(k);
        d.tiles.run(ctx, k);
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
    const GraphicsPropagation& data = graph.add_multipass_node<GraphicsPropagation>(
        node, eng::rg::NodeKind::Graphics, 2 + 2 * k_count,
        [&](eng::rg::NodeBuilder& b, GraphicsPropagation& d) {
            declare_passes(graph, b, d, injected, bb.image(f->names.gv), *f, Form::Gather,
                           "gather.gs");
        },
        [f](const GraphicsPropagation& d, eng::rg::NodeContext& ctx) {
            eng::vk::GraphicsPipelineDesc desc;
            desc.vertex = "lpv/propagate_tile.vert";
            desc.geometry = "lpv/layer.geom";
            desc.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_STRIP;
            const std::string build = f->propagation_prefix() + std::string(f->format_suffix());
            desc.fragment = "lpv/propagate_gather." + build + ".frag";
            // Every fragment overwrites its cell of the next volume and adds to the accumulation.
            desc.blend.assign(kVolumeImages, eng::vk::blend_disabled());
            desc.blend.resize(2 * kVolumeImages, eng::vk::blend_additive());
            eng::vk::GraphicsPipelineDesc first = desc;
            first.fragment = std::string("lpv/propagate_gather.") + f->propagation_prefix() +
                             "first." + f->format_suffix() + ".frag";
            record_passes(ctx, d, *f, first, desc, Form::Gather);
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
    const GraphicsPropagation& data = graph.add_multipass_node<GraphicsPropagation>(
        node, eng::rg::NodeKind::Graphics, 2 + 2 * k_count,
        [&](eng::rg::NodeBuilder& b, GraphicsPropagation& d) {
            declare_passes(graph, b, d, injected, bb.image(f->names.gv), *f, Form::Scatter,
                           "scatter.gs");
        },
        [f](const GraphicsPropagation& d, eng::rg::NodeContext& ctx) {
            eng::vk::GraphicsPipelineDesc desc;
            desc.vertex = std::string("lpv/propagate_scatter.") + f->format_suffix() + ".vert";
            desc.geometry = std::string("lpv/propagate_scatter.") + f->propagation_prefix() +
                            f->format_suffix() + ".geom";
            desc.fragment = "lpv/propagate_scatter.frag";
            desc.topology = VK_PRIMITIVE_TOPOLOGY_POINT_LIST;
            // Several sources write one destination: blending sums them (in primitive order).
            desc.blend.assign(2 * kVolumeImages, eng::vk::blend_additive());
            record_passes(ctx, d, *f, desc, desc, Form::Scatter);
        });
    publish_accum(bb, f->names, data.acc);
}

}  // namespace lpv
