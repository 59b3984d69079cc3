// lpv.inject.compute: VPLs and surfels into the volumes with compute shaders, as one node of
// passes: 0 clear the buffers, 1 the RSM's VPLs (atomic add) and surfels (atomic max), 2 the
// camera's G-buffer surfels (atomic max), 3 pack the buffers into the volume images.
#include "direct/direct_lighting.hpp"
#include "engine/graph/node_context.hpp"
#include "lpv/lpv_module.hpp"

namespace lpv {

using eng::rg::BufferHandle;
using eng::rg::ImageHandle;
using eng::rg::Usage;
namespace dn = direct::names;

void LpvModule::add_inject_compute(eng::rg::RenderGraph& graph) {
    auto& bb = graph.blackboard();
    const uint32_t n = settings.grid, count = settings.cascades;
    const VkDeviceSize cells = VkDeviceSize(n) * n * n * count;
    const bool camera = settings.camera_gv && bb.has(dn::kNormal) && bb.has(dn::kDepth);
    const uint32_t passes = camera ? 4 : 3;
    struct Data {
        ImageHandle flux, normal, depth, gbuffer_normal, gbuffer_depth;
        BufferHandle sh, gv;
        ImageHandle out[4];  // r, g, b, gv
    };
    const bool floats = float_atomics();
    const std::string inject_shader =
        floats ? "lpv/inject_rsm.float.comp" : "lpv/inject_rsm.int.comp";
    const std::string pack_shader =
        std::string("lpv/inject_pack.") + (floats ? "float." : "int.") + format_suffix() + ".comp";
    const Data& data = graph.add_multipass_node<Data>(
        "lpv.inject.compute", eng::rg::NodeKind::Compute, passes,
        [&](eng::rg::NodeBuilder& node, Data& d) {
            BufferHandle sh = graph.create_buffer("lpv.inject.sh", {cells * 12 * 4});
            BufferHandle gv = graph.create_buffer("lpv.inject.gv", {cells * 4 * 4});
            eng::rg::NodeBuilder clear = node.pass(0);
            sh = clear.write(sh, Usage::TransferDst);
            gv = clear.write(gv, Usage::TransferDst);
            eng::rg::NodeBuilder rsm = node.pass(1);
            d.flux = rsm.read(bb.image(names::kRsmFlux));
            d.normal = rsm.read(bb.image(names::kRsmNormal));
            d.depth = rsm.read(bb.image(names::kRsmDepth));
            sh = rsm.modify(sh, Usage::Atomic);
            gv = rsm.modify(gv, Usage::Atomic);
            if (camera) {
                eng::rg::NodeBuilder cam = node.pass(2);
                d.gbuffer_normal = cam.read(bb.image(dn::kNormal));
                d.gbuffer_depth = cam.read(bb.image(dn::kDepth));
                gv = cam.modify(gv, Usage::Atomic);
            }
            eng::rg::NodeBuilder pack = node.pass(passes - 1);
            d.sh = pack.read(sh, Usage::StorageRead);
            d.gv = pack.read(gv, Usage::StorageRead);
            const char* out_names[4] = {names::kInjected[0], names::kInjected[1],
                                        names::kInjected[2], names::kGv};
            for (int i = 0; i < 4; ++i)
                d.out[i] = pack.write(graph.create_image(out_names[i], volume_info()));
        },
        [this, camera, n, count, inject_shader, pack_shader](const Data& d,
                                                             eng::rg::NodeContext& ctx) {
            const auto uniforms = ctx.uniform(uniforms_);
            ctx.begin_pass(0);
            vkCmdFillBuffer(ctx.cmd(), ctx.buffer(d.sh), 0, VK_WHOLE_SIZE, 0);
            vkCmdFillBuffer(ctx.cmd(), ctx.buffer(d.gv), 0, VK_WHOLE_SIZE, 0);
            ctx.end_pass();

            ctx.begin_pass(1);
            ctx.bind(ctx.compute_pipeline(inject_shader), {{0, uniforms},
                                                           {1, d.flux, point_.handle()},
                                                           {2, d.normal, point_.handle()},
                                                           {3, d.depth, point_.handle()},
                                                           {4, d.sh},
                                                           {5, d.gv}});
            ctx.dispatch_threads(settings.rsm_size * count, settings.rsm_size);
            ctx.end_pass();

            if (camera) {
                ctx.begin_pass(2);
                ctx.bind(ctx.compute_pipeline("lpv/inject_camera.comp"),
                         {{0, uniforms},
                          {1, d.gbuffer_normal, point_.handle()},
                          {2, d.gbuffer_depth, point_.handle()},
                          {3, d.gv}});
                const uint32_t stride = uint32_t(uniforms_.params.y);
                ctx.dispatch_threads((uniforms_.resolution.x + stride - 1) / stride,
                                     (uniforms_.resolution.y + stride - 1) / stride);
                ctx.end_pass();
            }

            ctx.begin_pass(ctx.pass_count() - 1);
            ctx.bind(ctx.compute_pipeline(pack_shader), {{0, uniforms},
                                                         {1, d.sh},
                                                         {2, d.gv},
                                                         {3, d.out[0]},
                                                         {4, d.out[1]},
                                                         {5, d.out[2]},
                                                         {6, d.out[3]}});
            ctx.dispatch_threads(n * count, n, n);
            ctx.end_pass();
        });
    for (int i = 0; i < 3; ++i) bb.put(names::kInjected[i], data.out[i]);
    bb.put(names::kGv, data.out[3]);
}

}  // namespace lpv
