#include "engine/graph/render_graph.hpp"

#include "engine/graph/compiler.hpp"
#include "engine/util/error.hpp"

namespace eng::rg {

// --- descriptions ------------------------------------------------------------------------------

ImageInfo ImageInfo::image_2d(VkFormat format, uint32_t width, uint32_t height, uint32_t layers) {
    ImageInfo info;
    info.type = VK_IMAGE_TYPE_2D;
    info.format = format;
    info.extent = {width, height, 1};
    info.array_layers = layers;
    return info;
}

ImageInfo ImageInfo::image_3d(VkFormat format, uint32_t width, uint32_t height, uint32_t depth,
                              bool layered) {
    ImageInfo info;
    info.type = VK_IMAGE_TYPE_3D;
    info.format = format;
    info.extent = {width, height, depth};
    info.layered_3d = layered;
    return info;
}

const char* lifetime_name(Lifetime lifetime) {
    switch (lifetime) {
        case Lifetime::Transient:
            return "transient";
        case Lifetime::Imported:
            return "imported";
        case Lifetime::Persistent:
            return "persistent";
    }
    return "?";
}

Attachment Attachment::cleared(float r, float g, float b, float a) {
    Attachment at;
    at.load = LoadOp::Clear;
    at.clear.color = {{r, g, b, a}};
    return at;
}

Attachment Attachment::cleared_depth(float depth) {
    Attachment at;
    at.load = LoadOp::Clear;
    at.clear.depthStencil = {depth, 0};
    return at;
}

Attachment Attachment::loaded() {
    Attachment at;
    at.load = LoadOp::Load;
    return at;
}

Attachment Attachment::blended(LoadOp load) {
    Attachment at;
    at.load = load;
    at.blend = true;
    return at;
}

// --- NodeBuilder -------------------------------------------------------------------------------

uint32_t NodeBuilder::access(uint32_t resource, ResourceKind kind, uint32_t version, Usage usage,
                             VkPipelineStageFlags2 stages, bool reads, bool writes,
                             std::optional<Attachment> attachment, const char* verb) {
    NodeDecl& node = graph_->nodes_.at(node_);
    if (resource == kNone || resource >= graph_->resources_.size()) {
        fail("node '{}' {}s an invalid {} handle (default-constructed or from another graph)",
             node.name, verb, kind == ResourceKind::Image ? "image" : "buffer");
    }
    ResourceDecl& res = graph_->resources_[resource];
    Access a;
    a.resource = resource;
    a.pass = pass_;
    a.usage = usage;
    a.stages = stages;
    a.attachment = attachment;
    if (reads) a.read_version = version;
    if (writes) {
        if (version != res.latest_version) {
            const uint32_t by = res.writers.at(res.latest_version - 1);
            fail(
                "node '{}' writes '{}' from version {}, but version {} was already written by "
                "node '{}'; write from the handle that node returned",
                node.name, res.name, version, res.latest_version, graph_->nodes_[by].name);
        }
        a.write_version = ++res.latest_version;
        res.writers.push_back(node_);
    }
    node.accesses.push_back(a);
    if (attachment) node.renders.at(pass_) = true;
    return writes ? a.write_version : version;
}

ImageHandle NodeBuilder::read(ImageHandle h, Usage usage, VkPipelineStageFlags2 stages) {
    access(h.index, ResourceKind::Image, h.version, usage, stages, true, false, std::nullopt,
           "read");
    return h;
}

BufferHandle NodeBuilder::read(BufferHandle h, Usage usage, VkPipelineStageFlags2 stages) {
    access(h.index, ResourceKind::Buffer, h.version, usage, stages, true, false, std::nullopt,
           "read");
    return h;
}

ImageHandle NodeBuilder::write(ImageHandle h, Usage usage, VkPipelineStageFlags2 stages) {
    return {h.index, access(h.index, ResourceKind::Image, h.version, usage, stages, false, true,
                            std::nullopt, "write")};
}

BufferHandle NodeBuilder::write(BufferHandle h, Usage usage, VkPipelineStageFlags2 stages) {
    return {h.index, access(h.index, ResourceKind::Buffer, h.version, usage, stages, false, true,
                            std::nullopt, "write")};
}

ImageHandle NodeBuilder::modify(ImageHandle h, Usage usage, VkPipelineStageFlags2 stages) {
    return {h.index, access(h.index, ResourceKind::Image, h.version, usage, stages, true, true,
                            std::nullopt, "modify")};
}

BufferHandle NodeBuilder::modify(BufferHandle h, Usage usage, VkPipelineStageFlags2 stages) {
    return {h.index, access(h.index, ResourceKind::Buffer, h.version, usage, stages, true, true,
                            std::nullopt, "modify")};
}

ImageHandle NodeBuilder::color(ImageHandle h, const Attachment& attachment) {
    // Blending reads the target within the pass (its access includes reads), but only a loaded
    // target depends on what an earlier node wrote: a cleared one that is blended into is new.
    const bool reads = attachment.load == LoadOp::Load;
    const Usage usage =
        reads || attachment.blend ? Usage::ColorAttachmentBlend : Usage::ColorAttachment;
    return {h.index, access(h.index, ResourceKind::Image, h.version, usage, 0, reads, true,
                            attachment, "render")};
}

ImageHandle NodeBuilder::depth(ImageHandle h, const Attachment& attachment) {
    const bool reads = attachment.load == LoadOp::Load;
    return {h.index, access(h.index, ResourceKind::Image, h.version, Usage::DepthAttachment, 0,
                            reads, true, attachment, "render")};
}

ImageHandle NodeBuilder::depth_test(ImageHandle h) {
    Attachment at;
    at.load = LoadOp::Load;
    access(h.index, ResourceKind::Image, h.version, Usage::DepthRead, 0, true, false, at,
           "depth-test");
    return h;
}

NodeBuilder& NodeBuilder::side_effect() {
    graph_->nodes_.at(node_).side_effect = true;
    return *this;
}

NodeBuilder NodeBuilder::pass(uint32_t index) const {
    const NodeDecl& node = graph_->nodes_.at(node_);
    if (index >= node.pass_count) {
        fail("node '{}' has {} passes; pass {} does not exist", node.name, node.pass_count, index);
    }
    return NodeBuilder(*graph_, node_, index);
}

ImageHandle NodeBuilder::create_image(std::string name, const ImageInfo& info) {
    return graph_->create_image(std::move(name), info);
}

BufferHandle NodeBuilder::create_buffer(std::string name, const BufferInfo& info) {
    return graph_->create_buffer(std::move(name), info);
}

// --- Blackboard --------------------------------------------------------------------------------

namespace {
std::string joined_names(const std::vector<std::string>& names) {
    std::string s;
    for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
    return s.empty() ? "(none)" : s;
}
}  // namespace

ImageHandle Blackboard::image(std::string_view name) const {
    auto it = entries_.find(name);
    if (it == entries_.end() || it->second.type() != typeid(ImageHandle)) {
        fail(
            "the blackboard has no image '{}' (published: {}); add the node that produces it "
            "first",
            name, joined_names(names()));
    }
    return std::any_cast<ImageHandle>(it->second);
}

BufferHandle Blackboard::buffer(std::string_view name) const {
    auto it = entries_.find(name);
    if (it == entries_.end() || it->second.type() != typeid(BufferHandle)) {
        fail(
            "the blackboard has no buffer '{}' (published: {}); add the node that produces it "
            "first",
            name, joined_names(names()));
    }
    return std::any_cast<BufferHandle>(it->second);
}

std::vector<std::string> Blackboard::names() const {
    std::vector<std::string> out;
    for (const auto& [name, value] : entries_) out.push_back(name);
    return out;
}

// --- RenderGraph -------------------------------------------------------------------------------

uint32_t RenderGraph::add_resource(ResourceDecl decl) {
    if (decl.name.empty()) fail("render graph resources need a name");
    resources_.push_back(std::move(decl));
    return static_cast<uint32_t>(resources_.size() - 1);
}

ImageHandle RenderGraph::create_image(std::string name, const ImageInfo& info) {
    const VkExtent3D& e = info.extent;
    if (e.width == 0 || e.height == 0 || e.depth == 0 || info.array_layers == 0 ||
        info.mip_levels == 0) {
        fail("image '{}': extent {}x{}x{}, {} layers, {} mips: all must be positive", name, e.width,
             e.height, e.depth, info.array_layers, info.mip_levels);
    }
    ResourceDecl decl;
    decl.name = std::move(name);
    decl.kind = ResourceKind::Image;
    decl.image = info;
    return {add_resource(std::move(decl)), 0};
}

BufferHandle RenderGraph::create_buffer(std::string name, const BufferInfo& info) {
    if (info.size == 0) fail("buffer '{}': size must be positive", name);
    ResourceDecl decl;
    decl.name = std::move(name);
    decl.kind = ResourceKind::Buffer;
    decl.buffer = info;
    return {add_resource(std::move(decl)), 0};
}

ImageHandle RenderGraph::import_image(std::string name, const ImportedImage& image,
                                      Lifetime lifetime) {
    if (lifetime == Lifetime::Transient) {
        fail("import_image('{}'): an imported image is Imported or Persistent", name);
    }
    ResourceDecl decl;
    decl.name = std::move(name);
    decl.kind = ResourceKind::Image;
    decl.lifetime = lifetime;
    decl.image = image.info;
    decl.imported_image = image;
    return {add_resource(std::move(decl)), 0};
}

BufferHandle RenderGraph::import_buffer(std::string name, const ImportedBuffer& buffer,
                                        Lifetime lifetime) {
    if (lifetime == Lifetime::Transient) {
        fail("import_buffer('{}'): an imported buffer is Imported or Persistent", name);
    }
    ResourceDecl decl;
    decl.name = std::move(name);
    decl.kind = ResourceKind::Buffer;
    decl.lifetime = lifetime;
    decl.buffer = buffer.info;
    decl.imported_buffer = buffer;
    return {add_resource(std::move(decl)), 0};
}

void RenderGraph::mark_output(ImageHandle h) {
    resources_.at(h.index).output = true;
}
void RenderGraph::mark_output(BufferHandle h) {
    resources_.at(h.index).output = true;
}

NodeKind NodeDecl::pass_kind(uint32_t pass) const {
    if (kind != NodeKind::Graphics) return kind;
    return pass < renders.size() && renders[pass] ? NodeKind::Graphics : NodeKind::Compute;
}

NodeBuilder RenderGraph::add_node(std::string name, NodeKind kind, ExecuteFn execute,
                                  uint32_t pass_count) {
    if (name.empty()) fail("render graph nodes need a name");
    if (pass_count == 0) fail("node '{}': a node has at least one pass", name);
    if (find_node(name) != kNone) {
        fail("node '{}' is added twice; node names identify nodes in dumps, timings and errors",
             name);
    }
    NodeDecl node;
    node.name = std::move(name);
    node.kind = kind;
    node.pass_count = pass_count;
    node.renders.assign(pass_count, false);
    node.multi_pass = pass_count > 1;
    node.execute = std::move(execute);
    nodes_.push_back(std::move(node));
    return NodeBuilder(*this, static_cast<uint32_t>(nodes_.size() - 1));
}

uint32_t RenderGraph::find_node(std::string_view name) const {
    for (uint32_t i = 0; i < nodes_.size(); ++i) {
        if (nodes_[i].name == name) return i;
    }
    return kNone;
}

uint32_t RenderGraph::find_resource(std::string_view name) const {
    for (uint32_t i = 0; i < resources_.size(); ++i) {
        if (resources_[i].name == name) return i;
    }
    return kNone;
}

CompiledGraph RenderGraph::compile() const {
    return compile(CompileOptions{});
}

CompiledGraph RenderGraph::compile(const CompileOptions& options) const {
    stages::validate(*this);
    CompiledGraph compiled;
    compiled.graph = this;
    compiled.alive = stages::cull(*this);
    compiled.order = stages::order(*this, compiled.alive);
    compiled.plan = stages::allocate(*this, compiled.order, options);
    stages::barriers(*this, compiled);
    return compiled;
}

}  // namespace eng::rg
