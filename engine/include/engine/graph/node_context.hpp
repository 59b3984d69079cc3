#pragma once
// What a node's execute sees: its resources (only those it declared: anything else throws
// naming the node and the resource), the command buffer, and helpers that bind pipelines with push
// descriptors, push constants and record dispatches and draws.
#include <vulkan/vulkan.h>

#include <initializer_list>
#include <span>
#include <string>

#include "engine/graph/backend.hpp"
#include "engine/vk/pipeline.hpp"

namespace eng::rg {

// One descriptor: a graph resource (checked against the node's declarations), a per-frame
// uniform slice, or a static resource that lives outside the graph (scene textures and buffers,
// uploaded once and never written by the graph).
struct Binding {
    uint32_t binding = 0;
    ImageHandle image;
    BufferHandle buffer;
    VkSampler sampler = VK_NULL_HANDLE;
    ViewKind view = ViewKind::Default;
    uint32_t layer = 0;
    UniformSlice uniform;
    VkImageView external_view = VK_NULL_HANDLE;
    VkImageLayout external_layout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
    VkBuffer external_buffer = VK_NULL_HANDLE;
    VkDeviceSize offset = 0;
    VkDeviceSize range = VK_WHOLE_SIZE;

    Binding(uint32_t b, ImageHandle h, VkSampler s = VK_NULL_HANDLE, ViewKind v = ViewKind::Default)
        : binding(b), image(h), sampler(s), view(v) {}
    Binding(uint32_t b, BufferHandle h) : binding(b), buffer(h) {}
    Binding(uint32_t b, UniformSlice u) : binding(b), uniform(u) {}
    static Binding texture(uint32_t b, VkImageView view, VkSampler sampler,
                           VkImageLayout layout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    static Binding static_buffer(uint32_t b, VkBuffer buffer, VkDeviceSize offset = 0,
                                 VkDeviceSize range = VK_WHOLE_SIZE);

private:
    Binding() = default;
};

class NodeContext {
public:
    NodeContext(const CompiledGraph& graph, uint32_t node, GraphBackend& backend);

    const std::string& name() const;
    uint32_t node() const { return node_; }
    uint32_t pass() const { return pass_; }
    uint32_t pass_count() const;
    VkCommandBuffer cmd() const { return backend_.command_buffer(); }

    VkImage image(ImageHandle h) const;
    VkImageView view(ImageHandle h, ViewKind kind = ViewKind::Default, uint32_t layer = 0) const;
    VkBuffer buffer(BufferHandle h) const;
    const ImageInfo& info(ImageHandle h) const;
    const BufferInfo& info(BufferHandle h) const;
    // The layout this pass uses the image in.
    VkImageLayout layout(ImageHandle h) const;
    // The current pass's rendering (graphics nodes), else null.
    const Rendering* rendering() const;

    // Multi-pass nodes record their passes in order; single-pass nodes are begun for them.
    void begin_pass(uint32_t index);
    void end_pass();
    uint32_t passes_recorded() const { return passes_done_; }
    // Closes the open pass's rendering, if any, without counting the pass: what execution does
    // when a node throws (engine/src/graph/execute.cpp).
    void abandon_pass() noexcept;

    // --- GPU helpers (throw on the null backend) -----------------------------------------
    bool has_gpu() const { return backend_.gpu() != nullptr; }
    vk::Context& device() const;
    const vk::Pipeline& compute_pipeline(std::string_view shader) const;
    // Fills the attachment formats from the current pass when the desc leaves them empty.
    const vk::Pipeline& graphics_pipeline(vk::GraphicsPipelineDesc desc) const;
    // Binds the pipeline and pushes its descriptors; every binding the pipeline declares must
    // be given.
    void bind(const vk::Pipeline& pipeline, std::initializer_list<Binding> bindings);
    // The same for a list built at record time (bindings that depend on the node's settings).
    void bind(const vk::Pipeline& pipeline, std::span<const Binding> bindings);
    // Pushes descriptors again for the bound pipeline (per-draw textures); only those given.
    void push_bindings(std::initializer_list<Binding> bindings);
    template <typename T>
    void push(const T& constants) {
        push_bytes(&constants, sizeof(T));
    }
    template <typename T>
    UniformSlice uniform(const T& data) {
        return uniform_bytes(&data, sizeof(T));
    }
    void dispatch(uint32_t x, uint32_t y = 1, uint32_t z = 1);
    // Enough workgroups of the bound pipeline's local size to cover x*y*z threads.
    void dispatch_threads(uint32_t x, uint32_t y = 1, uint32_t z = 1);
    // The workgroup counts are a VkDispatchIndirectCommand at `offset` in `args`, which the pass
    // declares as Usage::IndirectBuffer.
    void dispatch_indirect(BufferHandle args, VkDeviceSize offset = 0);
    void draw(uint32_t vertices, uint32_t instances = 1, uint32_t first_vertex = 0,
              uint32_t first_instance = 0);
    // One draw whose counts are a VkDrawIndirectCommand at `offset` in `args` (declared as
    // Usage::IndirectBuffer).
    void draw_indirect(BufferHandle args, VkDeviceSize offset = 0);
    void draw_indexed(uint32_t indices, uint32_t instances = 1, uint32_t first_index = 0,
                      int32_t vertex_offset = 0, uint32_t first_instance = 0);
    void set_viewport(float x, float y, float width, float height);

    void push_bytes(const void* data, size_t size);
    UniformSlice uniform_bytes(const void* data, size_t size);

private:
    // The access of `resource` declared for the current pass; of several (a buffer read both as
    // indirect arguments and as storage), the first with a usage `accept` takes, else the first.
    const Access* declared(uint32_t resource, const char* what,
                           bool (*accept)(Usage) = nullptr) const;
    // Checks that `args` is declared as indirect arguments and holds `bytes` at `offset`.
    void check_indirect(BufferHandle args, VkDeviceSize offset, VkDeviceSize bytes,
                        const char* verb) const;
    void write_descriptors(const vk::Pipeline& pipeline, std::span<const Binding> bindings,
                           bool require_all);
    GpuServices& gpu() const;

    const CompiledGraph& graph_;
    uint32_t node_;
    GraphBackend& backend_;
    uint32_t pass_ = 0;
    bool in_pass_ = false;
    uint32_t passes_done_ = 0;
    const vk::Pipeline* bound_ = nullptr;
};

}  // namespace eng::rg
