// Text and Graphviz dumps of a compiled graph: they should read like the graph (STYLE.md §12).
#include <fmt/format.h>

#include "engine/graph/compiler.hpp"

namespace eng::rg {

const char* format_name(VkFormat f) {
    switch (f) {
        case VK_FORMAT_R8G8B8A8_UNORM:
            return "RGBA8_UNORM";
        case VK_FORMAT_R8G8B8A8_SRGB:
            return "RGBA8_SRGB";
        case VK_FORMAT_B8G8R8A8_UNORM:
            return "BGRA8_UNORM";
        case VK_FORMAT_B8G8R8A8_SRGB:
            return "BGRA8_SRGB";
        case VK_FORMAT_R8G8B8A8_SNORM:
            return "RGBA8_SNORM";
        case VK_FORMAT_A2B10G10R10_UNORM_PACK32:
            return "A2B10G10R10_UNORM";
        case VK_FORMAT_R16G16B16A16_SFLOAT:
            return "RGBA16F";
        case VK_FORMAT_R32G32B32A32_SFLOAT:
            return "RGBA32F";
        case VK_FORMAT_R32G32_SFLOAT:
            return "RG32F";
        case VK_FORMAT_R16G16_SFLOAT:
            return "RG16F";
        case VK_FORMAT_R32_SFLOAT:
            return "R32F";
        case VK_FORMAT_R32_UINT:
            return "R32_UINT";
        case VK_FORMAT_R32_SINT:
            return "R32_SINT";
        case VK_FORMAT_R16_SFLOAT:
            return "R16F";
        case VK_FORMAT_R8_UNORM:
            return "R8_UNORM";
        case VK_FORMAT_B10G11R11_UFLOAT_PACK32:
            return "B10G11R11F";
        case VK_FORMAT_D32_SFLOAT:
            return "D32F";
        case VK_FORMAT_D16_UNORM:
            return "D16";
        case VK_FORMAT_D24_UNORM_S8_UINT:
            return "D24S8";
        default:
            return "format?";
    }
}

namespace {

std::string describe(const ResourceDecl& r) {
    if (r.kind == ResourceKind::Buffer) return fmt::format("buffer {} bytes", r.buffer.size);
    const ImageInfo& i = r.image;
    if (i.type == VK_IMAGE_TYPE_3D) {
        return fmt::format("image 3D {}x{}x{} {}{}", i.extent.width, i.extent.height,
                           i.extent.depth, format_name(i.format), i.layered_3d ? " layered" : "");
    }
    return fmt::format("image 2D {}x{}{} {}", i.extent.width, i.extent.height,
                       i.array_layers > 1 ? fmt::format("[{}]", i.array_layers) : "",
                       format_name(i.format));
}

std::string barrier_text(const RenderGraph& g, const Barrier& b) {
    std::string layout;
    if (b.kind == ResourceKind::Image) {
        layout = b.old_layout == b.new_layout ? fmt::format("{}", layout_name(b.new_layout))
                                              : fmt::format("{} -> {}", layout_name(b.old_layout),
                                                            layout_name(b.new_layout));
    }
    return fmt::format("{}: {}  {}/{} -> {}/{}", g.resource(b.resource).name, layout,
                       stage_names(b.src_stages), access_names(b.src_access),
                       stage_names(b.dst_stages), access_names(b.dst_access));
}

// A DOT string; "\n" in `s` stays a DOT line break.
std::string quoted(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"') out += '\\';
        out += c;
    }
    return out + "\"";
}

}  // namespace

std::string dump_text(const CompiledGraph& compiled, const std::vector<double>* gpu_ms) {
    const RenderGraph& g = *compiled.graph;
    std::string out;
    const size_t kept = compiled.order.size();
    out += fmt::format("render graph: {} nodes ({} kept, {} culled), {} resources on {} physical\n",
                       g.node_count(), kept, g.node_count() - kept, g.resource_count(),
                       compiled.plan.physical.size());
    out += "resources:\n";
    for (uint32_t r = 0; r < g.resource_count(); ++r) {
        const ResourceDecl& res = g.resource(r);
        const uint32_t p = compiled.plan.physical_of[r];
        out += fmt::format("  {:<24} {:<34} {:<10} versions 0..{}  {}\n", res.name, describe(res),
                           lifetime_name(res.lifetime), res.latest_version,
                           p == kNone ? std::string("unused") : fmt::format("physical #{}", p));
    }
    out += "nodes in execution order:\n";
    for (uint32_t n : compiled.order) {
        const NodeDecl& node = g.node(n);
        std::string time;
        if (gpu_ms && n < gpu_ms->size()) time = fmt::format("  {:.3f} ms", (*gpu_ms)[n]);
        out += fmt::format("  {} ({}{}){}{}\n", node.name, node_kind_name(node.kind),
                           node.pass_count > 1 ? fmt::format(", {} passes", node.pass_count) : "",
                           node.side_effect ? " [side effect]" : "", time);
        for (uint32_t pass = 0; pass < node.pass_count; ++pass) {
            const Step& step = compiled.step(n, pass);
            const std::string indent = node.pass_count > 1 ? "      " : "    ";
            if (node.pass_count > 1) out += fmt::format("    pass {}\n", pass);
            for (const Barrier& b : step.barriers) {
                out += fmt::format("{}barrier {}\n", indent, barrier_text(g, b));
            }
            for (const Access& a : node.accesses) {
                if (a.pass != pass) continue;
                const ResourceDecl& res = g.resource(a.resource);
                if (a.read_version != kNone && a.write_version != kNone) {
                    out += fmt::format("{}modify  {}@{} -> @{}  {}\n", indent, res.name,
                                       a.read_version, a.write_version, usage_name(a.usage));
                } else if (a.write_version != kNone) {
                    out += fmt::format("{}write   {}@{}  {}\n", indent, res.name, a.write_version,
                                       usage_name(a.usage));
                } else {
                    out += fmt::format("{}read    {}@{}  {}\n", indent, res.name, a.read_version,
                                       usage_name(a.usage));
                }
            }
        }
    }
    if (kept < g.node_count()) {
        out += "culled (nothing kept reads what they write):\n";
        for (uint32_t n = 0; n < g.node_count(); ++n) {
            if (compiled.alive[n]) continue;
            std::string writes;
            for (const Access& a : g.node(n).accesses) {
                if (a.write_version == kNone) continue;
                writes += (writes.empty() ? "" : ", ") +
                          fmt::format("{}@{}", g.resource(a.resource).name, a.write_version);
            }
            out += fmt::format("  {} ({}) writes {}\n", g.node(n).name,
                               node_kind_name(g.node(n).kind), writes.empty() ? "nothing" : writes);
        }
    }
    if (!compiled.final_barriers.empty()) {
        out += "final transitions:\n";
        for (const Barrier& b : compiled.final_barriers) {
            out += fmt::format("  barrier {}\n", barrier_text(g, b));
        }
    }
    return out;
}

std::string dump_graphviz(const CompiledGraph& compiled) {
    const RenderGraph& g = *compiled.graph;
    std::string out = "digraph render_graph {\n  rankdir=LR;\n  node [fontname=\"Helvetica\"];\n";
    for (uint32_t n = 0; n < g.node_count(); ++n) {
        const NodeDecl& node = g.node(n);
        const bool alive = compiled.alive[n];
        out += fmt::format("  n{} [shape=box, style=\"{}\", fillcolor=\"{}\", label={}];\n", n,
                           alive ? "filled" : "dashed", alive ? "#cfe2ff" : "#eeeeee",
                           quoted(fmt::format("{}\\n{}{}", node.name, node_kind_name(node.kind),
                                              alive ? "" : " (culled)")));
    }
    for (uint32_t r = 0; r < g.resource_count(); ++r) {
        const ResourceDecl& res = g.resource(r);
        for (uint32_t v = 0; v <= res.latest_version; ++v) {
            if (v == 0 && res.lifetime == Lifetime::Transient) continue;
            out +=
                fmt::format("  r{}v{} [shape=ellipse, style=filled, fillcolor=\"{}\", label={}];\n",
                            r, v, res.lifetime == Lifetime::Transient ? "#fff3cd" : "#d1e7dd",
                            quoted(fmt::format("{}@{}", res.name, v)));
        }
    }
    for (uint32_t n = 0; n < g.node_count(); ++n) {
        const NodeDecl& node = g.node(n);
        for (const Access& a : node.accesses) {
            if (a.write_version != kNone) {
                out += fmt::format("  n{} -> r{}v{} [label={}];\n", n, a.resource, a.write_version,
                                   quoted(usage_name(a.usage)));
            }
            if (a.read_version != kNone) {
                std::string label = usage_name(a.usage);
                if (compiled.alive[n]) {
                    for (const Barrier& b : compiled.step(n, a.pass).barriers) {
                        if (b.resource == a.resource && b.old_layout != b.new_layout) {
                            label += fmt::format("\\n{} -> {}", layout_name(b.old_layout),
                                                 layout_name(b.new_layout));
                        }
                    }
                }
                out += fmt::format("  r{}v{} -> n{} [label={}];\n", a.resource, a.read_version, n,
                                   quoted(label));
            }
        }
    }
    out += "}\n";
    return out;
}

}  // namespace eng::rg
