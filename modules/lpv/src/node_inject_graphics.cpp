// lpv.inject.graphics: VPLs and surfels into the volumes with the graphics pipeline (the paper's
// "GS" injection), as one graphics pass rendering points into the 2D-array views of the layered
// volumes.
//
// Reads rsm.flux, rsm.normal, rsm.depth and, when settings.camera_gv is on and they are on the
// blackboard, gbuffer.normal and gbuffer.depth (all with texelFetch). Writes lpv.injected.r/g/b
// (colour targets 0-2, additive blending, cleared to 0) and lpv.gv (target 3, MAX blending,
// cleared to LPV_GV_EMPTY, MAX's identity; readers treat it as empty).
//   draw 1: one point per RSM texel; the geometry shader emits a VPL point into its cell and a
//           surfel point into its GV cell (inject_rsm.geom, the maths of inject_rsm.comp).
//   draw 2: one point per `stride`-th G-buffer pixel; a surfel point into the GV cell of every
//           cascade containing it (inject_camera.geom, as inject_camera.comp).
#include "direct/direct_lighting.hpp"
#include "engine/graph/node_context.hpp"
#include "lpv/lpv_module.hpp"

namespace lpv {

using eng::rg::Attachment;
using eng::rg::ImageHandle;
namespace dn = direct::names;

namespace {

// LPV_GV_EMPTY in shaders/include/lpv/frame.glsl (exact in f16 and f32).
constexpr float kGvEmpty = -32768.0f;

VkPipelineColorBlendAttachmentState blend_max() {
    VkPipelineColorBlendAttachmentState s = eng::vk::blend_additive();
    s.colorBlendOp = s.alphaBlendOp = VK_BLEND_OP_MAX;  // factors are ignored by MAX
    return s;
}

}  // namespace

void LpvModule::add_inject_graphics(eng::rg::RenderGraph& graph) {
    auto& bb = graph.blackboard();
    const uint32_t count = settings.cascades, rsm = settings.rsm_size;
    const bool camera = settings.camera_gv && bb.has(dn::kNormal) && bb.has(dn::kDepth);
    struct Data {
        ImageHandle flux, normal, depth, gbuffer_normal, gbuffer_depth;
        ImageHandle out[4];  // r, g, b, gv
    };
    const Data& data = graph.add_graphics_node<Data>(
        "lpv.inject.graphics",
        [&](eng::rg::NodeBuilder& b, Data& d) {
            d.flux = b.read(bb.image(names::kRsmFlux));
            d.normal = b.read(bb.image(names::kRsmNormal));
            d.depth = b.read(bb.image(names::kRsmDepth));
            if (camera) {
                d.gbuffer_normal = b.read(bb.image(dn::kNormal));
                d.gbuffer_depth = b.read(bb.image(dn::kDepth));
            }
            // Declared cleared although the pipeline blends into them: a cleared target does
            // not read its previous contents (Attachment::blended would declare a read of a
            // version nobody wrote).
            for (int i = 0; i < 3; ++i) {
                d.out[i] = b.color(b.create_image(names::kInjected[i], volume_info()),
                                   Attachment::cleared());
            }
            d.out[3] = b.color(b.create_image(names::kGv, volume_info()),
                               Attachment::cleared(kGvEmpty, kGvEmpty, kGvEmpty, kGvEmpty));
        },
        [this, camera, count, rsm](const Data& d, eng::rg::NodeContext& ctx) {
            const auto uniforms = ctx.uniform(uniforms_);
            const VkSampler point = point_.handle();
            eng::vk::GraphicsPipelineDesc desc;
            desc.vertex = "lpv/inject_points.vert";
            desc.geometry = "lpv/inject_rsm.geom";
            desc.fragment = "lpv/inject_points.frag";
            desc.topology = VK_PRIMITIVE_TOPOLOGY_POINT_LIST;
            // VPLs of one cell add up; the GV keeps the largest blocker per coefficient.
            desc.blend = {eng::vk::blend_additive(), eng::vk::blend_additive(),
                          eng::vk::blend_additive(), blend_max()};
            ctx.bind(
                ctx.graphics_pipeline(desc),
                {{0, uniforms}, {1, d.flux, point}, {2, d.normal, point}, {3, d.depth, point}});
            ctx.draw(rsm * count * rsm);  // one point per RSM texel
            if (camera) {
                desc.geometry = "lpv/inject_camera.geom";
                ctx.bind(
                    ctx.graphics_pipeline(desc),
                    {{0, uniforms}, {1, d.gbuffer_normal, point}, {2, d.gbuffer_depth, point}});
                const uint32_t stride = uint32_t(uniforms_.params.y);
                const uint32_t cols = (uniforms_.resolution.x + stride - 1) / stride;
                const uint32_t rows = (uniforms_.resolution.y + stride - 1) / stride;
                ctx.draw(cols * rows);  // one point per sampled G-buffer pixel
            }
        });
    for (int i = 0; i < 3; ++i) bb.put(names::kInjected[i], data.out[i]);
    bb.put(names::kGv, data.out[3]);
}

}  // namespace lpv
