#pragma once
// A backend without a device: it runs every execute and records what a GPU backend would have
// recorded, one line per event ("node inject", "barrier lpv: UNDEFINED -> GENERAL ...",
// "begin rendering 64x64x1 colors=[albedo] depth=depth"). Used by the graph tests.
#include <string>
#include <vector>

#include "engine/graph/backend.hpp"

namespace eng::rg {

class NullBackend final : public GraphBackend {
public:
    void begin_graph(const CompiledGraph& graph) override;
    void end_graph(const CompiledGraph& graph) override;
    void begin_node(const CompiledGraph& graph, uint32_t node) override;
    void end_node(const CompiledGraph& graph, uint32_t node) override;
    void barriers(const CompiledGraph& graph, std::span<const Barrier> barriers) override;
    void begin_rendering(const CompiledGraph& graph, const Rendering& rendering) override;
    void end_rendering() override;
    VkImage image(uint32_t physical) override;
    VkImageView image_view(uint32_t physical, ViewKind kind, uint32_t layer) override;
    VkBuffer buffer(uint32_t physical) override;
    VkCommandBuffer command_buffer() override { return VK_NULL_HANDLE; }

    const std::vector<std::string>& trace() const { return trace_; }
    void note(std::string line) { trace_.push_back(std::move(line)); }

private:
    std::vector<std::string> trace_;
};

}  // namespace eng::rg
