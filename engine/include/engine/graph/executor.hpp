#pragma once
// Runs compiled graphs on a Vulkan device. Owns per-frame command buffers, fences, timestamp
// queries, a uniform ring and the physical transient resources (kept across frames and reused by
// description, one set per frame in flight so that a frame never reuses what the GPU may still be
// reading).
//
//   GraphExecutor executor(context, pipelines);
//   executor.submit(graph.compile());   // or run(): submit and wait
//   executor.wait_idle();
//   for (const NodeTiming& t : executor.timings()) ...
//
// Or the host submits (its own command buffer, queue submission and fence):
//   const uint64_t frame = executor.record(graph.compile(), host_cmd);  // host_cmd is recording
//   ... host ends host_cmd, submits it with its fence; later, once that fence has signalled:
//   executor.completed(frame);                                         // timings, slot reuse
#include <vulkan/vulkan.h>

#include <memory>
#include <string>
#include <vector>

#include "engine/graph/compiler.hpp"

namespace eng::vk {
class Context;
class PipelineCache;
}  // namespace eng::vk

namespace eng::rg {

struct ExecutorOptions {
    uint32_t frames_in_flight = 2;
    VkDeviceSize uniform_bytes = 4u << 20;  // per frame
    bool timestamps = true;
    // How long a wait for a frame may take before the device counts as hung (and lost): a
    // driver that neither finishes nor reports VK_ERROR_DEVICE_LOST must not hang the program.
    // Generous: lavapipe takes seconds for the largest benchmark frames.
    uint64_t gpu_timeout_ns = 120'000'000'000ull;
};

struct NodeTiming {
    uint32_t node = kNone;  // index in the graph that ran
    std::string name;
    double ms = 0.0;
};

// Semaphores of a submission (swapchain acquire / present).
struct SubmitSync {
    std::vector<VkSemaphoreSubmitInfo> wait;
    std::vector<VkSemaphoreSubmitInfo> signal;
};

class GraphExecutor {
public:
    GraphExecutor(vk::Context& context, vk::PipelineCache& pipelines, ExecutorOptions options = {});
    // On a device the engine owns: waits for the device to be idle. On a lent device: waits only
    // for the executor's own submissions; host-recorded frames must have finished before.
    ~GraphExecutor();
    GraphExecutor(const GraphExecutor&) = delete;
    GraphExecutor& operator=(const GraphExecutor&) = delete;

    // Waits until this frame slot's previous submission is done (collecting its timings), records
    // the graph and submits it. A lost device (faults.hpp) is a VulkanError with
    // VK_ERROR_DEVICE_LOST, here and for every later submit().
    void submit(const CompiledGraph& graph, const SubmitSync& sync = {});
    // Waits for the frame slot the next submit() will use (before acquiring a swapchain image
    // whose semaphore that slot's last submission waited on).
    void wait_for_slot();
    // Host-owned frames: records the graph into `cmd`, a primary command buffer of the context's
    // queue family that the host has begun and will end and submit itself (with whatever waits,
    // signals and fence it likes). Returns the frame's number. The frame uses a slot like
    // submit() does (transient resources, uniform ring, timestamps), which comes round again
    // ExecutorOptions::frames_in_flight frames later: the host reports completed(number) once its
    // submission has finished, before then. Recording into a slot still in use is an eng::Error
    // that says so, not a race. Nothing is submitted or waited for here.
    uint64_t record(const CompiledGraph& graph, VkCommandBuffer cmd);
    // The host's submission of frame `number` (from record()) has finished on the GPU: its
    // timings become timings(), its slot may be reused. An unknown or repeated number is an
    // eng::Error.
    void completed(uint64_t number);
    // submit() and wait for it.
    void run(const CompiledGraph& graph);
    // Waits for every submission of the executor's own (not host-recorded frames); their timings
    // become available. Throws VulkanError if the device was lost meanwhile (Context::faults());
    // returns at once once it is lost.
    void wait_idle();

    // GPU time per node of the most recently finished frame, in execution order.
    const std::vector<NodeTiming>& timings() const { return timings_; }
    // The same, indexed by node (for dump_text); culled nodes are 0.
    std::vector<double> timings_by_node(size_t node_count) const;
    double total_ms() const;
    bool timestamps_supported() const { return timestamp_bits_ != 0; }
    uint64_t frames_submitted() const { return frame_number_; }

    vk::Context& context() { return context_; }
    vk::PipelineCache& pipelines() { return pipelines_; }

private:
    struct Frame;
    class Backend;
    void finish(Frame& frame);
    void collect(Frame& frame);
    Frame& prepare(const CompiledGraph& graph);
    void record_graph(Frame& frame, const CompiledGraph& graph, VkCommandBuffer cmd);
    void create_frame(Frame& frame, uint32_t index);
    void release_frames();

    vk::Context& context_;
    vk::PipelineCache& pipelines_;
    ExecutorOptions options_;
    uint32_t timestamp_bits_ = 0;
    std::vector<std::unique_ptr<Frame>> frames_;
    uint64_t frame_number_ = 0;
    std::vector<NodeTiming> timings_;
};

}  // namespace eng::rg
