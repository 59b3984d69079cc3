#include "engine/graph/node_context.hpp"

#include <algorithm>

#include "engine/util/error.hpp"
#include "engine/vk/context.hpp"

namespace eng::rg {

Binding Binding::texture(uint32_t b, VkImageView view, VkSampler sampler, VkImageLayout layout) {
    Binding out;
    out.binding = b;
    out.external_view = view;
    out.sampler = sampler;
    out.external_layout = layout;
    return out;
}

Binding Binding::static_buffer(uint32_t b, VkBuffer buffer, VkDeviceSize offset,
                               VkDeviceSize range) {
    Binding out;
    out.binding = b;
    out.external_buffer = buffer;
    out.offset = offset;
    out.range = range;
    return out;
}

NodeContext::NodeContext(const CompiledGraph& graph, uint32_t node, GraphBackend& backend)
    : graph_(graph), node_(node), backend_(backend) {}

const std::string& NodeContext::name() const {
    return graph_.graph->node(node_).name;
}

uint32_t NodeContext::pass_count() const {
    return graph_.graph->node(node_).pass_count;
}

const Access* NodeContext::declared(uint32_t resource, const char* what,
                                    bool (*accept)(Usage)) const {
    const NodeDecl& node = graph_.graph->node(node_);
    if (resource >= graph_.graph->resource_count()) {
        fail("node '{}' asks for the {} of an invalid handle", node.name, what);
    }
    const Access* other_pass = nullptr;
    const Access* first = nullptr;
    for (const Access& a : node.accesses) {
        if (a.resource != resource) continue;
        if (in_pass_ && a.pass != pass_) {
            other_pass = &a;
            continue;
        }
        if (!accept || accept(a.usage)) return &a;
        if (!first) first = &a;
    }
    if (first) return first;
    const std::string& res = graph_.graph->resource(resource).name;
    if (other_pass) {
        fail(
            "node '{}' uses '{}' in pass {}, but declared it only for pass {}; declare it on "
            "builder.pass({}) in setup",
            node.name, res, pass_, other_pass->pass, pass_);
    }
    fail(
        "node '{}' uses '{}' ({}) in execute without declaring it in setup; declare the access "
        "with read()/write()/modify() so the graph can order and synchronize it",
        node.name, res, what);
}

VkImage NodeContext::image(ImageHandle h) const {
    declared(h.index, "image");
    return backend_.image(graph_.plan.physical_of[h.index]);
}

VkImageView NodeContext::view(ImageHandle h, ViewKind kind, uint32_t layer) const {
    declared(h.index, "image view");
    return backend_.image_view(graph_.plan.physical_of[h.index], kind, layer);
}

VkBuffer NodeContext::buffer(BufferHandle h) const {
    declared(h.index, "buffer");
    return backend_.buffer(graph_.plan.physical_of[h.index]);
}

const ImageInfo& NodeContext::info(ImageHandle h) const {
    declared(h.index, "description");
    return graph_.graph->resource(h.index).image;
}

const BufferInfo& NodeContext::info(BufferHandle h) const {
    declared(h.index, "description");
    return graph_.graph->resource(h.index).buffer;
}

VkImageLayout NodeContext::layout(ImageHandle h) const {
    const Access* a = declared(h.index, "layout");
    return usage_info(a->usage, graph_.graph->node(node_).pass_kind(a->pass), a->stages).layout;
}

const Rendering* NodeContext::rendering() const {
    if (!in_pass_) return nullptr;
    const Step& step = graph_.step(node_, pass_);
    return step.rendering ? &*step.rendering : nullptr;
}

void NodeContext::begin_pass(uint32_t index) {
    if (in_pass_ || index != passes_done_ || index >= pass_count()) {
        fail("node '{}': begin_pass({}) out of order (recorded {} of {} passes{})", name(), index,
             passes_done_, pass_count(), in_pass_ ? ", a pass is still open" : "");
    }
    const Step& step = graph_.step(node_, index);
    backend_.barriers(graph_, step.barriers);
    pass_ = index;
    in_pass_ = true;
    if (step.rendering) {
        backend_.begin_rendering(graph_, *step.rendering);
        if (has_gpu()) {
            set_viewport(0, 0, static_cast<float>(step.rendering->extent.width),
                         static_cast<float>(step.rendering->extent.height));
        }
    }
}

void NodeContext::end_pass() {
    if (!in_pass_) fail("node '{}': end_pass() without begin_pass()", name());
    if (graph_.step(node_, pass_).rendering) backend_.end_rendering();
    in_pass_ = false;
    ++passes_done_;
}

void NodeContext::abandon_pass() noexcept {
    if (!in_pass_) return;
    in_pass_ = false;
    try {
        if (graph_.step(node_, pass_).rendering) backend_.end_rendering();
    } catch (...) {  // already handling the node's own error
    }
}

// --- GPU helpers ---------------------------------------------------------------------------

GpuServices& NodeContext::gpu() const {
    GpuServices* services = backend_.gpu();
    if (!services) {
        fail(
            "node '{}' records GPU work, but the graph runs on a backend without a device (the "
            "null backend)",
            name());
    }
    return *services;
}

vk::Context& NodeContext::device() const {
    return gpu().context();
}

const vk::Pipeline& NodeContext::compute_pipeline(std::string_view shader) const {
    return gpu().pipelines().compute(shader);
}

const vk::Pipeline& NodeContext::graphics_pipeline(vk::GraphicsPipelineDesc desc) const {
    const Rendering* r = rendering();
    if (!r) fail("node '{}' asks for a graphics pipeline outside a rendering pass", name());
    if (desc.color_formats.empty() && desc.depth_format == VK_FORMAT_UNDEFINED) {
        for (const RenderTarget& t : r->colors) desc.color_formats.push_back(t.format);
        if (r->depth) desc.depth_format = r->depth->format;
    }
    return gpu().pipelines().graphics(desc);
}

void NodeContext::bind(const vk::Pipeline& pipeline, std::initializer_list<Binding> bindings) {
    bind(pipeline, std::span<const Binding>(bindings.begin(), bindings.size()));
}

void NodeContext::bind(const vk::Pipeline& pipeline, std::span<const Binding> bindings) {
    gpu();
    vkCmdBindPipeline(cmd(), pipeline.bind_point, pipeline.pipeline);
    bound_ = &pipeline;
    write_descriptors(pipeline, bindings, true);
}

void NodeContext::push_bindings(std::initializer_list<Binding> bindings) {
    if (!bound_) fail("node '{}' pushes descriptors before binding a pipeline", name());
    write_descriptors(*bound_, std::span<const Binding>(bindings.begin(), bindings.size()), false);
}

void NodeContext::write_descriptors(const vk::Pipeline& pipeline, std::span<const Binding> bindings,
                                    bool require_all) {
    GpuServices& services = gpu();
    VkCommandBuffer command = cmd();
    if (pipeline.bindings.empty()) return;

    const size_t n = bindings.size();
    std::vector<VkWriteDescriptorSet> writes;
    std::vector<VkDescriptorImageInfo> images(n);
    std::vector<VkDescriptorBufferInfo> buffers(n);
    writes.reserve(n);
    size_t i = 0;
    for (const Binding& b : bindings) {
        const vk::DescriptorBinding* d = pipeline.binding(b.binding);
        if (!d) {
            fail("node '{}' binds binding {}, which pipeline '{}' does not have", name(), b.binding,
                 pipeline.name);
        }
        VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        w.dstBinding = b.binding;
        w.descriptorCount = 1;
        w.descriptorType = d->type;
        switch (d->type) {
            case VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER:
            case VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE:
            case VK_DESCRIPTOR_TYPE_STORAGE_IMAGE: {
                VkDescriptorImageInfo& info = images[i];
                info.sampler = b.sampler;
                if (b.external_view) {
                    info.imageView = b.external_view;
                    info.imageLayout = d->type == VK_DESCRIPTOR_TYPE_STORAGE_IMAGE
                                           ? VK_IMAGE_LAYOUT_GENERAL
                                           : b.external_layout;
                } else {
                    if (!b.image.valid()) {
                        fail("node '{}': binding {} of '{}' is an image, but no image was given",
                             name(), b.binding, pipeline.name);
                    }
                    info.imageView = view(b.image, b.view, b.layer);
                    info.imageLayout = layout(b.image);
                    const bool storage = d->type == VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
                    if (storage != (info.imageLayout == VK_IMAGE_LAYOUT_GENERAL)) {
                        fail(
                            "node '{}': binding {} of '{}' is a {} image, but '{}' is declared "
                            "with a {} usage",
                            name(), b.binding, pipeline.name, storage ? "storage" : "sampled",
                            graph_.graph->resource(b.image.index).name,
                            storage ? "non-storage" : "storage");
                    }
                }
                if (d->type == VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER && !info.sampler) {
                    fail(
                        "node '{}': binding {} of '{}' is a combined image sampler; give a "
                        "sampler",
                        name(), b.binding, pipeline.name);
                }
                w.pImageInfo = &info;
                break;
            }
            case VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER:
            case VK_DESCRIPTOR_TYPE_STORAGE_BUFFER: {
                VkDescriptorBufferInfo& info = buffers[i];
                if (b.uniform.buffer) {
                    info = {b.uniform.buffer, b.uniform.offset, b.uniform.size};
                } else if (b.external_buffer) {
                    info = {b.external_buffer, b.offset, b.range};
                } else if (b.buffer.valid()) {
                    const bool uniform = d->type == VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
                    bool (*fits)(Usage) =
                        uniform ? +[](Usage u) { return u == Usage::Uniform; } : +[](Usage u) {
                            return u == Usage::StorageRead || u == Usage::StorageWrite ||
                                   u == Usage::StorageReadWrite || u == Usage::Atomic;
                        };
                    const Access* a = declared(b.buffer.index, "buffer", fits);
                    if (!fits(a->usage)) {
                        fail(
                            "node '{}': binding {} of '{}' is a {} buffer, but '{}' is declared "
                            "as {}",
                            name(), b.binding, pipeline.name, uniform ? "uniform" : "storage",
                            graph_.graph->resource(b.buffer.index).name, usage_name(a->usage));
                    }
                    const VkDeviceSize size = graph_.graph->resource(b.buffer.index).buffer.size;
                    const VkDeviceSize limit = uniform
                                                   ? device().info().limits.maxUniformBufferRange
                                                   : device().info().limits.maxStorageBufferRange;
                    if (size > limit) {
                        fail(
                            "node '{}': '{}' is {} bytes, more than this device lets a shader see "
                            "of a {} buffer ({} bytes, {}); make it smaller (the LPV: fewer "
                            "cascades or cells per axis)",
                            name(), graph_.graph->resource(b.buffer.index).name, size,
                            uniform ? "uniform" : "storage", limit,
                            uniform ? "maxUniformBufferRange" : "maxStorageBufferRange");
                    }
                    info = {backend_.buffer(graph_.plan.physical_of[b.buffer.index]), 0,
                            VK_WHOLE_SIZE};
                } else {
                    fail("node '{}': binding {} of '{}' is a buffer, but no buffer was given",
                         name(), b.binding, pipeline.name);
                }
                w.pBufferInfo = &info;
                break;
            }
            default:
                fail(
                    "node '{}': binding {} of '{}' has a descriptor type the engine does not "
                    "bind ({})",
                    name(), b.binding, pipeline.name, static_cast<int>(d->type));
        }
        writes.push_back(w);
        ++i;
    }
    for (const vk::DescriptorBinding& d : pipeline.bindings) {
        if (!require_all) break;
        const bool given = std::any_of(bindings.begin(), bindings.end(),
                                       [&](const Binding& b) { return b.binding == d.binding; });
        if (!given) {
            fail("node '{}' binds pipeline '{}' without binding {} ('{}')", name(), pipeline.name,
                 d.binding, d.name);
        }
    }
    services.context().cmd_push_descriptor_set(command, pipeline.bind_point, pipeline.layout, 0,
                                               static_cast<uint32_t>(writes.size()), writes.data());
}

void NodeContext::push_bytes(const void* data, size_t size) {
    if (!bound_) fail("node '{}' pushes constants before binding a pipeline", name());
    if (size < bound_->push_constant_size) {
        fail(
            "node '{}' pushes {} bytes, but pipeline '{}' declares {} bytes of push constants; "
            "the C++ struct and the GLSL block disagree",
            name(), size, bound_->name, bound_->push_constant_size);
    }
    const uint32_t bytes = (bound_->push_constant_size + 3u) & ~3u;
    vkCmdPushConstants(cmd(), bound_->layout, bound_->push_stages, 0,
                       std::min<uint32_t>(bytes, static_cast<uint32_t>(size)), data);
}

UniformSlice NodeContext::uniform_bytes(const void* data, size_t size) {
    return gpu().uniform(data, size);
}

void NodeContext::dispatch(uint32_t x, uint32_t y, uint32_t z) {
    gpu();
    if (!bound_ || bound_->bind_point != VK_PIPELINE_BIND_POINT_COMPUTE) {
        fail("node '{}' dispatches without a compute pipeline bound", name());
    }
    vkCmdDispatch(cmd(), x, y, z);
}

void NodeContext::check_indirect(BufferHandle args, VkDeviceSize offset, VkDeviceSize bytes,
                                 const char* verb) const {
    const Access* access =
        declared(args.index, "buffer", [](Usage u) { return u == Usage::IndirectBuffer; });
    if (access->usage != Usage::IndirectBuffer) {
        fail(
            "node '{}' {} from '{}', declared as {} in this pass; declare it with "
            "Usage::IndirectBuffer",
            name(), verb, graph_.graph->resource(args.index).name, usage_name(access->usage));
    }
    if (offset % 4 != 0 || offset + bytes > info(args).size) {
        fail(
            "node '{}' {} from byte {} of '{}' ({} bytes): the offset must be a multiple of 4 "
            "with {} bytes after it",
            name(), verb, offset, graph_.graph->resource(args.index).name, info(args).size, bytes);
    }
}

void NodeContext::dispatch_indirect(BufferHandle args, VkDeviceSize offset) {
    gpu();
    if (!bound_ || bound_->bind_point != VK_PIPELINE_BIND_POINT_COMPUTE) {
        fail("node '{}' dispatches without a compute pipeline bound", name());
    }
    check_indirect(args, offset, sizeof(VkDispatchIndirectCommand), "dispatches");
    vkCmdDispatchIndirect(cmd(), buffer(args), offset);
}

void NodeContext::dispatch_threads(uint32_t x, uint32_t y, uint32_t z) {
    if (!bound_) fail("node '{}' dispatches without a compute pipeline bound", name());
    const auto& l = bound_->local_size;
    dispatch((x + l[0] - 1) / l[0], (y + l[1] - 1) / l[1], (z + l[2] - 1) / l[2]);
}

void NodeContext::draw(uint32_t vertices, uint32_t instances, uint32_t first_vertex,
                       uint32_t first_instance) {
    gpu();
    if (!bound_ || bound_->bind_point != VK_PIPELINE_BIND_POINT_GRAPHICS) {
        fail("node '{}' draws without a graphics pipeline bound", name());
    }
    vkCmdDraw(cmd(), vertices, instances, first_vertex, first_instance);
}

void NodeContext::draw_indirect(BufferHandle args, VkDeviceSize offset) {
    gpu();
    if (!bound_ || bound_->bind_point != VK_PIPELINE_BIND_POINT_GRAPHICS) {
        fail("node '{}' draws without a graphics pipeline bound", name());
    }
    check_indirect(args, offset, sizeof(VkDrawIndirectCommand), "draws");
    vkCmdDrawIndirect(cmd(), buffer(args), offset, 1, sizeof(VkDrawIndirectCommand));
}

void NodeContext::draw_indexed(uint32_t indices, uint32_t instances, uint32_t first_index,
                               int32_t vertex_offset, uint32_t first_instance) {
    gpu();
    if (!bound_ || bound_->bind_point != VK_PIPELINE_BIND_POINT_GRAPHICS) {
        fail("node '{}' draws without a graphics pipeline bound", name());
    }
    vkCmdDrawIndexed(cmd(), indices, instances, first_index, vertex_offset, first_instance);
}

void NodeContext::set_viewport(float x, float y, float width, float height) {
    gpu();
    VkViewport viewport{x, y, width, height, 0.0f, 1.0f};
    vkCmdSetViewport(cmd(), 0, 1, &viewport);
    VkRect2D scissor{{static_cast<int32_t>(x), static_cast<int32_t>(y)},
                     {static_cast<uint32_t>(width), static_cast<uint32_t>(height)}};
    vkCmdSetScissor(cmd(), 0, 1, &scissor);
}

}  // namespace eng::rg
