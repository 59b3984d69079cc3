#pragma once
// Modules and their node sets.
//
// A Module contributes node factories through one explicit call, register_nodes(Registry&)
// (explicit because static self-registration is dropped by the linker from static libraries).
// A node factory adds nodes to a graph, reading its inputs from the graph's blackboard by name and
// publishing its outputs there: that is the module's contract. A Variant is a named, ordered set of
// node factories implementing one stage ("lpv.propagation" -> "compute-gather"); the caller picks
// variants by name at run time, and may build several: nodes whose outputs nobody reads are
// culled, so an unused variant costs nothing on the GPU.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "engine/graph/render_graph.hpp"
#include "engine/vk/features.hpp"

namespace eng::vk {
class Context;
}  // namespace eng::vk

namespace eng::mod {

class Registry;

struct NodeFactory {
    std::string name;                  // "lpv.inject.compute"
    std::vector<std::string> inputs;   // blackboard names it reads
    std::vector<std::string> outputs;  // blackboard names it publishes
    std::function<void(rg::RenderGraph&)> build;
    std::string description;
};

struct Variant {
    std::string stage;               // "lpv.propagation"
    std::string name;                // "compute-gather"
    std::vector<std::string> nodes;  // node factory names, in build order
    std::string description;
};

class Module {
public:
    virtual ~Module() = default;
    virtual std::string_view name() const = 0;
    // Device features and extensions the module's nodes need; merged before device creation.
    virtual vk::DeviceRequirements requirements() const { return {}; }
    // The one registration call.
    virtual void register_nodes(Registry& registry) = 0;
};

class Registry {
public:
    // With a context, add() checks each module's requirements() against the device the context
    // holds, so that a device made (or lent) without what a module needs is refused when the
    // module is registered, by name, not later as a validation error or a missing function.
    explicit Registry(const vk::Context* context = nullptr) : context_(context) {}

    // Takes ownership, checks its requirements (with a context) and calls register_nodes once.
    Module& add(std::unique_ptr<Module> module);
    template <typename M, typename... Args>
    M& add(Args&&... args) {
        return static_cast<M&>(add(std::make_unique<M>(std::forward<Args>(args)...)));
    }

    void add_node(NodeFactory factory);
    void add_variant(Variant variant);

    const NodeFactory& node(std::string_view name) const;
    const Variant& variant(std::string_view stage, std::string_view name) const;
    std::vector<std::string> stages() const;
    std::vector<std::string> variants(std::string_view stage) const;
    std::vector<std::string> nodes() const;
    Module* module(std::string_view name) const;

    // Runs one factory (checking its inputs are on the blackboard and that it published its
    // outputs) / every factory of a variant, in order.
    void build_node(rg::RenderGraph& graph, std::string_view node) const;
    void build(rg::RenderGraph& graph, std::string_view stage, std::string_view variant) const;

    vk::DeviceRequirements requirements() const;

private:
    const vk::Context* context_ = nullptr;
    std::vector<std::unique_ptr<Module>> modules_;
    std::map<std::string, NodeFactory, std::less<>> nodes_;
    std::map<std::string, std::map<std::string, Variant, std::less<>>, std::less<>> variants_;
};

}  // namespace eng::mod
