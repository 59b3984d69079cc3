// lpv.inject.graphics: the RSM's VPLs into the light volumes with the graphics pipeline (the
// paper's "GS" injection), as one graphics pass rendering points into the 2D-array views of the
// layered volumes.
//
// Reads rsm.vpl.flux, .normal, .depth (texelFetch). Writes lpv.injected.r/g/b/m (colour targets
// 0-3, additive blending, cleared to 0): one point per VPL texel, every slot of every block
// (and per point of each
// cascade's emitter set, lpv/emitters.hpp), which the geometry shader places
// in the VPL's cell (inject_rsm.geom, the maths of inject_rsm.comp), or, where the device can
// write gl_Layer from a vertex shader, the vertex shader itself (inject_points_layer.vert). The
// geometry volume comes from lpv.voxelize.
#include "engine/graph/node_context.hpp"
#include "engine/vk/context.hpp"
#include "frame.hpp"
#include "volumes.hpp"

namespace lpv {

using eng::rg::Attachment;
using eng::rg::ImageHandle;

void LpvModule::add_inject_graphics(eng::rg::RenderGraph& graph, const FramePtr& f) {
    const std::string node = f->names("inject.graphics");
    // The vertex-shader form places the points itself; the other needs a geometry shader.
    if (!context_.has(eng::vk::Feature::ShaderOutputLayer)) {
        require_features(node, {eng::vk::Feature::GeometryShader});
    }
    auto& bb = graph.blackboard();
    struct Data {
        ImageHandle flux, normal, depth;
        ImageHandle transmitted;         // Settings::translucency
        ImageHandle out[kVolumeImages];  // r, g, b, m
    };
    const bool translucency = f->settings.translucency;
    const std::string variant =
        std::string(translucency ? ".translucency" : "") + (f->emitters ? ".emission" : "");
    const Data& data = graph.add_graphics_node<Data>(
        node,
        [&](eng::rg::NodeBuilder& b, Data& d) {
            d.flux = b.read(bb.image(f->names.vpl_flux));
            d.normal = b.read(bb.image(f->names.vpl_normal));
            d.depth = b.read(bb.image(f->names.vpl_depth));
            if (translucency) d.transmitted = b.read(bb.image(f->names.vpl_transmitted));
            // Declared cleared although the pipeline blends into them: a cleared target does
            // not read its previous contents (Attachment::blended would declare a read of a
            // version nobody wrote).
            for (int i = 0; i < kVolumeImages; ++i) {
                d.out[i] = b.color(b.create_image(f->names.injected[size_t(i)], f->volume_info()),
                                   Attachment::cleared());
            }
        },
        [this, f, translucency, variant](const Data& d, eng::rg::NodeContext& ctx) {
            const VkSampler point = point_.handle();
            eng::vk::GraphicsPipelineDesc desc;
            // A vertex shader that writes gl_Layer where the device allows it: llvmpipe runs a
            // geometry shader per point several times slower than the vertex shader alone.
            if (context_.has(eng::vk::Feature::ShaderOutputLayer)) {
                desc.vertex = "lpv/inject_points_layer" + variant + ".vert";
            } else {
                desc.vertex = "lpv/inject_points.vert";
                desc.geometry = "lpv/inject_rsm" + variant + ".geom";
            }
            desc.fragment = "lpv/inject_points.frag";
            desc.topology = VK_PRIMITIVE_TOPOLOGY_POINT_LIST;
            desc.blend.assign(kVolumeImages, eng::vk::blend_additive());  // VPLs of a cell add up
            std::vector<eng::rg::Binding> bindings{{0, ctx.uniform(f->uniforms)},
                                                   {1, d.flux, point},
                                                   {2, d.normal, point},
                                                   {3, d.depth, point}};
            if (translucency) bindings.push_back({4, d.transmitted, point});
            if (f->emitters) {
                bindings.push_back(
                    eng::rg::Binding::static_buffer(5, f->emitters->buffer.handle()));
            }
            ctx.bind(ctx.graphics_pipeline(desc), bindings);
            // One point per VPL texel, with translucency one more for its other side, then each
            // cascade's emitter points (lpv/inject_point.glsl).
            ctx.draw(f->inject_points());
        });
    for (int i = 0; i < kVolumeImages; ++i) bb.put(f->names.injected[size_t(i)], data.out[i]);
}

}  // namespace lpv
