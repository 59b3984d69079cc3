// Settings::bounces: lpv.bounce<k> re-injects the light that bounce k - 1's propagation brought
// to the geometry volume's covered faces (shaders/lpv/bounce.comp), the frame's propagator
// carries it as lpv.bounce<k>.propagate.*, and the later bounces' accumulations add up in
// lpv.bounces.* (lpv.bounce<k>.sum from the third on), apart from the first bounce's: the
// resolve masks each with its own emitters. Runs on the frame the volumes are built for (every
// cascade, or those reuse rebuilds).
#include "engine/graph/node_context.hpp"
#include "engine/util/error.hpp"
#include "frame.hpp"
#include "volumes.hpp"

namespace lpv {

using eng::rg::ImageHandle;

void LpvModule::add_bounces(eng::rg::RenderGraph& graph, const FramePtr& f) {
    auto& bb = graph.blackboard();
    const uint32_t n = f->settings.grid, count = f->settings.cascades;
    const std::string suffix = f->format_suffix();
    const std::string albedo = f->names("albedo");
    if (!bb.has(albedo)) {
        eng::fail("{}: '{}' is not on the blackboard; voxelize with Settings::bounces > 1 first",
                  f->names("bounce2"), albedo);
    }
    Names last = f->names;  // the bounce whose light is re-injected
    for (uint32_t k = 2; k <= f->settings.bounces; ++k) {
        auto bounce = std::make_shared<Frame>(*f);
        bounce->names = Names(f->names.instance + ".bounce" + std::to_string(k));
        bounce->names.gv = f->names.gv;
        struct Reinject {
            ImageHandle acc[3], gv, albedo, out[kVolumeImages];
        };
        const Reinject& re = graph.add_compute_node<Reinject>(
            bounce->names.instance,
            [&](eng::rg::NodeBuilder& b, Reinject& d) {
                for (int i = 0; i < 3; ++i) d.acc[i] = b.read(bb.image(last.accum[size_t(i)]));
                d.gv = b.read(bb.image(f->names.gv));
                d.albedo = b.read(bb.image(albedo));
                for (int i = 0; i < kVolumeImages; ++i) {
                    d.out[i] = b.write(
                        b.create_image(bounce->names.injected[size_t(i)], f->volume_info()));
                }
            },
            [this, f, n, count, suffix](const Reinject& d, eng::rg::NodeContext& ctx) {
                const VkSampler point = point_.handle();
                ctx.bind(ctx.compute_pipeline("lpv/bounce." + suffix + ".comp"),
                         {{0, ctx.uniform(f->uniforms)},
                          {1, d.acc[0], point},
                          {2, d.acc[1], point},
                          {3, d.acc[2], point},
                          {7, d.gv, point},
                          {8, d.albedo, point},
                          {9, d.out[0]},
                          {10, d.out[1]},
                          {11, d.out[2]},
                          {12, d.out[3]}});
                ctx.dispatch_threads(n * count, n, n);
            });
        for (int i = 0; i < kVolumeImages; ++i) {
            bb.put(bounce->names.injected[size_t(i)], re.out[i]);
        }
        add_propagation(graph, bounce, f->settings.propagator);
        last = bounce->names;
        if (k == 2) {
            for (int i = 0; i < kVolumeImages; ++i) {
                bb.put(f->names.bounces[size_t(i)], bb.image(bounce->names.accum[size_t(i)]));
            }
            continue;
        }
        // The later bounces so far plus this one.
        struct Sum {
            ImageHandle a[kVolumeImages], b[kVolumeImages], out[kVolumeImages];
        };
        const Sum& sum = graph.add_compute_node<Sum>(
            bounce->names("sum"),
            [&](eng::rg::NodeBuilder& b, Sum& d) {
                for (int i = 0; i < kVolumeImages; ++i) {
                    d.a[i] = b.read(bb.image(f->names.bounces[size_t(i)]));
                    d.b[i] = b.read(bb.image(bounce->names.accum[size_t(i)]));
                    d.out[i] = b.write(
                        b.create_image(bounce->names("total." + std::string(1, kVolumeSuffix[i])),
                                       f->volume_info()));
                }
            },
            [this, f, n, count, suffix](const Sum& d, eng::rg::NodeContext& ctx) {
                const VkSampler point = point_.handle();
                std::vector<eng::rg::Binding> bindings{{0, ctx.uniform(f->uniforms)}};
                for (uint32_t i = 0; i < kVolumeImages; ++i) {
                    bindings.push_back({1 + i, d.a[i], point});
                    bindings.push_back({5 + i, d.b[i], point});
                    bindings.push_back({9 + i, d.out[i]});
                }
                ctx.bind(ctx.compute_pipeline("lpv/volume_sum." + suffix + ".comp"), bindings);
                ctx.dispatch_threads(n * count, n, n);
            });
        for (int i = 0; i < kVolumeImages; ++i) bb.put(f->names.bounces[size_t(i)], sum.out[i]);
    }
}

}  // namespace lpv
