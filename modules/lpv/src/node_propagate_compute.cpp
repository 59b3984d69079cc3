// lpv.propagate.compute-gather and lpv.propagate.compute-scatter: the iterations as passes of one
// node, each pass one dispatch over every cascade (lavapipe splits a dispatch over its threads:
// one big dispatch keeps every core busy). The gather and the atomic scatter dispatch only the
// tiles that have work (shaders/include/lpv/tiles.glsl): before each iteration a tile pass lists
// them, and the iteration runs indirectly over the list.
#include "engine/graph/node_context.hpp"
#include "engine/util/error.hpp"
#include "lpv/lpv_module.hpp"
#include "tiles.hpp"
#include "volumes.hpp"

namespace lpv {

using eng::rg::BufferHandle;
using eng::rg::ImageHandle;
using eng::rg::Usage;

void LpvModule::add_propagate_compute_gather(eng::rg::RenderGraph& graph, const FramePtr& f) {
    auto& bb = graph.blackboard();
    const Volume injected = blackboard_volume(bb, f->names.injected);
    const uint32_t k_count = f->settings.propagations;
    if (nothing_to_propagate(bb, f->names, k_count)) return;
    const uint32_t n = f->settings.grid, count = f->settings.cascades;
    const eng::rg::ImageInfo info = f->volume_info();
    struct Data {
        std::vector<Volume> src, dst, acc;  // per iteration
        std::vector<ImageHandle> cleared;   // cleared in pass 0
        ImageHandle gv;
        TileList tiles;
    };
    // Pass 0 resets the tile flags and dispatch arguments and clears the accumulation and the
    // next volumes (only the listed tiles are written, from the first iteration on); pass 1 seeds
    // the first iteration's flags; then per iteration k a tile pass (2 + 2k) and the gather
    // (3 + 2k).
    const Data& data = graph.add_multipass_node<Data>(
        f->names("propagate.compute-gather"), eng::rg::NodeKind::Compute, 2 + 2 * k_count,
        [&](eng::rg::NodeBuilder& node, Data& d) {
            Volume ping, pong, acc;
            for (int i = 0; i < kVolumeImages; ++i) {
                ping.c[i] = graph.create_image(
                    f->names(fmt::format("gather.a.{}", kVolumeSuffix[i])), info);
                pong.c[i] = graph.create_image(
                    f->names(fmt::format("gather.b.{}", kVolumeSuffix[i])), info);
                acc.c[i] = graph.create_image(f->names.accum[size_t(i)], info);
            }
            d.gv = bb.image(f->names.gv);
            d.tiles = TileList(n, count, k_count);
            eng::rg::NodeBuilder reset = node.pass(0);
            d.tiles.declare_reset(graph, reset, *f, "gather");
            const auto clear = [&](ImageHandle& h) {
                d.cleared.push_back(h = reset.write(h, Usage::TransferDst));
            };
            for (int i = 0; i < kVolumeImages; ++i) {
                clear(acc.c[i]);
                if (k_count > 1) {  // the next volumes that an iteration reads
                    clear(ping.c[i]);
                    clear(pong.c[i]);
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
                Volume s, w, a;
                for (int i = 0; i < kVolumeImages; ++i) {
                    s.c[i] = p.read(src.c[i], Usage::StorageRead);
                    // Tiles left out of the dispatch keep what the volumes held.
                    w.c[i] = k_count > 1 ? p.modify(dst.c[i], Usage::StorageReadWrite)
                                         : p.write(dst.c[i], Usage::StorageWrite);
                    a.c[i] = p.modify(acc.c[i], Usage::StorageReadWrite);
                }
                p.read(d.gv, Usage::StorageRead);
                d.tiles.declare_run(p);
                dst = w;
                acc = a;
                d.src.push_back(s);
                d.dst.push_back(w);
                d.acc.push_back(a);
                src = w;
            }
        },
        [f, k_count](const Data& d, eng::rg::NodeContext& ctx) {
            ctx.begin_pass(0);
            d.tiles.record_reset(ctx);
            const VkClearColorValue zero{};
            const VkImageSubresourceRange all{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
            for (ImageHandle h : d.cleared) {
                vkCmdClearColorImage(ctx.cmd(), ctx.image(h), ctx.layout(h), &zero, 1, &all);
            }
            ctx.end_pass();
            const auto uniforms = ctx.uniform(f->uniforms);
            ctx.begin_pass(1);
            d.tiles.record_seed(ctx, uniforms, *f);
            ctx.end_pass();
            const std::string build = f->propagation_prefix() + std::string(f->format_suffix());
            const auto& first = ctx.compute_pipeline(std::string("lpv/propagate_gather.") +
                                                     f->propagation_prefix() + "first." +
                                                     f->format_suffix() + ".comp");
            const auto& later = ctx.compute_pipeline("lpv/propagate_gather." + build + ".comp");
            for (uint32_t k = 0; k < k_count; ++k) {
                ctx.begin_pass(2 + 2 * k);
                d.tiles.record_list(ctx, uniforms, "lpv/propagate_tiles.comp", k);
                ctx.end_pass();

                ctx.begin_pass(3 + 2 * k);
                const Volume &s = d.src[k], &t = d.dst[k], &a = d.acc[k];
                ctx.bind(k == 0 ? first : later, {{0, uniforms},
                                                  {1, s.c[0]},
                                                  {2, s.c[1]},
                                                  {3, s.c[2]},
                                                  {4, s.c[3]},
                                                  {5, d.gv},
                                                  {6, t.c[0]},
                                                  {7, t.c[1]},
                                                  {8, t.c[2]},
                                                  {9, t.c[3]},
                                                  {10, a.c[0]},
                                                  {11, a.c[1]},
                                                  {12, a.c[2]},
                                                  {13, a.c[3]},
                                                  {14, d.tiles.flags(k)},
                                                  {15, d.tiles.list(k)},
                                                  {16, d.tiles.args(k)}});
                struct {
                    uint32_t iteration, last;
                } push{k, k + 1 == k_count ? 1u : 0u};
                ctx.push(push);
                d.tiles.run(ctx, k);
                ctx.end_pass();
            }
        });
    publish_accum(bb, f->names, data.acc.back());
}

void LpvModule::add_propagate_compute_scatter(eng::rg::RenderGraph& graph, const FramePtr& f,
                                              bool slots) {
    auto& bb = graph.blackboard();
    const Volume injected = blackboard_volume(bb, f->names.injected);
    const uint32_t k_count = f->settings.propagations;
    if (nothing_to_propagate(bb, f->names, k_count)) return;
    const uint32_t n = f->settings.grid, count = f->settings.cascades;
    const VkDeviceSize cells = VkDeviceSize(n) * n * n * count,
                       bytes = cells * kCellFloats * sizeof(float);
    // Passes: load (and the atomic form's tile reset), the atomic form's tile seed, then per
    // iteration two from `first_pass` on (atomics: clear the next volume and list the tiles,
    // scatter into it; slots: scatter into per-source slots, sum them per destination), then pack.
    const uint32_t first_pass = slots ? 1 : 2, passes = first_pass + 2 * k_count + 1;
    struct Data {
        Volume injected, out;
        ImageHandle gv;
        std::vector<BufferHandle> cur, next;  // per iteration
        BufferHandle load_cur, pack_cur, acc, slots;
        TileList tiles;  // the atomic form's
    };
    // The slot form never uses atomics: float buffers whatever the device has.
    const std::string kind = slots || f->float_atomics ? "float." : "int.";
    const std::string suffix = kind + f->format_suffix() + ".comp";
    const Data& data = graph.add_multipass_node<Data>(
        f->names(slots ? "propagate.compute-scatter-slots" : "propagate.compute-scatter"),
        eng::rg::NodeKind::Compute, passes,
        [&](eng::rg::NodeBuilder& node, Data& d) {
            d.tiles = TileList(n, count, k_count);
            BufferHandle a = graph.create_buffer("lpv.scatter.a", {bytes});
            BufferHandle b = graph.create_buffer("lpv.scatter.b", {bytes});
            BufferHandle acc = graph.create_buffer("lpv.scatter.accum", {bytes});
            BufferHandle slot =
                slots ? graph.create_buffer("lpv.scatter.slots", {bytes * 6}) : BufferHandle{};
            d.gv = bb.image(f->names.gv);
            eng::rg::NodeBuilder load = node.pass(0);
            for (int i = 0; i < kVolumeImages; ++i)
                d.injected.c[i] = load.read(injected.c[i], Usage::StorageRead);
            a = load.write(a, Usage::StorageWrite);
            acc = load.write(acc, Usage::StorageWrite);
            if (!slots) {
                d.tiles.declare_reset(graph, load, *f, "scatter");
                eng::rg::NodeBuilder seed = node.pass(1);
                d.tiles.declare_seed(seed, injected);
            }
            d.load_cur = a;
            for (uint32_t k = 0; k < k_count; ++k) {
                BufferHandle& cur = (k % 2 == 0) ? a : b;
                BufferHandle& next = (k % 2 == 0) ? b : a;
                eng::rg::NodeBuilder first = node.pass(first_pass + 2 * k);
                eng::rg::NodeBuilder second = node.pass(first_pass + 2 * k + 1);
                if (slots) {
                    first.read(cur, Usage::StorageRead);
                    first.read(d.gv, Usage::StorageRead);
                    slot = first.write(slot, Usage::StorageWrite);
                    acc = first.modify(acc, Usage::StorageReadWrite);
                    second.read(slot, Usage::StorageRead);
                    next = second.write(next, Usage::StorageWrite);
                } else {
                    next = first.write(next, Usage::TransferDst);
                    d.tiles.declare_list(first);
                    second.read(cur, Usage::StorageRead);
                    second.read(d.gv, Usage::StorageRead);
                    next = second.modify(next, Usage::Atomic);
                    acc = second.modify(acc, Usage::StorageReadWrite);
                    d.tiles.declare_run(second);
                }
                d.cur.push_back(cur);
                d.next.push_back(next);
            }
            d.slots = slot;
            eng::rg::NodeBuilder pack = node.pass(passes - 1);
            d.pack_cur = pack.read(k_count % 2 == 0 ? a : b, Usage::StorageRead);
            d.acc = pack.read(acc, Usage::StorageRead);
            for (int i = 0; i < kVolumeImages; ++i) {
                d.out.c[i] =
                    pack.write(graph.create_image(f->names.accum[size_t(i)], f->volume_info()),
                               Usage::StorageWrite);
            }
        },
        [f, n, count, k_count, suffix, slots, first_pass](const Data& d,
                                                          eng::rg::NodeContext& ctx) {
            const auto uniforms = ctx.uniform(f->uniforms);
            ctx.begin_pass(0);
            ctx.bind(ctx.compute_pipeline("lpv/scatter_load." + suffix), {{0, uniforms},
                                                                          {1, d.injected.c[0]},
                                                                          {2, d.injected.c[1]},
                                                                          {3, d.injected.c[2]},
                                                                          {4, d.injected.c[3]},
                                                                          {5, d.load_cur},
                                                                          {6, d.acc}});
            ctx.dispatch_threads(n * count, n, n);
            if (!slots) d.tiles.record_reset(ctx);
            ctx.end_pass();
            if (!slots) {
                ctx.begin_pass(1);
                d.tiles.record_seed(ctx, uniforms, *f);
                ctx.end_pass();
            }
            for (uint32_t k = 0; k < k_count; ++k) {
                ctx.begin_pass(first_pass + 2 * k);
                if (slots) {
                    ctx.bind(ctx.compute_pipeline(std::string("lpv/scatter_slots.") +
                                                  f->propagation_prefix() + f->format_suffix() +
                                                  ".comp"),
                             {{0, uniforms}, {1, d.gv}, {2, d.cur[k]}, {3, d.slots}, {4, d.acc}});
                    ctx.dispatch_threads(n * count, n, n);
                } else {
                    vkCmdFillBuffer(ctx.cmd(), ctx.buffer(d.next[k]), 0, VK_WHOLE_SIZE, 0);
                    d.tiles.record_list(ctx, uniforms, "lpv/propagate_tiles.scatter.comp", k);
                }
                ctx.end_pass();
                ctx.begin_pass(first_pass + 2 * k + 1);
                if (slots) {
                    ctx.bind(ctx.compute_pipeline("lpv/scatter_sum.comp"),
                             {{0, uniforms}, {1, d.slots}, {2, d.next[k]}});
                    ctx.dispatch_threads(n * count, n, n);
                } else {
                    ctx.bind(ctx.compute_pipeline("lpv/propagate_scatter." +
                                                  std::string(f->propagation_prefix()) + suffix),
                             {{0, uniforms},
                              {1, d.gv},
                              {2, d.cur[k]},
                              {3, d.next[k]},
                              {4, d.acc},
                              {5, d.tiles.flags(k)},
                              {6, d.tiles.list(k)},
                              {7, d.tiles.args(k)}});
                    ctx.push(k);
                    d.tiles.run(ctx, k);
                }
                ctx.end_pass();
            }
            ctx.begin_pass(ctx.pass_count() - 1);
            ctx.bind(ctx.compute_pipeline("lpv/scatter_pack." + suffix), {{0, uniforms},
                                                                          {1, d.pack_cur},
                                                                          {2, d.acc},
                                                                          {3, d.out.c[0]},
                                                                          {4, d.out.c[1]},
                                                                          {5, d.out.c[2]},
                                                                          {6, d.out.c[3]}});
            ctx.dispatch_threads(n * count, n, n);
            ctx.end_pass();
        });
    publish_accum(bb, f->names, data.out);
}

}  // namespace lpv
