#pragma once
// The render graph. Nodes declare in *setup* what they read and write, each access with a Usage;
// *execute* records commands and never decides a barrier. compile() runs the stages in
// compiler.hpp (validate, cull, order, allocate, barriers); execute.hpp runs the result on a
// backend (Vulkan, or the null backend of the tests).
//
//   struct Blur { ImageHandle src, dst; };
//   const Blur& blur = graph.add_compute_node<Blur>("blur",
//       [&](NodeBuilder& b, Blur& d) {
//           d.src = b.read(input);                        // Usage::Sampled
//           d.dst = b.write(b.create_image("blurred", info));  // Usage::StorageWrite
//       },
//       [](const Blur& d, NodeContext& ctx) { ... ctx.dispatch(...) ... });
//
// Writes return the resource's next version ([[nodiscard]]); reading a version ties the reader to
// its writer. write() overwrites (no dependency on earlier contents), modify() reads the previous
// version and writes the next (atomics, accumulation, blending), read() reads.
//
// Setup usually runs inside add_*_node, but a NodeBuilder stays valid for the graph's life, so
// accesses can also be declared later (wiring node sets by name). The order is then whatever the
// versions imply, and a contradiction is reported as a cycle.
#include <any>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/graph/resources.hpp"
#include "engine/graph/usage.hpp"

namespace eng::rg {

class NodeContext;
class RenderGraph;
struct CompiledGraph;
struct CompileOptions;

using ExecuteFn = std::function<void(NodeContext&)>;

// One declared access of a node (a pass of a node, for multi-pass nodes).
struct Access {
    uint32_t resource = kNone;
    uint32_t pass = 0;
    Usage usage = Usage::Sampled;
    VkPipelineStageFlags2 stages = 0;  // 0: the usage's default for the node kind
    uint32_t read_version = kNone;     // version whose contents are read
    uint32_t write_version = kNone;    // version produced
    std::optional<Attachment> attachment;
};

struct NodeDecl {
    std::string name;
    NodeKind kind = NodeKind::Compute;
    uint32_t pass_count = 1;
    // Its execute records its passes itself (begin_pass/end_pass), even when there is one.
    bool multi_pass = false;
    bool side_effect = false;
    std::vector<Access> accesses;
    std::vector<bool> renders;  // per pass: whether it declares an attachment (pass_kind)
    ExecuteFn execute;
    std::shared_ptr<void> data;

    // The kind pass `pass` records as. A graphics node's pass that declares no attachment renders
    // nothing: it is recorded outside rendering as a compute pass (its shader accesses default to
    // the compute stage, and it may copy), so that a multi-pass graphics node can prepare its
    // draws, e.g. their indirect arguments, between its render passes. (Falcor and Granite put
    // such work in a node of its own; inside the node it stays beside the draws it feeds, and
    // the CPU loop of the multi-pass node keeps one node per method in the timings.)
    NodeKind pass_kind(uint32_t pass) const;
};

struct ResourceDecl {
    std::string name;
    ResourceKind kind = ResourceKind::Image;
    Lifetime lifetime = Lifetime::Transient;
    ImageInfo image;
    BufferInfo buffer;
    std::optional<ImportedImage> imported_image;
    std::optional<ImportedBuffer> imported_buffer;
    uint32_t latest_version = 0;
    std::vector<uint32_t> writers;  // writers[v - 1] wrote version v
    bool output = false;            // mark_output: its latest version must be produced
};

class NodeBuilder {
public:
    NodeBuilder(RenderGraph& graph, uint32_t node, uint32_t pass = 0)
        : graph_(&graph), node_(node), pass_(pass) {}

    ImageHandle read(ImageHandle h, Usage usage = Usage::Sampled, VkPipelineStageFlags2 stages = 0);
    BufferHandle read(BufferHandle h, Usage usage = Usage::StorageRead,
                      VkPipelineStageFlags2 stages = 0);
    [[nodiscard]] ImageHandle write(ImageHandle h, Usage usage = Usage::StorageWrite,
                                    VkPipelineStageFlags2 stages = 0);
    [[nodiscard]] BufferHandle write(BufferHandle h, Usage usage = Usage::StorageWrite,
                                     VkPipelineStageFlags2 stages = 0);
    [[nodiscard]] ImageHandle modify(ImageHandle h, Usage usage = Usage::StorageReadWrite,
                                     VkPipelineStageFlags2 stages = 0);
    [[nodiscard]] BufferHandle modify(BufferHandle h, Usage usage = Usage::StorageReadWrite,
                                      VkPipelineStageFlags2 stages = 0);
    // Colour target in slot order of declaration. Load/blend read the previous version.
    [[nodiscard]] ImageHandle color(ImageHandle h, const Attachment& attachment = {});
    [[nodiscard]] ImageHandle depth(ImageHandle h,
                                    const Attachment& attachment = Attachment::cleared_depth());
    // Depth test without depth writes.
    ImageHandle depth_test(ImageHandle h);

    // The node is kept even when nothing reads what it writes (readbacks, presentation).
    NodeBuilder& side_effect();
    // Builder for pass `index` of a multi-pass node.
    NodeBuilder pass(uint32_t index) const;

    ImageHandle create_image(std::string name, const ImageInfo& info);
    BufferHandle create_buffer(std::string name, const BufferInfo& info);

    uint32_t node() const { return node_; }
    uint32_t pass_index() const { return pass_; }

private:
    uint32_t access(uint32_t resource, ResourceKind kind, uint32_t version, Usage usage,
                    VkPipelineStageFlags2 stages, bool reads, bool writes,
                    std::optional<Attachment> attachment, const char* verb);
    RenderGraph* graph_;
    uint32_t node_;
    uint32_t pass_;
};

// Named handles shared between modules: the G-buffer publishes "gbuffer.albedo", the GI reads it.
class Blackboard {
public:
    void put(std::string name, ImageHandle h) { entries_[std::move(name)] = h; }
    void put(std::string name, BufferHandle h) { entries_[std::move(name)] = h; }
    bool has(std::string_view name) const { return entries_.find(name) != entries_.end(); }
    ImageHandle image(std::string_view name) const;
    BufferHandle buffer(std::string_view name) const;
    std::vector<std::string> names() const;

private:
    std::map<std::string, std::any, std::less<>> entries_;
};

class RenderGraph {
public:
    RenderGraph() = default;
    RenderGraph(const RenderGraph&) = delete;
    RenderGraph& operator=(const RenderGraph&) = delete;

    ImageHandle create_image(std::string name, const ImageInfo& info);
    BufferHandle create_buffer(std::string name, const BufferInfo& info);
    ImageHandle import_image(std::string name, const ImportedImage& image,
                             Lifetime lifetime = Lifetime::Imported);
    BufferHandle import_buffer(std::string name, const ImportedBuffer& buffer,
                               Lifetime lifetime = Lifetime::Imported);
    // The resource's latest version is a result of the frame: its writers are never culled.
    void mark_output(ImageHandle h);
    void mark_output(BufferHandle h);

    // Low-level: a node whose accesses are declared through the returned builder.
    NodeBuilder add_node(std::string name, NodeKind kind, ExecuteFn execute,
                         uint32_t pass_count = 1);

    template <typename Data, typename Setup, typename Execute>
    const Data& add_compute_node(std::string name, Setup&& setup, Execute&& execute) {
        return add_typed<Data>(std::move(name), NodeKind::Compute, 1, setup, execute);
    }
    template <typename Data, typename Setup, typename Execute>
    const Data& add_graphics_node(std::string name, Setup&& setup, Execute&& execute) {
        return add_typed<Data>(std::move(name), NodeKind::Graphics, 1, setup, execute);
    }
    template <typename Data, typename Setup, typename Execute>
    const Data& add_transfer_node(std::string name, Setup&& setup, Execute&& execute) {
        return add_typed<Data>(std::move(name), NodeKind::Transfer, 1, setup, execute);
    }
    // A node whose execute records a CPU loop of `passes` passes (ctx.begin_pass(i) ...
    // ctx.end_pass()). Setup declares each pass's accesses through builder.pass(i); the graph
    // derives the barriers between passes and begins rendering for graphics passes.
    template <typename Data, typename Setup, typename Execute>
    const Data& add_multipass_node(std::string name, NodeKind kind, uint32_t passes, Setup&& setup,
                                   Execute&& execute) {
        return add_typed<Data>(std::move(name), kind, passes, setup, execute, true);
    }

    Blackboard& blackboard() { return blackboard_; }
    const Blackboard& blackboard() const { return blackboard_; }

    size_t node_count() const { return nodes_.size(); }
    size_t resource_count() const { return resources_.size(); }
    const NodeDecl& node(uint32_t index) const { return nodes_.at(index); }
    const ResourceDecl& resource(uint32_t index) const { return resources_.at(index); }
    // Index of the node / resource with that name (kNone if there is none).
    uint32_t find_node(std::string_view name) const;
    uint32_t find_resource(std::string_view name) const;

    // All stages in order; see compiler.hpp to run them one at a time.
    CompiledGraph compile() const;
    CompiledGraph compile(const CompileOptions& options) const;

private:
    friend class NodeBuilder;

    template <typename Data, typename Setup, typename Execute>
    const Data& add_typed(std::string name, NodeKind kind, uint32_t passes, Setup& setup,
                          Execute& execute, bool multi_pass = false) {
        auto data = std::make_shared<Data>();
        Data* raw = data.get();
        NodeBuilder builder = add_node(
            std::move(name), kind,
            [raw, exec = std::forward<Execute>(execute)](NodeContext& ctx) {
                exec(static_cast<const Data&>(*raw), ctx);
            },
            passes);
        nodes_.back().data = data;
        nodes_.back().multi_pass = multi_pass || passes > 1;
        setup(builder, *raw);
        return *raw;
    }

    uint32_t add_resource(ResourceDecl decl);

    std::vector<NodeDecl> nodes_;
    std::vector<ResourceDecl> resources_;
    Blackboard blackboard_;
};

}  // namespace eng::rg
