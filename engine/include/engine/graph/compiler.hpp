#pragma once
// Compilation of a RenderGraph, as separate stages that tests can run one at a time:
//
//   validate  - every access is legal: right kind of resource, usage allowed in the node kind,
//               versions that exist, attachments that agree; throws eng::Error naming node and
//               resource.
//   cull      - keeps the nodes that lead to an output (mark_output, imported resources, nodes
//               with side effects), walking backwards through the versions they read.
//   order     - topological order of the kept nodes (declaration order where free); a cycle is an
//               error that lists it.
//   allocate  - physical resources for the transients in use (transients of equal description
//               whose lifetimes do not overlap share one), imported and persistent ones as given.
//   barriers  - one batch of synchronization2 barriers before each pass, derived from the usage
//               table, plus the final transitions of imported resources.
#include <optional>
#include <string>
#include <vector>

#include "engine/graph/render_graph.hpp"

namespace eng::rg {

struct CompileOptions {
    bool alias_transients = true;
};

struct Barrier {
    uint32_t resource = kNone;  // virtual resource (for names in dumps)
    uint32_t physical = kNone;
    ResourceKind kind = ResourceKind::Image;
    VkPipelineStageFlags2 src_stages = 0;
    VkAccessFlags2 src_access = 0;
    VkPipelineStageFlags2 dst_stages = 0;
    VkAccessFlags2 dst_access = 0;
    VkImageLayout old_layout = VK_IMAGE_LAYOUT_UNDEFINED;
    VkImageLayout new_layout = VK_IMAGE_LAYOUT_UNDEFINED;
};

struct RenderTarget {
    uint32_t resource = kNone;
    uint32_t physical = kNone;
    Attachment attachment;
    VkFormat format = VK_FORMAT_UNDEFINED;
    VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;
};

struct Rendering {
    VkExtent2D extent{};
    uint32_t layer_count = 1;
    std::vector<RenderTarget> colors;
    std::optional<RenderTarget> depth;
};

struct Step {
    uint32_t node = kNone;
    uint32_t pass = 0;
    std::vector<Barrier> barriers;       // before the pass
    std::optional<Rendering> rendering;  // graphics passes
};

struct PhysicalResource {
    ResourceKind kind = ResourceKind::Image;
    Lifetime lifetime = Lifetime::Transient;
    ImageInfo image;  // with the usage flags every occupant needs in extra_usage
    BufferInfo buffer;
    std::vector<uint32_t> occupants;  // virtual resources, in order of use
};

struct ResourcePlan {
    std::vector<uint32_t> physical_of;  // per virtual resource; kNone: unused
    std::vector<uint32_t> first_step;   // per virtual resource
    std::vector<uint32_t> last_step;
    std::vector<PhysicalResource> physical;
};

struct CompiledGraph {
    const RenderGraph* graph = nullptr;  // must outlive the compiled graph
    std::vector<bool> alive;             // per node
    std::vector<uint32_t> order;         // kept nodes in execution order
    ResourcePlan plan;
    std::vector<Step> steps;                 // one per pass of each kept node, in order
    std::vector<uint32_t> node_first_step;   // per node; kNone when culled
    std::vector<Barrier> final_barriers;     // imported resources into their final state
    std::vector<ResourceState> final_state;  // per resource, after the graph

    const Step& step(uint32_t node, uint32_t pass = 0) const;
    // Where an imported resource is left (its layout for the host).
    ResourceState final_state_of(ImageHandle h) const { return final_state.at(h.index); }
    ResourceState final_state_of(BufferHandle h) const { return final_state.at(h.index); }
};

namespace stages {

void validate(const RenderGraph& graph);
std::vector<bool> cull(const RenderGraph& graph);
std::vector<uint32_t> order(const RenderGraph& graph, const std::vector<bool>& alive);
ResourcePlan allocate(const RenderGraph& graph, const std::vector<uint32_t>& order,
                      const CompileOptions& options);
// Fills steps, node_first_step, final_barriers and final_state of `compiled` from its order and
// plan.
void barriers(const RenderGraph& graph, CompiledGraph& compiled);

}  // namespace stages

// A short name for a format, for dumps and errors ("RGBA16F", "D32F"); the enum's value for others.
const char* format_name(VkFormat format);

// Text and Graphviz dumps of a compiled graph; `gpu_ms` (per node index, optional) adds times.
std::string dump_text(const CompiledGraph& compiled, const std::vector<double>* gpu_ms = nullptr);
std::string dump_graphviz(const CompiledGraph& compiled);

}  // namespace eng::rg
