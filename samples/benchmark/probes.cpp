#include "probes.hpp"

#include <algorithm>

#include "engine/graph/executor.hpp"
#include "engine/graph/node_context.hpp"
#include "engine/vk/context.hpp"
#include "samples/timing_stats.hpp"

namespace bench {

DeviceLimits probe_device(eng::vk::Context& context, eng::vk::PipelineCache& pipelines,
                          size_t bytes, int repeats) {
    using namespace eng::rg;
    eng::vk::register_embedded_shaders(embedded_shaders());
    // The compute copy binds the whole buffer: no more than the device lets a shader see.
    bytes = std::min<size_t>(bytes, context.info().limits.maxStorageBufferRange & ~size_t(15));
    const uint32_t count = uint32_t(bytes / 16);
    constexpr uint32_t kAluThreads = 256 * 1024, kAluIterations = 512;
    GraphExecutor executor(context, pipelines);
    samples::TimingStats stats;
    for (int r = 0; r < repeats + 1; ++r) {
        RenderGraph g;
        BufferHandle src = g.create_buffer("probe.src", {bytes});
        BufferHandle dst = g.create_buffer("probe.dst", {bytes});
        BufferHandle copy = g.create_buffer("probe.copy", {bytes});
        BufferHandle alu = g.create_buffer("probe.alu.data", {VkDeviceSize(kAluThreads) * 16});
        alu = g.add_node("probe.alu.fill", NodeKind::Transfer, [&](NodeContext& ctx) {
                   vkCmdFillBuffer(ctx.cmd(), ctx.buffer(alu), 0, VK_WHOLE_SIZE, 0x3f000000u);
               }).write(alu, Usage::TransferDst);
        src = g.add_node("probe.fill", NodeKind::Transfer, [&](NodeContext& ctx) {
                   vkCmdFillBuffer(ctx.cmd(), ctx.buffer(src), 0, VK_WHOLE_SIZE, 0x3f800000u);
               }).write(src, Usage::TransferDst);
        NodeBuilder c =
            g.add_node("probe.compute-copy", NodeKind::Compute, [&, count](NodeContext& ctx) {
                ctx.bind(ctx.compute_pipeline("bench/copy.comp"), {{0, src}, {1, dst}});
                ctx.push(count);
                ctx.dispatch((count + 256 * 8 - 1) / (256 * 8));
            });
        c.read(src, Usage::StorageRead);
        g.mark_output(c.write(dst, Usage::StorageWrite));
        NodeBuilder t =
            g.add_node("probe.transfer-copy", NodeKind::Transfer, [&](NodeContext& ctx) {
                VkBufferCopy region{0, 0, bytes};
                vkCmdCopyBuffer(ctx.cmd(), ctx.buffer(src), ctx.buffer(copy), 1, &region);
            });
        t.read(src, Usage::TransferSrc);
        g.mark_output(t.write(copy, Usage::TransferDst));
        NodeBuilder a = g.add_node("probe.alu", NodeKind::Compute, [&](NodeContext& ctx) {
            ctx.bind(ctx.compute_pipeline("bench/alu.comp"), {{0, alu}});
            ctx.push(kAluIterations);
            ctx.dispatch_threads(kAluThreads);
        });
        g.mark_output(a.modify(alu, Usage::StorageReadWrite));
        executor.run(g.compile());
        if (r == 0) continue;  // warm-up
        for (const auto& timing : executor.timings()) stats.add(timing.name, timing.ms);
    }
    DeviceLimits out;
    out.bytes = bytes;
    out.compute_copy_gbps =
        2.0 * double(bytes) / (stats.node("probe.compute-copy").median * 1e-3) / 1e9;
    out.transfer_copy_gbps =
        2.0 * double(bytes) / (stats.node("probe.transfer-copy").median * 1e-3) / 1e9;
    out.alu_gflops =
        double(kAluThreads) * kAluIterations * 64.0 / (stats.node("probe.alu").median * 1e-3) / 1e9;
    return out;
}

}  // namespace bench
