#include "engine/module/registry.hpp"

#include "engine/vk/context.hpp"

#include "engine/util/error.hpp"

namespace eng::mod {
namespace {

template <typename Map>
std::string keys(const Map& map) {
    std::string s;
    for (const auto& [k, v] : map) s += (s.empty() ? "" : ", ") + k;
    return s.empty() ? "(none)" : s;
}

}  // namespace

Module& Registry::add(std::unique_ptr<Module> module) {
    if (!module) fail("Registry::add: null module");
    if (this->module(module->name())) fail("module '{}' is registered twice", module->name());
    if (context_) {
        const vk::DeviceRequirements needs = module->requirements();
        std::vector<std::string> missing;
        for (const std::string& e : needs.extensions) {
            if (!context_->has_extension(e)) missing.push_back(e);
        }
        for (vk::Feature f : needs.features) {
            if (!context_->has(f)) missing.push_back(vk::feature_name(f));
        }
        if (!missing.empty()) {
            std::string list;
            for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
            fail(
                "module '{}' needs {}, which device '{}' was created without: pass the module's "
                "requirements to the Context (ContextDesc::requirements), or enable them when "
                "the host creates the device it lends",
                module->name(), list, context_->info().name);
        }
    }
    modules_.push_back(std::move(module));
    Module& m = *modules_.back();
    m.register_nodes(*this);
    return m;
}

void Registry::add_node(NodeFactory factory) {
    if (factory.name.empty() || !factory.build)
        fail("a node factory needs a name and a build function");
    if (nodes_.count(factory.name)) fail("node factory '{}' is registered twice", factory.name);
    const std::string name = factory.name;
    nodes_.emplace(name, std::move(factory));
}

void Registry::add_variant(Variant variant) {
    for (const auto& n : variant.nodes) {
        if (!nodes_.count(n)) {
            fail("variant '{}' of '{}' lists node '{}', which is not registered (known: {})",
                 variant.name, variant.stage, n, keys(nodes_));
        }
    }
    auto& stage = variants_[variant.stage];
    if (stage.count(variant.name)) {
        fail("variant '{}' of '{}' is registered twice", variant.name, variant.stage);
    }
    const std::string name = variant.name;
    stage.emplace(name, std::move(variant));
}

const NodeFactory& Registry::node(std::string_view name) const {
    auto it = nodes_.find(name);
    if (it == nodes_.end())
        fail("no node factory '{}' is registered (known: {})", name, keys(nodes_));
    return it->second;
}

const Variant& Registry::variant(std::string_view stage, std::string_view name) const {
    auto s = variants_.find(stage);
    if (s == variants_.end()) {
        fail("no stage '{}' has variants (stages: {}); is its module registered?", stage,
             keys(variants_));
    }
    auto v = s->second.find(name);
    if (v == s->second.end()) {
        fail("'{}' has no variant '{}'; choose one of: {}", stage, name, keys(s->second));
    }
    return v->second;
}

std::vector<std::string> Registry::stages() const {
    std::vector<std::string> out;
    for (const auto& [k, v] : variants_) out.push_back(k);
    return out;
}

std::vector<std::string> Registry::variants(std::string_view stage) const {
    std::vector<std::string> out;
    auto s = variants_.find(stage);
    if (s == variants_.end()) return out;
    for (const auto& [k, v] : s->second) out.push_back(k);
    return out;
}

std::vector<std::string> Registry::nodes() const {
    std::vector<std::string> out;
    for (const auto& [k, v] : nodes_) out.push_back(k);
    return out;
}

Module* Registry::module(std::string_view name) const {
    for (const auto& m : modules_) {
        if (m->name() == name) return m.get();
    }
    return nullptr;
}

void Registry::build_node(rg::RenderGraph& graph, std::string_view name) const {
    const NodeFactory& factory = node(name);
    for (const auto& input : factory.inputs) {
        if (graph.blackboard().has(input)) continue;
        std::string producers;
        for (const auto& [n, f] : nodes_) {
            for (const auto& out : f.outputs) {
                if (out == input) producers += (producers.empty() ? "" : ", ") + n;
            }
        }
        fail(
            "node '{}' needs '{}' on the blackboard, which nothing has published yet; build "
            "first one of: {}",
            factory.name, input,
            producers.empty() ? "(no registered node publishes it)" : producers);
    }
    factory.build(graph);
    for (const auto& output : factory.outputs) {
        if (!graph.blackboard().has(output)) {
            fail("node factory '{}' promised to publish '{}' but did not", factory.name, output);
        }
    }
}

void Registry::build(rg::RenderGraph& graph, std::string_view stage,
                     std::string_view variant_name) const {
    for (const auto& n : variant(stage, variant_name).nodes) build_node(graph, n);
}

vk::DeviceRequirements Registry::requirements() const {
    vk::DeviceRequirements r;
    for (const auto& m : modules_) r.merge(m->requirements());
    return r;
}

}  // namespace eng::mod
