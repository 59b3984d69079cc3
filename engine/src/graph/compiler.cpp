#include "engine/graph/compiler.hpp"

#include <algorithm>
#include <functional>
#include <queue>
#include <set>

#include "engine/util/error.hpp"
#include "engine/vk/resources.hpp"

namespace eng::rg {
namespace {

constexpr VkAccessFlags2 kWriteAccess =
    VK_ACCESS_2_SHADER_WRITE_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT |
    VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT |
    VK_ACCESS_2_TRANSFER_WRITE_BIT | VK_ACCESS_2_HOST_WRITE_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT;

std::string version_name(const ResourceDecl& r, uint32_t version) {
    return fmt::format("{}@{}", r.name, version);
}

// The accesses of one pass of a node, merged per resource (a node may read and write the same
// resource, or sample it twice).
struct Merged {
    uint32_t resource;
    VkPipelineStageFlags2 stages = 0;
    VkAccessFlags2 access = 0;
    VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;
    bool writes = false;
    Usage first_usage = Usage::Sampled;
};

std::vector<Merged> merge_pass(const RenderGraph& graph, const NodeDecl& node, uint32_t pass) {
    std::vector<Merged> merged;
    for (const Access& a : node.accesses) {
        if (a.pass != pass) continue;
        const UsageInfo info = usage_info(a.usage, node.pass_kind(a.pass), a.stages);
        auto it = std::find_if(merged.begin(), merged.end(),
                               [&](const Merged& m) { return m.resource == a.resource; });
        if (it == merged.end()) {
            merged.push_back({a.resource, 0, 0, info.layout, false, a.usage});
            it = merged.end() - 1;
        } else if (graph.resource(a.resource).kind == ResourceKind::Image &&
                   it->layout != info.layout) {
            fail(
                "node '{}' uses '{}' as {} ({}) and as {} ({}) in the same pass; an image has "
                "one layout at a time: split the node or use one usage",
                node.name, graph.resource(a.resource).name, usage_name(it->first_usage),
                layout_name(it->layout), usage_name(a.usage), layout_name(info.layout));
        }
        it->stages |= info.stages;
        it->access |= info.access;
        it->writes |= info.writes || a.write_version != kNone;
    }
    return merged;
}

}  // namespace

const Step& CompiledGraph::step(uint32_t node, uint32_t pass) const {
    const uint32_t first = node_first_step.at(node);
    if (first == kNone) fail("node '{}' was culled and has no steps", graph->node(node).name);
    return steps.at(first + pass);
}

namespace stages {

// --- validate --------------------------------------------------------------------------------

void validate(const RenderGraph& graph) {
    for (uint32_t n = 0; n < graph.node_count(); ++n) {
        const NodeDecl& node = graph.node(n);
        if (!node.execute) fail("node '{}' has no execute function", node.name);
        for (const Access& a : node.accesses) {
            const ResourceDecl& res = graph.resource(a.resource);
            const UsageInfo info = usage_info(a.usage, node.pass_kind(a.pass), a.stages);
            const bool image = res.kind == ResourceKind::Image;
            if (image && !info.images) {
                fail("node '{}' declares image '{}' with usage {}, which applies to buffers only",
                     node.name, res.name, info.name);
            }
            if (!image && !info.buffers) {
                fail("node '{}' declares buffer '{}' with usage {}, which applies to images only",
                     node.name, res.name, info.name);
            }
            if (is_attachment(a.usage) && node.kind != NodeKind::Graphics) {
                fail(
                    "node '{}' is a {} node but declares '{}' as {}; only graphics nodes have "
                    "attachments",
                    node.name, node_kind_name(node.kind), res.name, info.name);
            }
            if (is_transfer(a.usage) && node.pass_kind(a.pass) == NodeKind::Graphics) {
                fail(
                    "node '{}' declares '{}' as {} in a pass that renders, but copies cannot run "
                    "inside rendering; copy in a pass without attachments, or in a transfer or "
                    "compute node",
                    node.name, res.name, info.name);
            }
            if (image && (a.usage == Usage::DepthAttachment || a.usage == Usage::DepthRead) &&
                !vk::is_depth_format(res.image.format)) {
                fail(
                    "node '{}' uses '{}' as a depth attachment, but its format is not a depth "
                    "format",
                    node.name, res.name);
            }
            if (image &&
                (a.usage == Usage::ColorAttachment || a.usage == Usage::ColorAttachmentBlend) &&
                vk::is_depth_format(res.image.format)) {
                fail("node '{}' uses depth image '{}' as a colour attachment", node.name, res.name);
            }
            const VkFlags created = res.imported_image    ? res.imported_image->usage
                                    : res.imported_buffer ? res.imported_buffer->usage
                                                          : 0;
            const VkFlags needed = image ? info.image_usage : info.buffer_usage;
            if (created != 0 && (created & needed) != needed) {
                fail(
                    "node '{}' uses imported {} '{}' as {}, but it was created without the "
                    "usage flag 0x{:x} that needs; create it with that usage",
                    node.name, image ? "image" : "buffer", res.name, info.name, needed & ~created);
            }
            if (a.attachment) {
                const uint32_t layers = res.image.layer_count();
                const uint32_t count =
                    a.attachment->layer_count ? a.attachment->layer_count : layers;
                if (a.attachment->base_layer + count > layers ||
                    (res.image.type == VK_IMAGE_TYPE_3D && !res.image.layered_3d)) {
                    fail("node '{}' renders layers [{}, {}) of '{}', which has {} layers{}",
                         node.name, a.attachment->base_layer, a.attachment->base_layer + count,
                         res.name, layers,
                         res.image.type == VK_IMAGE_TYPE_3D && !res.image.layered_3d
                             ? " (a 3D image must be created with layered_3d to be rendered to)"
                             : "");
                }
            }
            if (a.read_version != kNone) {
                if (a.read_version > res.latest_version) {
                    fail("node '{}' reads version {} of '{}', which does not exist (latest is {})",
                         node.name, a.read_version, res.name, res.latest_version);
                }
                if (a.read_version == 0 && res.lifetime == Lifetime::Transient) {
                    fail(
                        "node '{}' reads '{}', which nobody wrote: write it in an earlier node, "
                        "or import it if its contents come from outside the graph",
                        node.name, res.name);
                }
                if (a.read_version > 0) {
                    const uint32_t writer = res.writers[a.read_version - 1];
                    if (writer == n) {
                        // Reading its own output: only from an earlier pass of the same node.
                        const auto producer = std::find_if(
                            node.accesses.begin(), node.accesses.end(), [&](const Access& w) {
                                return w.resource == a.resource &&
                                       w.write_version == a.read_version;
                            });
                        if (producer->pass >= a.pass) {
                            fail(
                                "node '{}' pass {} reads {}, which its own pass {} writes; a "
                                "pass can only read what earlier passes wrote",
                                node.name, a.pass, version_name(res, a.read_version),
                                producer->pass);
                        }
                    }
                }
            }
        }
        // Per pass: consistent layouts, and graphics passes render into agreeing attachments.
        // A graphics node renders in at least one pass; its others are compute passes
        // (NodeDecl::pass_kind).
        bool renders = false;
        for (uint32_t p = 0; p < node.pass_count; ++p) {
            merge_pass(graph, node, p);
            if (node.pass_kind(p) != NodeKind::Graphics) continue;
            renders = true;
            std::optional<std::pair<VkExtent2D, uint32_t>> size;
            for (const Access& a : node.accesses) {
                if (a.pass != p || !a.attachment) continue;
                const ImageInfo& info = graph.resource(a.resource).image;
                const uint32_t layers = a.attachment->layer_count
                                            ? a.attachment->layer_count
                                            : info.layer_count() - a.attachment->base_layer;
                const std::pair<VkExtent2D, uint32_t> s{{info.extent.width, info.extent.height},
                                                        layers};
                if (size && (size->first.width != s.first.width ||
                             size->first.height != s.first.height || size->second != s.second)) {
                    fail(
                        "node '{}' pass {}: attachment '{}' is {}x{} with {} layers, but other "
                        "attachments are {}x{} with {} layers",
                        node.name, p, graph.resource(a.resource).name, s.first.width,
                        s.first.height, s.second, size->first.width, size->first.height,
                        size->second);
                }
                size = s;
            }
        }
        if (node.kind == NodeKind::Graphics && !renders) {
            fail(
                "graphics node '{}' has no attachment in any pass; declare colour or depth "
                "targets with color()/depth(), or make it a compute node",
                node.name);
        }
    }
    for (uint32_t r = 0; r < graph.resource_count(); ++r) {
        const ResourceDecl& res = graph.resource(r);
        if (res.output && res.latest_version == 0 && res.lifetime == Lifetime::Transient) {
            fail("'{}' is marked as an output but no node writes it", res.name);
        }
    }
}

// --- cull ------------------------------------------------------------------------------------

std::vector<bool> cull(const RenderGraph& graph) {
    std::vector<bool> alive(graph.node_count(), false);
    std::vector<uint32_t> stack;
    for (uint32_t n = 0; n < graph.node_count(); ++n) {
        if (graph.node(n).side_effect) stack.push_back(n);
    }
    for (uint32_t r = 0; r < graph.resource_count(); ++r) {
        const ResourceDecl& res = graph.resource(r);
        const bool root = res.output || res.lifetime != Lifetime::Transient;
        if (root && res.latest_version > 0) stack.push_back(res.writers.back());
    }
    while (!stack.empty()) {
        const uint32_t n = stack.back();
        stack.pop_back();
        if (alive[n]) continue;
        alive[n] = true;
        for (const Access& a : graph.node(n).accesses) {
            if (a.read_version != kNone && a.read_version > 0) {
                stack.push_back(graph.resource(a.resource).writers[a.read_version - 1]);
            }
        }
    }
    return alive;
}

// --- order -----------------------------------------------------------------------------------

std::vector<uint32_t> order(const RenderGraph& graph, const std::vector<bool>& alive) {
    const uint32_t count = static_cast<uint32_t>(graph.node_count());
    struct Edge {
        uint32_t to;
        std::string why;
    };
    std::vector<std::vector<Edge>> edges(count);
    auto add_edge = [&](uint32_t from, uint32_t to, std::string why) {
        if (from == to || !alive[from] || !alive[to]) return;
        edges[from].push_back({to, std::move(why)});
    };

    for (uint32_t r = 0; r < graph.resource_count(); ++r) {
        const ResourceDecl& res = graph.resource(r);
        // readers[v]: alive nodes reading version v
        std::vector<std::vector<uint32_t>> readers(res.latest_version + 1);
        for (uint32_t n = 0; n < count; ++n) {
            if (!alive[n]) continue;
            for (const Access& a : graph.node(n).accesses) {
                if (a.resource == r && a.read_version != kNone)
                    readers[a.read_version].push_back(n);
            }
        }
        uint32_t last_writer = kNone;
        std::vector<std::pair<uint32_t, uint32_t>> pending_readers;  // (node, version)
        for (uint32_t v = 0; v <= res.latest_version; ++v) {
            if (v > 0) {
                const uint32_t w = res.writers[v - 1];
                if (alive[w]) {
                    if (last_writer != kNone) {
                        add_edge(last_writer, w,
                                 fmt::format("writes {} after it", version_name(res, v)));
                    }
                    for (auto [reader, rv] : pending_readers) {
                        add_edge(reader, w,
                                 fmt::format("reads {} before {} is written", version_name(res, rv),
                                             version_name(res, v)));
                    }
                    pending_readers.clear();
                    last_writer = w;
                }
            }
            for (uint32_t reader : readers[v]) {
                if (v > 0) add_edge(res.writers[v - 1], reader, "writes " + version_name(res, v));
                pending_readers.emplace_back(reader, v);
            }
        }
    }

    std::vector<uint32_t> indegree(count, 0);
    for (uint32_t n = 0; n < count; ++n) {
        for (const Edge& e : edges[n]) ++indegree[e.to];
    }
    std::priority_queue<uint32_t, std::vector<uint32_t>, std::greater<>> ready;
    uint32_t alive_count = 0;
    for (uint32_t n = 0; n < count; ++n) {
        if (!alive[n]) continue;
        ++alive_count;
        if (indegree[n] == 0) ready.push(n);
    }
    std::vector<uint32_t> sorted;
    while (!ready.empty()) {
        const uint32_t n = ready.top();
        ready.pop();
        sorted.push_back(n);
        for (const Edge& e : edges[n]) {
            if (--indegree[e.to] == 0) ready.push(e.to);
        }
    }
    if (sorted.size() == alive_count) return sorted;

    // A cycle: walk forward from any unsorted node until a node repeats.
    std::vector<bool> done(count, false);
    for (uint32_t n : sorted) done[n] = true;
    uint32_t start = 0;
    while (!alive[start] || done[start]) ++start;
    std::vector<uint32_t> path{start};
    std::vector<std::string> why;
    std::vector<int> seen(count, -1);
    seen[start] = 0;
    for (;;) {
        const uint32_t n = path.back();
        const auto it = std::find_if(edges[n].begin(), edges[n].end(),
                                     [&](const Edge& e) { return !done[e.to]; });
        path.push_back(it->to);
        why.push_back(it->why);
        if (seen[it->to] >= 0) {
            std::string text;
            for (size_t i = static_cast<size_t>(seen[it->to]); i + 1 < path.size(); ++i) {
                text += fmt::format("'{}' -> '{}' ({}); ", graph.node(path[i]).name,
                                    graph.node(path[i + 1]).name, why[i]);
            }
            fail(
                "the render graph has a cycle: {}no order satisfies every version; check which "
                "node should read the other's output",
                text);
        }
        seen[it->to] = static_cast<int>(path.size() - 1);
    }
}

// --- allocate --------------------------------------------------------------------------------

ResourcePlan allocate(const RenderGraph& graph, const std::vector<uint32_t>& order,
                      const CompileOptions& options) {
    const uint32_t count = static_cast<uint32_t>(graph.resource_count());
    ResourcePlan plan;
    plan.physical_of.assign(count, kNone);
    plan.first_step.assign(count, kNone);
    plan.last_step.assign(count, 0);
    std::vector<VkImageUsageFlags> image_usage(count, 0);
    std::vector<VkBufferUsageFlags> buffer_usage(count, 0);

    uint32_t step = 0;
    for (uint32_t n : order) {
        const NodeDecl& node = graph.node(n);
        for (const Access& a : node.accesses) {
            const uint32_t s = step + a.pass;
            plan.first_step[a.resource] = std::min(plan.first_step[a.resource], s);
            plan.last_step[a.resource] = std::max(plan.last_step[a.resource], s);
            const UsageInfo info = usage_info(a.usage, node.pass_kind(a.pass), a.stages);
            image_usage[a.resource] |= info.image_usage;
            buffer_usage[a.resource] |= info.buffer_usage;
        }
        step += node.pass_count;
    }

    // Imported and persistent resources each get their own physical resource, used or not (their
    // final state is still the graph's business).
    for (uint32_t r = 0; r < count; ++r) {
        const ResourceDecl& res = graph.resource(r);
        if (res.lifetime == Lifetime::Transient) continue;
        PhysicalResource p;
        p.kind = res.kind;
        p.lifetime = res.lifetime;
        p.image = res.image;
        p.buffer = res.buffer;
        p.occupants = {r};
        plan.physical_of[r] = static_cast<uint32_t>(plan.physical.size());
        plan.physical.push_back(p);
    }

    // Transients in order of first use; one joins a physical resource of the same description
    // whose last occupant is done before it starts.
    std::vector<uint32_t> transients;
    for (uint32_t r = 0; r < count; ++r) {
        if (graph.resource(r).lifetime == Lifetime::Transient && plan.first_step[r] != kNone) {
            transients.push_back(r);
        }
    }
    std::stable_sort(transients.begin(), transients.end(), [&](uint32_t a, uint32_t b) {
        return plan.first_step[a] < plan.first_step[b];
    });
    auto same_shape = [&](const PhysicalResource& p, const ResourceDecl& res) {
        if (p.kind != res.kind || p.lifetime != Lifetime::Transient) return false;
        if (res.kind == ResourceKind::Buffer) return p.buffer.size == res.buffer.size;
        ImageInfo a = p.image, b = res.image;
        a.extra_usage = b.extra_usage = 0;
        return a == b;
    };
    for (uint32_t r : transients) {
        const ResourceDecl& res = graph.resource(r);
        uint32_t chosen = kNone;
        if (options.alias_transients) {
            for (uint32_t i = 0; i < plan.physical.size() && chosen == kNone; ++i) {
                PhysicalResource& p = plan.physical[i];
                if (same_shape(p, res) && plan.last_step[p.occupants.back()] < plan.first_step[r]) {
                    chosen = i;
                }
            }
        }
        if (chosen == kNone) {
            PhysicalResource p;
            p.kind = res.kind;
            p.lifetime = Lifetime::Transient;
            p.image = res.image;
            p.buffer = res.buffer;
            chosen = static_cast<uint32_t>(plan.physical.size());
            plan.physical.push_back(p);
        }
        plan.physical[chosen].occupants.push_back(r);
        plan.physical_of[r] = chosen;
    }
    for (uint32_t r = 0; r < count; ++r) {
        if (plan.physical_of[r] == kNone) continue;
        PhysicalResource& p = plan.physical[plan.physical_of[r]];
        p.image.extra_usage |= image_usage[r] | graph.resource(r).image.extra_usage;
        p.buffer.extra_usage |= buffer_usage[r] | graph.resource(r).buffer.extra_usage;
    }
    return plan;
}

// --- barriers --------------------------------------------------------------------------------

namespace {

struct Track {
    VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;
    VkPipelineStageFlags2 write_stages = 0;  // the last write (or layout transition)
    VkAccessFlags2 write_access = 0;         // its writes still to be made available
    VkPipelineStageFlags2 read_stages = 0;   // reads since the last write
    std::vector<std::pair<VkPipelineStageFlags2, VkAccessFlags2>> visible;  // to whom it is visible
    uint32_t occupant = kNone;
};

bool visible_to(const Track& t, VkPipelineStageFlags2 stages, VkAccessFlags2 access) {
    return std::any_of(t.visible.begin(), t.visible.end(), [&](const auto& v) {
        return (stages & v.first) == stages && (access & v.second) == access;
    });
}

}  // namespace

void barriers(const RenderGraph& graph, CompiledGraph& compiled) {
    const ResourcePlan& plan = compiled.plan;
    std::vector<Track> tracks(plan.physical.size());
    for (uint32_t p = 0; p < plan.physical.size(); ++p) {
        const PhysicalResource& phys = plan.physical[p];
        if (phys.lifetime == Lifetime::Transient) continue;
        const ResourceDecl& res = graph.resource(phys.occupants[0]);
        const ResourceState initial =
            res.imported_image ? res.imported_image->initial : res.imported_buffer->initial;
        Track& t = tracks[p];
        t.layout = initial.layout;
        t.write_stages = initial.stages;
        t.write_access = initial.access & kWriteAccess;
        t.read_stages = 0;
        t.occupant = phys.occupants[0];
    }

    compiled.steps.clear();
    compiled.node_first_step.assign(graph.node_count(), kNone);
    for (uint32_t n : compiled.order) {
        const NodeDecl& node = graph.node(n);
        compiled.node_first_step[n] = static_cast<uint32_t>(compiled.steps.size());
        for (uint32_t pass = 0; pass < node.pass_count; ++pass) {
            Step step;
            step.node = n;
            step.pass = pass;
            for (const Merged& m : merge_pass(graph, node, pass)) {
                const uint32_t phys = plan.physical_of[m.resource];
                const bool image = graph.resource(m.resource).kind == ResourceKind::Image;
                Track& t = tracks[phys];
                if (t.occupant != m.resource) {
                    // A transient starts its life here; whatever an earlier occupant left is
                    // discarded, but its accesses must still finish first.
                    t.layout = VK_IMAGE_LAYOUT_UNDEFINED;
                    t.occupant = m.resource;
                }
                Barrier b;
                b.resource = m.resource;
                b.physical = phys;
                b.kind = graph.resource(m.resource).kind;
                b.dst_stages = m.stages;
                b.dst_access = m.access;
                b.old_layout = b.new_layout = image ? t.layout : VK_IMAGE_LAYOUT_UNDEFINED;
                bool emit = false;
                if (image && m.layout != t.layout) {
                    // Layout transition: waits for every earlier access, is itself a write.
                    b.src_stages = t.write_stages | t.read_stages;
                    b.src_access = t.write_access;
                    b.new_layout = m.layout;
                    emit = true;
                    t.layout = m.layout;
                    t.write_stages = m.stages;
                    t.write_access = m.writes ? (m.access & kWriteAccess) : 0;
                    t.read_stages = m.writes ? 0 : m.stages;
                    // A read sees the transition through this barrier; what a write produces
                    // is visible to nobody yet.
                    t.visible.clear();
                    if (!m.writes) t.visible.emplace_back(m.stages, m.access);
                } else if (m.writes) {
                    // Write after write / after read.
                    b.src_stages = t.write_stages | t.read_stages;
                    b.src_access = t.write_access;
                    emit = b.src_stages != 0;
                    t.write_stages = m.stages;
                    t.write_access = m.access & kWriteAccess;
                    t.read_stages = 0;
                    t.visible.clear();  // the new contents are visible to nobody yet
                } else {
                    // Read after write: make the write visible to this stage and access once.
                    if (t.write_stages != 0 && !visible_to(t, m.stages, m.access)) {
                        b.src_stages = t.write_stages;
                        b.src_access = t.write_access;
                        emit = true;
                        t.visible.emplace_back(m.stages, m.access);
                    }
                    t.read_stages |= m.stages;
                }
                if (emit) step.barriers.push_back(b);
            }
            if (node.pass_kind(pass) == NodeKind::Graphics) {
                Rendering rendering;
                for (const Access& a : node.accesses) {
                    if (a.pass != pass || !a.attachment) continue;
                    const ImageInfo& info = graph.resource(a.resource).image;
                    RenderTarget target;
                    target.resource = a.resource;
                    target.physical = plan.physical_of[a.resource];
                    target.attachment = *a.attachment;
                    target.format = info.format;
                    target.layout = usage_info(a.usage, NodeKind::Graphics).layout;
                    rendering.extent = {info.extent.width, info.extent.height};
                    rendering.layer_count = a.attachment->layer_count
                                                ? a.attachment->layer_count
                                                : info.layer_count() - a.attachment->base_layer;
                    if (a.usage == Usage::DepthAttachment || a.usage == Usage::DepthRead) {
                        rendering.depth = target;
                    } else {
                        rendering.colors.push_back(target);
                    }
                }
                step.rendering = rendering;
            }
            compiled.steps.push_back(std::move(step));
        }
    }

    compiled.final_barriers.clear();
    compiled.final_state.assign(graph.resource_count(), ResourceState{});
    for (uint32_t r = 0; r < graph.resource_count(); ++r) {
        const ResourceDecl& res = graph.resource(r);
        const uint32_t phys = plan.physical_of[r];
        if (phys == kNone) continue;
        Track& t = tracks[phys];
        ResourceState state{t.layout, t.write_stages | t.read_stages, t.write_access};
        const std::optional<ResourceState>& final = res.imported_image ? res.imported_image->final
                                                    : res.imported_buffer
                                                        ? res.imported_buffer->final
                                                        : std::optional<ResourceState>{};
        const bool image = res.kind == ResourceKind::Image;
        if (final) {
            const bool relayout =
                image && final->layout != VK_IMAGE_LAYOUT_UNDEFINED && final->layout != t.layout;
            const bool wait = final->stages != 0 && state.stages != 0;
            if (relayout || wait) {
                Barrier b;
                b.resource = r;
                b.physical = phys;
                b.kind = res.kind;
                b.src_stages = state.stages;
                b.src_access = t.write_access;
                b.dst_stages = final->stages;
                b.dst_access = final->access;
                b.old_layout = image ? t.layout : VK_IMAGE_LAYOUT_UNDEFINED;
                b.new_layout = relayout ? final->layout : b.old_layout;
                compiled.final_barriers.push_back(b);
                state = {b.new_layout, final->stages, final->access};
            }
        }
        compiled.final_state[r] = state;
    }
}

}  // namespace stages
}  // namespace eng::rg
