// Versioning, culling, ordering and allocation of the render graph, on the null backend.
#include <gtest/gtest.h>

#include "engine/graph/node_context.hpp"
#include "graph_test_util.hpp"

namespace eng::test {
namespace {

using rg::Attachment;
using rg::ImageHandle;
using rg::NodeBuilder;
using rg::RenderGraph;
using rg::Usage;

TEST(GraphVersions, WriteReturnsTheNextVersion) {
    RenderGraph g;
    ImageHandle a0 = g.create_image("a", small_image());
    EXPECT_EQ(a0.version, 0u);
    NodeBuilder first = g.add_node("first", rg::NodeKind::Compute, noop());
    ImageHandle a1 = first.write(a0);
    EXPECT_EQ(a1.index, a0.index);
    EXPECT_EQ(a1.version, 1u);
    NodeBuilder second = g.add_node("second", rg::NodeKind::Compute, noop());
    ImageHandle a2 = second.modify(a1, Usage::Atomic);
    EXPECT_EQ(a2.version, 2u);
    EXPECT_EQ(g.resource(a0.index).latest_version, 2u);
    EXPECT_EQ(g.resource(a0.index).writers, (std::vector<uint32_t>{0, 1}));
}

TEST(GraphVersions, WritingAStaleVersionNamesTheNodeThatWroteTheNewerOne) {
    RenderGraph g;
    ImageHandle a0 = g.create_image("lpv", small_image());
    (void)g.add_node("inject", rg::NodeKind::Compute, noop()).write(a0);
    NodeBuilder late = g.add_node("propagate", rg::NodeKind::Compute, noop());
    try {
        (void)late.write(a0);
        FAIL() << "expected an error";
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("'propagate'"), std::string::npos) << m;
        EXPECT_NE(m.find("'lpv'"), std::string::npos) << m;
        EXPECT_NE(m.find("'inject'"), std::string::npos) << m;
    }
}

TEST(GraphOrder, FollowsVersionsNotDeclarationOrder) {
    // "consumer" is declared first but reads what "producer" writes.
    RenderGraph g;
    ImageHandle x0 = g.create_image("x", small_image());
    ImageHandle out0 = g.create_image("out", small_image());
    NodeBuilder consumer = g.add_node("consumer", rg::NodeKind::Compute, noop());
    NodeBuilder producer = g.add_node("producer", rg::NodeKind::Compute, noop());
    ImageHandle x1 = producer.write(x0);
    consumer.read(x1);
    g.mark_output(consumer.write(out0));
    const auto compiled = g.compile();
    EXPECT_EQ(order_names(compiled), (std::vector<std::string>{"producer", "consumer"}));
}

TEST(GraphOrder, ReadersOfAVersionRunBeforeItsNextWriter) {
    RenderGraph g;
    ImageHandle x0 = g.create_image("x", small_image());
    ImageHandle y0 = g.create_image("y", small_image());
    NodeBuilder w1 = g.add_node("write1", rg::NodeKind::Compute, noop());
    ImageHandle x1 = w1.write(x0);
    // Declared in this order: the reader of x@1 comes after the writer of x@2.
    NodeBuilder w2 = g.add_node("write2", rg::NodeKind::Compute, noop());
    NodeBuilder reader = g.add_node("reader", rg::NodeKind::Compute, noop());
    ImageHandle x2 = w2.write(x1);
    reader.read(x1);
    g.mark_output(x2);
    g.mark_output(reader.write(y0));
    const auto compiled = g.compile();
    EXPECT_EQ(order_names(compiled), (std::vector<std::string>{"write1", "reader", "write2"}));
}

TEST(GraphCull, RemovesNodesWhoseOutputsNobodyReads) {
    RenderGraph g;
    ImageHandle src = g.create_image("src", small_image());
    struct D {
        ImageHandle out;
    };
    const auto& make = g.add_compute_node<D>(
        "make", [&](NodeBuilder& b, D& d) { d.out = b.write(src); },
        [](const D&, rg::NodeContext&) {});
    const auto& used = g.add_compute_node<D>(
        "used",
        [&](NodeBuilder& b, D& d) {
            b.read(make.out);
            d.out = b.write(b.create_image("used.out", small_image()));
        },
        [](const D&, rg::NodeContext&) {});
    g.add_compute_node<D>(
        "unused",
        [&](NodeBuilder& b, D& d) {
            b.read(make.out);
            d.out = b.write(b.create_image("unused.out", small_image()));
        },
        [](const D&, rg::NodeContext&) {});
    g.mark_output(used.out);
    const auto alive = rg::stages::cull(g);
    EXPECT_EQ(alive, (std::vector<bool>{true, true, false}));
    const auto compiled = g.compile();
    EXPECT_EQ(order_names(compiled), (std::vector<std::string>{"make", "used"}));
    EXPECT_EQ(compiled.plan.physical_of[g.find_resource("unused.out")], rg::kNone);
}

TEST(GraphCull, KeepsSideEffectsAndWritersOfImportedResources) {
    RenderGraph g;
    rg::ImportedBuffer imported;
    imported.buffer = reinterpret_cast<VkBuffer>(uintptr_t(0xb0));
    imported.info.size = 256;
    auto host = g.import_buffer("host", imported);
    (void)g.add_node("to_host", rg::NodeKind::Compute, noop()).write(host);
    auto tmp = g.create_buffer("tmp", {256});
    (void)g.add_node("readback", rg::NodeKind::Transfer, noop()).write(tmp, Usage::TransferDst);
    g.add_node("printer", rg::NodeKind::Compute, noop()).side_effect();
    (void)g.add_node("dead", rg::NodeKind::Compute, noop()).write(g.create_buffer("dead", {16}));
    const auto alive = rg::stages::cull(g);
    EXPECT_EQ(alive, (std::vector<bool>{true, false, true, false}));
}

TEST(GraphCull, AnUnusedVariantCostsNothing) {
    // Two interchangeable implementations of one stage write their own results; the consumer
    // reads one of them, so the other's nodes are culled and its resources never allocated.
    for (const char* chosen : {"gather", "scatter"}) {
        RenderGraph g;
        ImageHandle input = g.create_image("input", small_image());
        input = g.add_node("source", rg::NodeKind::Compute, noop()).write(input);
        std::map<std::string, ImageHandle> results;
        for (const char* variant : {"gather", "scatter"}) {
            NodeBuilder b =
                g.add_node(std::string("propagate.") + variant, rg::NodeKind::Compute, noop());
            b.read(input);
            results[variant] =
                b.write(g.create_image(std::string("result.") + variant, small_image()));
        }
        NodeBuilder resolve = g.add_node("resolve", rg::NodeKind::Compute, noop());
        resolve.read(results[chosen]);
        g.mark_output(resolve.write(g.create_image("final", small_image())));
        const auto compiled = g.compile();
        EXPECT_EQ(
            order_names(compiled),
            (std::vector<std::string>{"source", std::string("propagate.") + chosen, "resolve"}));
        const std::string other = std::string(chosen) == "gather" ? "scatter" : "gather";
        EXPECT_EQ(compiled.plan.physical_of[g.find_resource("result." + other)], rg::kNone);
    }
}

TEST(GraphAllocate, TransientsWithDisjointLifetimesShareMemory) {
    RenderGraph g;
    auto info = small_image();
    ImageHandle a = g.create_image("a", info);
    ImageHandle b = g.create_image("b", info);
    ImageHandle c = g.create_image("c", info);
    ImageHandle d = g.create_image("d", rg::ImageInfo::image_2d(VK_FORMAT_R8G8B8A8_UNORM, 64, 64));
    NodeBuilder n1 = g.add_node("n1", rg::NodeKind::Compute, noop());
    a = n1.write(a);
    NodeBuilder n2 = g.add_node("n2", rg::NodeKind::Compute, noop());
    n2.read(a);
    b = n2.write(b);
    NodeBuilder n3 = g.add_node("n3", rg::NodeKind::Compute, noop());
    n3.read(b);
    c = n3.write(c);  // a is dead by now: c can take its memory
    d = n3.write(d);  // another format: never shares with a/b/c
    NodeBuilder n4 = g.add_node("n4", rg::NodeKind::Compute, noop());
    n4.read(c);
    n4.read(d);
    g.mark_output(n4.write(g.create_buffer("out", {64})));
    const auto order = rg::stages::order(g, rg::stages::cull(g));
    const auto plan = rg::stages::allocate(g, order, {});
    const auto p = [&](const char* name) { return plan.physical_of[g.find_resource(name)]; };
    EXPECT_EQ(p("a"), p("c"));
    EXPECT_NE(p("a"), p("b"));
    EXPECT_NE(p("d"), p("a"));
    EXPECT_NE(p("d"), p("b"));
    // The shared image carries the usage of both occupants.
    EXPECT_EQ(plan.physical[p("a")].image.extra_usage & VK_IMAGE_USAGE_STORAGE_BIT,
              VK_IMAGE_USAGE_STORAGE_BIT);
    EXPECT_EQ(plan.physical[p("a")].image.extra_usage & VK_IMAGE_USAGE_SAMPLED_BIT,
              VK_IMAGE_USAGE_SAMPLED_BIT);
    const auto no_alias = rg::stages::allocate(g, order, {.alias_transients = false});
    EXPECT_NE(no_alias.physical_of[g.find_resource("a")],
              no_alias.physical_of[g.find_resource("c")]);
}

TEST(GraphAllocate, ImportedAndPersistentResourcesAreNeverShared) {
    RenderGraph g;
    rg::ImportedImage imp;
    imp.image = reinterpret_cast<VkImage>(uintptr_t(0x10));
    imp.info = small_image();
    ImageHandle host = g.import_image("host", imp);
    ImageHandle keep = g.import_image("history", imp, rg::Lifetime::Persistent);
    ImageHandle t = g.create_image("temp", small_image());
    NodeBuilder n1 = g.add_node("n1", rg::NodeKind::Compute, noop());
    n1.read(host);
    t = n1.write(t);
    NodeBuilder n2 = g.add_node("n2", rg::NodeKind::Compute, noop());
    n2.read(t);
    keep = n2.write(keep);
    const auto compiled = g.compile();
    const auto& plan = compiled.plan;
    EXPECT_EQ(plan.physical.size(), 3u);
    EXPECT_EQ(plan.physical[plan.physical_of[host.index]].lifetime, rg::Lifetime::Imported);
    EXPECT_EQ(plan.physical[plan.physical_of[keep.index]].lifetime, rg::Lifetime::Persistent);
    EXPECT_EQ(plan.physical[plan.physical_of[t.index]].occupants, (std::vector<uint32_t>{t.index}));
}

TEST(GraphExecute, RunsKeptNodesInOrderWithTheirPassesAndRendering) {
    RenderGraph g;
    std::vector<std::string> ran;
    struct D {
        ImageHandle color, depth;
    };
    ImageHandle c = g.create_image("color", small_image(VK_FORMAT_R8G8B8A8_UNORM));
    ImageHandle z = g.create_image("depth", small_image(VK_FORMAT_D32_SFLOAT));
    const D& draw = g.add_graphics_node<D>(
        "draw",
        [&](NodeBuilder& b, D& d) {
            d.color = b.color(c, Attachment::cleared(0, 0, 0, 1));
            d.depth = b.depth(z);
        },
        [&](const D& d, rg::NodeContext& ctx) {
            ran.push_back(ctx.name());
            ASSERT_NE(ctx.rendering(), nullptr);
            EXPECT_EQ(ctx.rendering()->colors.size(), 1u);
            EXPECT_TRUE(ctx.rendering()->depth.has_value());
            EXPECT_NE(ctx.view(d.color), VK_NULL_HANDLE);
        });
    g.add_compute_node<D>(
        "post",
        [&](NodeBuilder& b, D&) {
            b.read(draw.color);
            b.side_effect();
        },
        [&](const D&, rg::NodeContext& ctx) { ran.push_back(ctx.name()); });
    const auto compiled = g.compile();
    rg::NullBackend backend;
    rg::execute(compiled, backend);
    EXPECT_EQ(ran, (std::vector<std::string>{"draw", "post"}));
    const auto& t = backend.trace();
    EXPECT_NE(std::find(t.begin(), t.end(), "begin rendering 64x64x1 colors=[color] depth=depth"),
              t.end());
}

TEST(GraphExecute, MultiPassNodeRecordsACpuLoopOfPasses) {
    // Ping-pong between two images over 4 passes, the shape of the LPV graphics propagation.
    RenderGraph g;
    constexpr uint32_t kPasses = 4;
    ImageHandle a =
        g.create_image("a", rg::ImageInfo::image_3d(VK_FORMAT_R16G16B16A16_SFLOAT, 8, 8, 8, true));
    ImageHandle b =
        g.create_image("b", rg::ImageInfo::image_3d(VK_FORMAT_R16G16B16A16_SFLOAT, 8, 8, 8, true));
    a = g.add_node("inject", rg::NodeKind::Compute, noop()).write(a);
    struct D {
        ImageHandle result;
    };
    const D& prop = g.add_multipass_node<D>(
        "propagate", rg::NodeKind::Graphics, kPasses,
        [&](NodeBuilder& node, D& d) {
            ImageHandle src = a, dst = b;
            for (uint32_t i = 0; i < kPasses; ++i) {
                NodeBuilder p = node.pass(i);
                p.read(src);
                ImageHandle written = p.color(dst, Attachment::cleared());
                dst = src;
                src = written;
            }
            d.result = src;
        },
        [](const D&, rg::NodeContext& ctx) {
            for (uint32_t i = 0; i < ctx.pass_count(); ++i) {
                ctx.begin_pass(i);
                EXPECT_EQ(ctx.rendering()->layer_count, 8u);
                ctx.end_pass();
            }
        });
    g.mark_output(prop.result);
    const auto compiled = g.compile();
    ASSERT_EQ(compiled.steps.size(), 1u + kPasses);
    // Each pass after the first turns the previous target into a texture and the old texture into
    // a target.
    for (uint32_t i = 1; i < kPasses; ++i) {
        const auto& s = compiled.step(g.find_node("propagate"), i);
        ASSERT_EQ(s.barriers.size(), 2u) << "pass " << i;
        EXPECT_EQ(s.barriers[0].new_layout, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
        EXPECT_EQ(s.barriers[0].old_layout, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
        EXPECT_EQ(s.barriers[1].new_layout, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
        EXPECT_EQ(s.barriers[1].old_layout, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    }
    rg::NullBackend backend;
    rg::execute(compiled, backend);
    const auto& t = backend.trace();
    EXPECT_EQ(std::count(t.begin(), t.end(), "begin rendering 8x8x8 colors=[a] depth=-") +
                  std::count(t.begin(), t.end(), "begin rendering 8x8x8 colors=[b] depth=-"),
              kPasses);
}

}  // namespace
}  // namespace eng::test
