#include "engine/graph/null_backend.hpp"

#include <fmt/format.h>

namespace eng::rg {

void NullBackend::begin_graph(const CompiledGraph&) {
    trace_.emplace_back("begin graph");
}
void NullBackend::end_graph(const CompiledGraph&) {
    trace_.emplace_back("end graph");
}

void NullBackend::begin_node(const CompiledGraph& graph, uint32_t node) {
    trace_.push_back("node " + graph.graph->node(node).name);
}

void NullBackend::end_node(const CompiledGraph& graph, uint32_t node) {
    trace_.push_back("end " + graph.graph->node(node).name);
}

void NullBackend::barriers(const CompiledGraph& graph, std::span<const Barrier> barriers) {
    for (const Barrier& b : barriers) {
        trace_.push_back(fmt::format(
            "barrier {}: {} -> {} {}/{} -> {}/{}", graph.graph->resource(b.resource).name,
            layout_name(b.old_layout), layout_name(b.new_layout), stage_names(b.src_stages),
            access_names(b.src_access), stage_names(b.dst_stages), access_names(b.dst_access)));
    }
}

void NullBackend::begin_rendering(const CompiledGraph& graph, const Rendering& r) {
    std::string colors;
    for (const RenderTarget& t : r.colors) {
        colors += (colors.empty() ? "" : ",") + graph.graph->resource(t.resource).name;
    }
    trace_.push_back(fmt::format("begin rendering {}x{}x{} colors=[{}] depth={}", r.extent.width,
                                 r.extent.height, r.layer_count, colors,
                                 r.depth ? graph.graph->resource(r.depth->resource).name : "-"));
}

void NullBackend::end_rendering() {
    trace_.emplace_back("end rendering");
}

// Distinct fake handles, so tests can tell physical resources apart.
VkImage NullBackend::image(uint32_t physical) {
    return reinterpret_cast<VkImage>(static_cast<uintptr_t>(0x1000 + physical));
}

VkImageView NullBackend::image_view(uint32_t physical, ViewKind kind, uint32_t layer) {
    return reinterpret_cast<VkImageView>(static_cast<uintptr_t>(
        0x2000 + physical * 0x100 + static_cast<uint32_t>(kind) * 0x40 + layer));
}

VkBuffer NullBackend::buffer(uint32_t physical) {
    return reinterpret_cast<VkBuffer>(static_cast<uintptr_t>(0x3000 + physical));
}

}  // namespace eng::rg
