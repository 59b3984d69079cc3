// Modules register node factories and variants by name; the caller builds a variant by name.
#include <gtest/gtest.h>

#include "engine/module/registry.hpp"
#include "graph_test_util.hpp"

namespace eng::test {
namespace {

using rg::RenderGraph;

// A module with one producer and two interchangeable consumers.
class BlurModule final : public mod::Module {
public:
    std::string_view name() const override { return "blur"; }
    vk::DeviceRequirements requirements() const override {
        vk::DeviceRequirements r;
        r.want(vk::Feature::ShaderImageFloat32AtomicAdd);
        return r;
    }
    void register_nodes(mod::Registry& registry) override {
        ++registrations;
        registry.add_node(
            {"blur.source", {}, {"blur.input"}, [](RenderGraph& g) {
                 auto h = g.create_image("input", small_image());
                 h = g.add_node("blur.source", rg::NodeKind::Compute, noop()).write(h);
                 g.blackboard().put("blur.input", h);
             }});
        for (const char* v : {"gather", "scatter"}) {
            const std::string node = std::string("blur.") + v;
            registry.add_node({node, {"blur.input"}, {"blur.output"}, [node](RenderGraph& g) {
                                   auto b = g.add_node(node, rg::NodeKind::Compute, noop());
                                   b.read(g.blackboard().image("blur.input"));
                                   auto out = b.write(g.create_image(node + ".out", small_image()));
                                   g.blackboard().put("blur.output", out);
                               }});
            registry.add_variant({"blur", v, {"blur.source", node}});
        }
    }
    int registrations = 0;
};

TEST(Registry, VariantsAreListedAndBuiltByName) {
    mod::Registry registry;
    auto& m = registry.add<BlurModule>();
    EXPECT_EQ(m.registrations, 1);
    EXPECT_EQ(registry.variants("blur"), (std::vector<std::string>{"gather", "scatter"}));
    for (const char* v : {"gather", "scatter"}) {
        RenderGraph g;
        registry.build(g, "blur", v);
        g.mark_output(g.blackboard().image("blur.output"));
        const auto compiled = g.compile();
        EXPECT_EQ(order_names(compiled),
                  (std::vector<std::string>{"blur.source", std::string("blur.") + v}));
    }
}

TEST(Registry, RequirementsOfModulesAreMerged) {
    mod::Registry registry;
    registry.add<BlurModule>();
    const auto r = registry.requirements();
    EXPECT_EQ(r.optional_features,
              (std::vector<vk::Feature>{vk::Feature::ShaderImageFloat32AtomicAdd}));
}

TEST(Registry, AnUnknownVariantListsTheChoices) {
    mod::Registry registry;
    registry.add<BlurModule>();
    RenderGraph g;
    try {
        registry.build(g, "blur", "magic");
        FAIL();
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("'magic'"), std::string::npos) << m;
        EXPECT_NE(m.find("gather, scatter"), std::string::npos) << m;
    }
}

TEST(Registry, AMissingInputNamesWhoProducesIt) {
    mod::Registry registry;
    registry.add<BlurModule>();
    RenderGraph g;
    try {
        registry.build_node(g, "blur.gather");
        FAIL();
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("'blur.input'"), std::string::npos) << m;
        EXPECT_NE(m.find("blur.source"), std::string::npos) << m;
    }
}

TEST(Registry, RegisteringTwiceIsAnError) {
    mod::Registry registry;
    registry.add<BlurModule>();
    EXPECT_THROW(registry.add<BlurModule>(), Error);
}

}  // namespace
}  // namespace eng::test
