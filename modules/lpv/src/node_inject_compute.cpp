// lpv.inject.compute: the RSM's VPLs into the light volumes with compute shaders, as one node of
// passes: 0 clear the buffer, 1 the VPLs (atomic adds of coefficients and emitter masks: float
// atomics, or fixed point), and the emitters' points where the frame has any, 2 pack the buffer
// into the volume images. The geometry volume comes from lpv.voxelize.
#include "engine/graph/node_context.hpp"
#include "frame.hpp"
#include "volumes.hpp"

namespace lpv {

using eng::rg::BufferHandle;
using eng::rg::ImageHandle;
using eng::rg::Usage;

void LpvModule::add_inject_compute(eng::rg::RenderGraph& graph, const FramePtr& f) {
    auto& bb = graph.blackboard();
    const uint32_t n = f->settings.grid, count = f->settings.cascades;
    const VkDeviceSize cells = VkDeviceSize(n) * n * n * count;
    struct Data {
        ImageHandle flux, normal, depth;
        ImageHandle transmitted;  // Settings::translucency
        BufferHandle sh;
        ImageHandle out[kVolumeImages];  // r, g, b, m
    };
    const std::string kind = f->atomics_kind();
    const bool translucency = f->settings.translucency;
    const std::string inject_shader = "lpv/inject_rsm." + kind +
                                      (translucency ? "translucency." : "") +
                                      (f->emitters ? "emission." : "") + "comp";
    const std::string pack_shader = "lpv/inject_pack." + kind + f->format_suffix() + ".comp";
    const Data& data = graph.add_multipass_node<Data>(
        f->names("inject.compute"), eng::rg::NodeKind::Compute, 3,
        [&](eng::rg::NodeBuilder& node, Data& d) {
            BufferHandle sh =
                graph.create_buffer(f->names("inject.sh"), {cells * kCellFloats * sizeof(float)});
            sh = node.pass(0).write(sh, Usage::TransferDst);
            eng::rg::NodeBuilder rsm = node.pass(1);
            d.flux = rsm.read(bb.image(f->names.vpl_flux));
            d.normal = rsm.read(bb.image(f->names.vpl_normal));
            d.depth = rsm.read(bb.image(f->names.vpl_depth));
            if (translucency) d.transmitted = rsm.read(bb.image(f->names.vpl_transmitted));
            sh = rsm.modify(sh, Usage::Atomic);
            eng::rg::NodeBuilder pack = node.pass(2);
            d.sh = pack.read(sh, Usage::StorageRead);
            for (int i = 0; i < kVolumeImages; ++i) {
                d.out[i] =
                    pack.write(graph.create_image(f->names.injected[size_t(i)], f->volume_info()));
            }
        },
        [this, f, n, count, inject_shader, pack_shader, translucency](const Data& d,
                                                                      eng::rg::NodeContext& ctx) {
            const auto uniforms = ctx.uniform(f->uniforms);
            ctx.begin_pass(0);
            vkCmdFillBuffer(ctx.cmd(), ctx.buffer(d.sh), 0, VK_WHOLE_SIZE, 0);
            ctx.end_pass();

            ctx.begin_pass(1);
            std::vector<eng::rg::Binding> rsm{{0, uniforms},
                                              {1, d.flux, point_.handle()},
                                              {2, d.normal, point_.handle()},
                                              {3, d.depth, point_.handle()},
                                              {4, d.sh}};
            if (translucency) rsm.push_back({5, d.transmitted, point_.handle()});
            if (f->emitters) {
                rsm.push_back(eng::rg::Binding::static_buffer(6, f->emitters->buffer.handle()));
            }
            ctx.bind(ctx.compute_pipeline(inject_shader), rsm);
            ctx.dispatch_threads(f->settings.rsm_size * count, f->settings.rsm_size);
            ctx.end_pass();

            ctx.begin_pass(2);
            ctx.bind(ctx.compute_pipeline(pack_shader), {{0, uniforms},
                                                         {1, d.sh},
                                                         {2, d.out[0]},
                                                         {3, d.out[1]},
                                                         {4, d.out[2]},
                                                         {5, d.out[3]}});
            ctx.dispatch_threads(n * count, n, n);
            ctx.end_pass();
        });
    for (int i = 0; i < kVolumeImages; ++i) bb.put(f->names.injected[size_t(i)], data.out[i]);
}

}  // namespace lpv
