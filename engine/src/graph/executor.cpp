#include "engine/graph/executor.hpp"

#include <algorithm>
#include <cstring>

#include "engine/graph/backend.hpp"
#include "engine/util/error.hpp"
#include "engine/vk/check.hpp"
#include "engine/vk/context.hpp"
#include "engine/vk/pipeline.hpp"
#include "engine/vk/resources.hpp"

namespace eng::rg {
namespace {

VkAttachmentLoadOp load_op(LoadOp op) {
    switch (op) {
        case LoadOp::Clear:
            return VK_ATTACHMENT_LOAD_OP_CLEAR;
        case LoadOp::Load:
            return VK_ATTACHMENT_LOAD_OP_LOAD;
        case LoadOp::DontCare:
            return VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    }
    return VK_ATTACHMENT_LOAD_OP_LOAD;
}

}  // namespace

// Transient resources survive across frames of a slot and are handed out by description.
struct PooledImage {
    ImageInfo info;
    std::unique_ptr<vk::Image> image;
    uint64_t last_used = 0;
    bool taken = false;
};
struct PooledBuffer {
    BufferInfo info;
    std::unique_ptr<vk::Buffer> buffer;
    uint64_t last_used = 0;
    bool taken = false;
};

// What a physical resource resolves to in one submission.
struct BoundImage {
    VkImage image = VK_NULL_HANDLE;
    VkImageView view = VK_NULL_HANDLE;
    VkImageView layered = VK_NULL_HANDLE;
    vk::Image* owned = nullptr;  // transients: the engine's image (layer views on demand)
    ImageInfo info;
    std::string name;
};

struct GraphExecutor::Frame {
    VkCommandPool pool = VK_NULL_HANDLE;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    bool pending = false;     // submitted (or recorded for the host) and not yet finished
    bool host_owned = false;  // recorded into a host command buffer: the host reports completion
    uint64_t number = 0;      // of the frame last submitted from this slot (1, 2, ...)
    VkQueryPool queries = VK_NULL_HANDLE;
    uint32_t query_capacity = 0;
    std::vector<std::pair<uint32_t, std::string>> timed;  // nodes, in the order of their queries
    std::unique_ptr<vk::Buffer> uniforms;
    VkDeviceSize uniform_offset = 0;
    std::vector<VkImageView> temp_views;  // views of imported images, freed when the slot returns
    std::vector<PooledImage> image_pool;
    std::vector<PooledBuffer> buffer_pool;
    std::vector<BoundImage> images;  // per physical resource
    std::vector<VkBuffer> buffers;   // per physical resource
};

class GraphExecutor::Backend final : public GraphBackend, public GpuServices {
public:
    Backend(GraphExecutor& executor, Frame& frame, VkCommandBuffer cmd)
        : executor_(executor), frame_(frame), cmd_(cmd) {}

    void begin_graph(const CompiledGraph& graph) override {
        if (timing() && !graph.order.empty()) {
            vkCmdResetQueryPool(cmd_, frame_.queries, 0,
                                static_cast<uint32_t>(graph.order.size() * 2));
        }
    }
    void end_graph(const CompiledGraph&) override {}

    void begin_node(const CompiledGraph& graph, uint32_t node) override {
        executor_.context_.begin_label(cmd_, graph.graph->node(node).name);
        if (timing()) {
            vkCmdWriteTimestamp2(cmd_, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, frame_.queries,
                                 static_cast<uint32_t>(frame_.timed.size() * 2));
        }
    }
    void end_node(const CompiledGraph& graph, uint32_t node) override {
        if (timing()) {
            vkCmdWriteTimestamp2(cmd_, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, frame_.queries,
                                 static_cast<uint32_t>(frame_.timed.size() * 2 + 1));
            frame_.timed.emplace_back(node, graph.graph->node(node).name);
        }
        executor_.context_.end_label(cmd_);
    }

    void barriers(const CompiledGraph& graph, std::span<const Barrier> barriers) override {
        if (barriers.empty()) return;
        std::vector<VkImageMemoryBarrier2> images;
        std::vector<VkBufferMemoryBarrier2> buffers;
        for (const Barrier& b : barriers) {
            if (b.kind == ResourceKind::Image) {
                const BoundImage& img = frame_.images.at(b.physical);
                VkImageMemoryBarrier2 ib{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
                ib.srcStageMask = b.src_stages;
                ib.srcAccessMask = b.src_access;
                ib.dstStageMask = b.dst_stages;
                ib.dstAccessMask = b.dst_access;
                ib.oldLayout = b.old_layout;
                ib.newLayout = b.new_layout;
                ib.srcQueueFamilyIndex = ib.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
                ib.image = img.image;
                ib.subresourceRange = {vk::aspect_of(img.info.format), 0, VK_REMAINING_MIP_LEVELS,
                                       0, VK_REMAINING_ARRAY_LAYERS};
                images.push_back(ib);
            } else {
                VkBufferMemoryBarrier2 bb{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER_2};
                bb.srcStageMask = b.src_stages;
                bb.srcAccessMask = b.src_access;
                bb.dstStageMask = b.dst_stages;
                bb.dstAccessMask = b.dst_access;
                bb.srcQueueFamilyIndex = bb.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
                bb.buffer = frame_.buffers.at(b.physical);
                bb.size = VK_WHOLE_SIZE;
                buffers.push_back(bb);
            }
        }
        (void)graph;
        VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
        dep.imageMemoryBarrierCount = static_cast<uint32_t>(images.size());
        dep.pImageMemoryBarriers = images.data();
        dep.bufferMemoryBarrierCount = static_cast<uint32_t>(buffers.size());
        dep.pBufferMemoryBarriers = buffers.data();
        vkCmdPipelineBarrier2(cmd_, &dep);
    }

    VkImageView target_view(const RenderTarget& t, uint32_t layers) {
        const BoundImage& img = frame_.images.at(t.physical);
        const uint32_t total = img.info.layer_count();
        if (t.attachment.base_layer == 0 && layers == total) {
            if (img.info.type == VK_IMAGE_TYPE_2D && total == 1) return img.view;
            return image_view(t.physical, ViewKind::Layered, 0);
        }
        if (layers == 1) return image_view(t.physical, ViewKind::Layer, t.attachment.base_layer);
        return make_view(img, VK_IMAGE_VIEW_TYPE_2D_ARRAY, t.attachment.base_layer, layers);
    }

    void begin_rendering(const CompiledGraph&, const Rendering& r) override {
        std::vector<VkRenderingAttachmentInfo> colors;
        for (const RenderTarget& t : r.colors) {
            VkRenderingAttachmentInfo a{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
            a.imageView = target_view(t, r.layer_count);
            a.imageLayout = t.layout;
            a.loadOp = load_op(t.attachment.load);
            a.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
            a.clearValue = t.attachment.clear;
            colors.push_back(a);
        }
        VkRenderingAttachmentInfo depth{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        if (r.depth) {
            depth.imageView = target_view(*r.depth, r.layer_count);
            depth.imageLayout = r.depth->layout;
            depth.loadOp = load_op(r.depth->attachment.load);
            depth.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
            depth.clearValue = r.depth->attachment.clear;
        }
        VkRenderingInfo info{VK_STRUCTURE_TYPE_RENDERING_INFO};
        info.renderArea = {{0, 0}, r.extent};
        info.layerCount = r.layer_count;
        info.colorAttachmentCount = static_cast<uint32_t>(colors.size());
        info.pColorAttachments = colors.data();
        info.pDepthAttachment = r.depth ? &depth : nullptr;
        vkCmdBeginRendering(cmd_, &info);
    }
    void end_rendering() override { vkCmdEndRendering(cmd_); }

    VkImage image(uint32_t physical) override { return frame_.images.at(physical).image; }

    VkImageView image_view(uint32_t physical, ViewKind kind, uint32_t layer) override {
        BoundImage& img = frame_.images.at(physical);
        switch (kind) {
            case ViewKind::Default:
                return img.view;
            case ViewKind::Layered:
                if (!img.layered) {
                    fail(
                        "image '{}' has no layered view: create it as a 2D array or as a "
                        "layered 3D image",
                        img.name);
                }
                return img.layered;
            case ViewKind::Layer:
                if (layer >= img.info.layer_count()) {
                    fail("image '{}': layer {} out of range ({} layers)", img.name, layer,
                         img.info.layer_count());
                }
                if (img.owned) return img.owned->layer_view(layer);
                return make_view(img, VK_IMAGE_VIEW_TYPE_2D, layer, 1);
        }
        return img.view;
    }

    VkBuffer buffer(uint32_t physical) override { return frame_.buffers.at(physical); }
    VkCommandBuffer command_buffer() override { return cmd_; }
    GpuServices* gpu() override { return this; }

    vk::Context& context() override { return executor_.context_; }
    vk::PipelineCache& pipelines() override { return executor_.pipelines_; }

    UniformSlice uniform(const void* data, size_t size) override {
        // The ring is bound as uniform or storage buffer: satisfy both alignments.
        const auto& limits = executor_.context_.info().limits;
        const VkDeviceSize align =
            std::max({limits.minUniformBufferOffsetAlignment,
                      limits.minStorageBufferOffsetAlignment, VkDeviceSize{16}});
        const VkDeviceSize offset = (frame_.uniform_offset + align - 1) / align * align;
        if (offset + size > frame_.uniforms->size()) {
            fail(
                "the per-frame uniform ring ({} bytes) is exhausted; raise "
                "ExecutorOptions::uniform_bytes",
                frame_.uniforms->size());
        }
        std::memcpy(static_cast<char*>(frame_.uniforms->mapped()) + offset, data, size);
        frame_.uniform_offset = offset + size;
        return {frame_.uniforms->handle(), offset, size};
    }

private:
    bool timing() const { return executor_.timestamp_bits_ && executor_.options_.timestamps; }

    VkImageView make_view(const BoundImage& img, VkImageViewType type, uint32_t base,
                          uint32_t count) {
        VkImageViewCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
        info.image = img.image;
        info.viewType = type;
        info.format = img.info.format;
        info.subresourceRange = {vk::aspect_of(img.info.format), 0, 1, base, count};
        VkImageView view = VK_NULL_HANDLE;
        ENG_VK_CHECK_NAMED(vkCreateImageView(executor_.context_.device(), &info, nullptr, &view),
                           img.name);
        frame_.temp_views.push_back(view);
        return view;
    }

    GraphExecutor& executor_;
    Frame& frame_;
    VkCommandBuffer cmd_;
};

GraphExecutor::GraphExecutor(vk::Context& context, vk::PipelineCache& pipelines,
                             ExecutorOptions options)
    : context_(context), pipelines_(pipelines), options_(options) {
    if (options_.frames_in_flight == 0) fail("ExecutorOptions::frames_in_flight must be >= 1");
    timestamp_bits_ = context.info().timestamp_valid_bits;
    // A constructor that throws has no destructor run: what was made so far is released here
    // (a frame's objects are made into the frame already in frames_).
    try {
        for (uint32_t i = 0; i < options_.frames_in_flight; ++i) {
            frames_.push_back(std::make_unique<Frame>());
            create_frame(*frames_.back(), i);
        }
    } catch (...) {
        release_frames();
        throw;
    }
}

void GraphExecutor::create_frame(Frame& frame, uint32_t i) {
    VkDevice device = context_.device();
    VkCommandPoolCreateInfo pool{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pool.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
    pool.queueFamilyIndex = context_.queue_family();
    ENG_VK_CHECK(vkCreateCommandPool(device, &pool, nullptr, &frame.pool));
    context_.name(frame.pool, fmt::format("graph frame {} pool", i));
    VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    alloc.commandPool = frame.pool;
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = 1;
    ENG_VK_CHECK(vkAllocateCommandBuffers(device, &alloc, &frame.cmd));
    context_.name(frame.cmd, fmt::format("graph frame {}", i));
    VkFenceCreateInfo fence{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    ENG_VK_CHECK(vkCreateFence(device, &fence, nullptr, &frame.fence));
    context_.name(frame.fence, fmt::format("graph frame {} fence", i));
    frame.uniforms = std::make_unique<vk::Buffer>(
        context_,
        vk::BufferDesc{options_.uniform_bytes,
                       VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                       vk::MemoryUsage::Upload, fmt::format("uniform ring {}", i)});
}

GraphExecutor::~GraphExecutor() {
    // On a device the engine owns, wait for it to be idle (not when it is lost). On a device a
    // host lends, no implicit device-wide wait: only this executor's own submissions are waited
    // for; frames recorded into host command buffers are the host's to finish first.
    if (context_.owns_device()) {
        context_.wait_idle();
    } else {
        for (auto& frame : frames_) {
            if (frame->pending && !frame->host_owned && !context_.faults().lost()) {
                vkWaitForFences(context_.device(), 1, &frame->fence, VK_TRUE,
                                options_.gpu_timeout_ns);
            }
        }
    }
    release_frames();
}

void GraphExecutor::release_frames() {
    VkDevice device = context_.device();
    for (auto& frame : frames_) {
        for (VkImageView v : frame->temp_views) vkDestroyImageView(device, v, nullptr);
        if (frame->queries) vkDestroyQueryPool(device, frame->queries, nullptr);
        vkDestroyFence(device, frame->fence, nullptr);
        vkDestroyCommandPool(device, frame->pool, nullptr);
    }
}

void GraphExecutor::finish(Frame& frame) {
    if (!frame.pending) return;
    if (frame.host_owned) {
        fail(
            "frame {} was recorded into a host command buffer and its slot is needed again, but "
            "the host has not reported it finished: call GraphExecutor::completed({}) once the "
            "host's fence for that submission has signalled ({} frames in flight)",
            frame.number, frame.number, frames_.size());
    }
    VkDevice device = context_.device();
    if (context_.faults().lost()) {
        frame.pending = false;  // never finishes: drop it
        return;
    }
    const VkResult waited =
        vkWaitForFences(device, 1, &frame.fence, VK_TRUE, options_.gpu_timeout_ns);
    if (waited == VK_ERROR_DEVICE_LOST) {
        context_.faults().mark_lost();
        frame.pending = false;
        vk::throw_device_lost(fmt::format("waiting for frame {}", frame.number));
    }
    if (waited == VK_TIMEOUT) {
        context_.faults().mark_lost();
        frame.pending = false;
        throw vk::VulkanError(
            VK_TIMEOUT,
            fmt::format("the GPU has not finished frame {} after {} s (ExecutorOptions::"
                        "gpu_timeout_ns): the device is hung, or these settings are far beyond "
                        "it. The device counts as lost from here on.",
                        frame.number, double(options_.gpu_timeout_ns) * 1e-9));
    }
    ENG_VK_CHECK(waited);
    ENG_VK_CHECK(vkResetFences(device, 1, &frame.fence));
    collect(frame);
}

void GraphExecutor::collect(Frame& frame) {
    VkDevice device = context_.device();
    frame.pending = false;
    frame.host_owned = false;
    if (!frame.timed.empty()) {
        std::vector<uint64_t> ticks(frame.timed.size() * 2);
        ENG_VK_CHECK(
            vkGetQueryPoolResults(device, frame.queries, 0, static_cast<uint32_t>(ticks.size()),
                                  ticks.size() * sizeof(uint64_t), ticks.data(), sizeof(uint64_t),
                                  VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
        const uint64_t mask = timestamp_bits_ >= 64 ? ~0ull : ((1ull << timestamp_bits_) - 1);
        const double period = context_.info().timestamp_period_ns;
        timings_.clear();
        for (size_t i = 0; i < frame.timed.size(); ++i) {
            const uint64_t begin = ticks[2 * i] & mask;
            const uint64_t end = ticks[2 * i + 1] & mask;
            const double ms = static_cast<double>((end - begin) & mask) * period * 1e-6;
            timings_.push_back({frame.timed[i].first, frame.timed[i].second, ms});
        }
    }
    frame.timed.clear();
    for (VkImageView v : frame.temp_views) vkDestroyImageView(device, v, nullptr);
    frame.temp_views.clear();
}

GraphExecutor::Frame& GraphExecutor::prepare(const CompiledGraph& graph) {
    if (context_.faults().lost()) vk::throw_device_lost("an earlier frame");
    Frame& frame = *frames_[frame_number_ % frames_.size()];
    finish(frame);
    ++frame_number_;
    frame.number = frame_number_;
    VkDevice device = context_.device();

    // Timestamp queries: two per kept node.
    const uint32_t queries = static_cast<uint32_t>(graph.order.size() * 2);
    if (timestamp_bits_ && options_.timestamps && queries > frame.query_capacity) {
        if (frame.queries) vkDestroyQueryPool(device, frame.queries, nullptr);
        VkQueryPoolCreateInfo info{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
        info.queryType = VK_QUERY_TYPE_TIMESTAMP;
        info.queryCount = std::max(queries, 64u);
        ENG_VK_CHECK(vkCreateQueryPool(device, &info, nullptr, &frame.queries));
        context_.name(frame.queries, "graph timestamps");
        frame.query_capacity = info.queryCount;
    }

    // Physical resources: imported ones as given, transients from the slot's pool.
    const ResourcePlan& plan = graph.plan;
    for (auto& p : frame.image_pool) p.taken = false;
    for (auto& p : frame.buffer_pool) p.taken = false;
    frame.images.assign(plan.physical.size(), BoundImage{});
    frame.buffers.assign(plan.physical.size(), VK_NULL_HANDLE);
    for (uint32_t i = 0; i < plan.physical.size(); ++i) {
        const PhysicalResource& phys = plan.physical[i];
        std::string name;
        for (uint32_t r : phys.occupants) {
            name += (name.empty() ? "" : " | ") + graph.graph->resource(r).name;
        }
        if (phys.lifetime != Lifetime::Transient) {
            const ResourceDecl& res = graph.graph->resource(phys.occupants[0]);
            if (phys.kind == ResourceKind::Image) {
                const ImportedImage& imp = *res.imported_image;
                frame.images[i] = {imp.image, imp.view, imp.layered_view, nullptr, imp.info, name};
            } else {
                frame.buffers[i] = res.imported_buffer->buffer;
            }
            continue;
        }
        if (phys.kind == ResourceKind::Image) {
            auto it = std::find_if(
                frame.image_pool.begin(), frame.image_pool.end(),
                [&](const PooledImage& p) { return !p.taken && p.info == phys.image; });
            if (it == frame.image_pool.end()) {
                vk::ImageDesc desc;
                desc.type = phys.image.type;
                desc.format = phys.image.format;
                desc.extent = phys.image.extent;
                desc.mip_levels = phys.image.mip_levels;
                desc.array_layers = phys.image.array_layers;
                desc.usage = phys.image.extra_usage;
                desc.layered_3d = phys.image.layered_3d;
                desc.name = name;
                frame.image_pool.push_back(
                    {phys.image, std::make_unique<vk::Image>(context_, desc), 0, false});
                it = frame.image_pool.end() - 1;
            } else {
                context_.name(it->image->handle(), name);
            }
            it->taken = true;
            it->last_used = frame_number_;
            vk::Image& img = *it->image;
            frame.images[i] = {img.handle(), img.view(), img.layered_view(),
                               &img,         phys.image, name};
        } else {
            auto it = std::find_if(
                frame.buffer_pool.begin(), frame.buffer_pool.end(),
                [&](const PooledBuffer& p) { return !p.taken && p.info == phys.buffer; });
            if (it == frame.buffer_pool.end()) {
                vk::BufferDesc desc{phys.buffer.size, phys.buffer.extra_usage,
                                    vk::MemoryUsage::GpuOnly, name};
                frame.buffer_pool.push_back(
                    {phys.buffer, std::make_unique<vk::Buffer>(context_, desc), 0, false});
                it = frame.buffer_pool.end() - 1;
            } else {
                context_.name(it->buffer->handle(), name);
            }
            it->taken = true;
            it->last_used = frame_number_;
            frame.buffers[i] = it->buffer->handle();
        }
    }
    // Transients a slot has not used for a while are released.
    constexpr uint64_t kKeepFrames = 16;
    std::erase_if(frame.image_pool, [&](const PooledImage& p) {
        return !p.taken && p.last_used + kKeepFrames < frame_number_;
    });
    std::erase_if(frame.buffer_pool, [&](const PooledBuffer& p) {
        return !p.taken && p.last_used + kKeepFrames < frame_number_;
    });

    frame.uniform_offset = 0;
    return frame;
}

void GraphExecutor::record_graph(Frame& frame, const CompiledGraph& graph, VkCommandBuffer cmd) {
    Backend backend(*this, frame, cmd);
    try {
        execute(graph, backend);
    } catch (...) {
        frame.timed.clear();
        throw;
    }
}

uint64_t GraphExecutor::record(const CompiledGraph& graph, VkCommandBuffer cmd) {
    if (cmd == VK_NULL_HANDLE) fail("GraphExecutor::record: the command buffer is null");
    Frame& frame = prepare(graph);
    record_graph(frame, graph, cmd);
    frame.host_owned = true;
    frame.pending = true;
    return frame.number;
}

void GraphExecutor::completed(uint64_t frame_number) {
    for (auto& frame : frames_) {
        if (frame->number != frame_number) continue;
        if (!frame->host_owned || !frame->pending) {
            fail(
                "GraphExecutor::completed({}): that frame is not a host-recorded frame waiting "
                "for completion (already reported, or submitted by the executor itself)",
                frame_number);
        }
        collect(*frame);
        return;
    }
    fail(
        "GraphExecutor::completed({}): no frame in flight has that number (frames recorded so "
        "far: {}; each must be reported before its slot comes round again, {} frames later)",
        frame_number, frame_number_, frames_.size());
}

void GraphExecutor::submit(const CompiledGraph& graph, const SubmitSync& sync) {
    Frame& frame = prepare(graph);
    ENG_VK_CHECK(vkResetCommandPool(context_.device(), frame.pool, 0));
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    ENG_VK_CHECK(vkBeginCommandBuffer(frame.cmd, &begin));
    try {
        record_graph(frame, graph, frame.cmd);
    } catch (...) {
        vkEndCommandBuffer(frame.cmd);
        throw;
    }
    ENG_VK_CHECK(vkEndCommandBuffer(frame.cmd));

    VkCommandBufferSubmitInfo cmd_info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
    cmd_info.commandBuffer = frame.cmd;
    VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
    submit.waitSemaphoreInfoCount = static_cast<uint32_t>(sync.wait.size());
    submit.pWaitSemaphoreInfos = sync.wait.data();
    submit.commandBufferInfoCount = 1;
    submit.pCommandBufferInfos = &cmd_info;
    submit.signalSemaphoreInfoCount = static_cast<uint32_t>(sync.signal.size());
    submit.pSignalSemaphoreInfos = sync.signal.data();
    VkResult submitted = context_.faults().take(vk::Fault::DeviceLost);
    if (submitted == VK_SUCCESS) {
        const auto queue_lock = context_.lock_queue();
        submitted = vkQueueSubmit2(context_.queue(), 1, &submit, frame.fence);
    }
    if (submitted == VK_ERROR_DEVICE_LOST) {
        context_.faults().mark_lost();
        vk::throw_device_lost(fmt::format("vkQueueSubmit2 of frame {}", frame.number));
    }
    ENG_VK_CHECK(submitted);
    frame.pending = true;
}

void GraphExecutor::wait_for_slot() {
    finish(*frames_[frame_number_ % frames_.size()]);
}

void GraphExecutor::run(const CompiledGraph& graph) {
    submit(graph);
    wait_idle();
}

void GraphExecutor::wait_idle() {
    // Oldest first, so that timings() ends up holding the newest frame. Host-recorded frames are
    // the host's to wait for (completed()).
    const size_t n = frames_.size();
    for (size_t i = 0; i < n; ++i) {
        Frame& frame = *frames_[(frame_number_ + i) % n];
        if (!frame.host_owned) finish(frame);
    }
}

std::vector<double> GraphExecutor::timings_by_node(size_t node_count) const {
    std::vector<double> out(node_count, 0.0);
    for (const NodeTiming& t : timings_) {
        if (t.node < node_count) out[t.node] = t.ms;
    }
    return out;
}

double GraphExecutor::total_ms() const {
    double total = 0;
    for (const NodeTiming& t : timings_) total += t.ms;
    return total;
}

}  // namespace eng::rg
