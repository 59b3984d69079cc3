#pragma once
// What the graph needs from whatever runs it. The Vulkan executor (executor.hpp) records into a
// command buffer; the null backend (null_backend.hpp) records a trace for tests without a GPU.
#include <vulkan/vulkan.h>

#include <cstddef>
#include <span>

#include "engine/graph/compiler.hpp"

namespace eng::vk {
class Context;
class PipelineCache;
}  // namespace eng::vk

namespace eng::rg {

enum class ViewKind : uint8_t {
    Default,  // the view matching the image type
    Layered,  // 2D array over the layers / slices
    Layer,    // one layer / slice as 2D
};

// A slice of per-frame uniform memory.
struct UniformSlice {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceSize offset = 0;
    VkDeviceSize size = 0;
};

// Device services for node executes; absent in the null backend.
class GpuServices {
public:
    virtual ~GpuServices() = default;
    virtual vk::Context& context() = 0;
    virtual vk::PipelineCache& pipelines() = 0;
    virtual UniformSlice uniform(const void* data, size_t size) = 0;
};

class GraphBackend {
public:
    virtual ~GraphBackend() = default;
    virtual void begin_graph(const CompiledGraph& graph) = 0;
    virtual void end_graph(const CompiledGraph& graph) = 0;
    virtual void begin_node(const CompiledGraph& graph, uint32_t node) = 0;
    virtual void end_node(const CompiledGraph& graph, uint32_t node) = 0;
    virtual void barriers(const CompiledGraph& graph, std::span<const Barrier> barriers) = 0;
    virtual void begin_rendering(const CompiledGraph& graph, const Rendering& rendering) = 0;
    virtual void end_rendering() = 0;

    virtual VkImage image(uint32_t physical) = 0;
    virtual VkImageView image_view(uint32_t physical, ViewKind kind, uint32_t layer) = 0;
    virtual VkBuffer buffer(uint32_t physical) = 0;
    virtual VkCommandBuffer command_buffer() = 0;
    virtual GpuServices* gpu() { return nullptr; }
};

// Runs a compiled graph on a backend: for each kept node, its passes' barriers, rendering scopes
// and execute. Throws eng::Error if a multi-pass node does not record its passes in order.
void execute(const CompiledGraph& graph, GraphBackend& backend);

}  // namespace eng::rg
