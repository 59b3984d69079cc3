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
    // submit() and wait for it.
    void run(const CompiledGraph& graph);
    // Waits for every submission; their timings become available. Throws VulkanError if the
    // device was lost meanwhile (Context::faults()); returns at once once it is lost.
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
