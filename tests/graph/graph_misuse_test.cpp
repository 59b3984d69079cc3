// Misuse of the graph is an eng::Error whose message names the node and the resource.
#include <gtest/gtest.h>

#include "engine/graph/node_context.hpp"
#include "graph_test_util.hpp"

namespace eng::test {
namespace {

using rg::ImageHandle;
using rg::NodeBuilder;
using rg::RenderGraph;
using rg::Usage;

// Runs `f` and checks it throws an eng::Error mentioning every fragment.
template <typename F>
void expect_error(F&& f, std::initializer_list<const char*> fragments) {
    try {
        f();
        ADD_FAILURE() << "expected an eng::Error";
    } catch (const Error& e) {
        const std::string m = e.what();
        for (const char* frag : fragments) EXPECT_NE(m.find(frag), std::string::npos) << m;
    }
}

TEST(GraphMisuse, ReadingWhatNobodyWrote) {
    RenderGraph g;
    ImageHandle x = g.create_image("gbuffer.normal", small_image());
    NodeBuilder n = g.add_node("lighting", rg::NodeKind::Compute, noop());
    n.read(x);
    n.side_effect();
    expect_error([&] { g.compile(); }, {"'lighting'", "'gbuffer.normal'", "nobody wrote"});
}

TEST(GraphMisuse, ACycle) {
    RenderGraph g;
    ImageHandle x = g.create_image("x", small_image());
    ImageHandle y = g.create_image("y", small_image());
    NodeBuilder a = g.add_node("a", rg::NodeKind::Compute, noop());
    NodeBuilder b = g.add_node("b", rg::NodeKind::Compute, noop());
    ImageHandle x1 = b.write(x);
    a.read(x1);
    ImageHandle y1 = a.write(y);
    b.read(y1);
    g.mark_output(x1);
    expect_error([&] { g.compile(); }, {"cycle", "'a' -> 'b'", "'b' -> 'a'", "x@1", "y@1"});
}

TEST(GraphMisuse, AnUndeclaredAccessInExecute) {
    RenderGraph g;
    ImageHandle secret = g.create_image("shadow.map", small_image(VK_FORMAT_D32_SFLOAT));
    secret =
        g.add_node("shadows", rg::NodeKind::Transfer, noop()).write(secret, Usage::TransferDst);
    g.mark_output(secret);
    g.add_node("lighting", rg::NodeKind::Compute, [&](rg::NodeContext& ctx) {
         ctx.image(secret);
     }).side_effect();
    const auto compiled = g.compile();
    rg::NullBackend backend;
    expect_error([&] { rg::execute(compiled, backend); },
                 {"'lighting'", "'shadow.map'", "without declaring"});
}

TEST(GraphMisuse, AUsageOnTheWrongKindOfResource) {
    RenderGraph g;
    auto buf = g.create_buffer("params", {64});
    buf = g.add_node("fill", rg::NodeKind::Transfer, noop()).write(buf, Usage::TransferDst);
    NodeBuilder n = g.add_node("shade", rg::NodeKind::Compute, noop());
    n.read(buf, Usage::Sampled);
    n.side_effect();
    expect_error([&] { g.compile(); }, {"'shade'", "'params'", "sampled"});
}

TEST(GraphMisuse, AnAttachmentInAComputeNode) {
    RenderGraph g;
    ImageHandle x = g.create_image("target", small_image());
    (void)g.add_node("blur", rg::NodeKind::Compute, noop()).side_effect().color(x);
    expect_error([&] { g.compile(); }, {"'blur'", "'target'", "only graphics nodes"});
}

TEST(GraphMisuse, AColourImageAsDepth) {
    RenderGraph g;
    ImageHandle x = g.create_image("albedo", small_image());
    (void)g.add_node("gbuffer", rg::NodeKind::Graphics, noop()).side_effect().depth(x);
    expect_error([&] { g.compile(); }, {"'gbuffer'", "'albedo'", "depth"});
}

TEST(GraphMisuse, AttachmentsOfDifferentSizes) {
    RenderGraph g;
    ImageHandle a = g.create_image("a", small_image());
    ImageHandle b = g.create_image("b", rg::ImageInfo::image_2d(VK_FORMAT_R8G8B8A8_UNORM, 32, 32));
    NodeBuilder n = g.add_node("mrt", rg::NodeKind::Graphics, noop());
    (void)n.color(a);
    (void)n.color(b);
    n.side_effect();
    expect_error([&] { g.compile(); }, {"'mrt'", "'b'", "32x32"});
}

TEST(GraphMisuse, AGraphicsNodeWithoutTargets) {
    RenderGraph g;
    g.add_node("draw", rg::NodeKind::Graphics, noop()).side_effect();
    expect_error([&] { g.compile(); }, {"'draw'", "no attachment"});
}

// A copy inside a pass that renders is still refused.
TEST(GraphMisuse, ACopyInAGraphicsPassThatRenders) {
    RenderGraph g;
    ImageHandle color = g.create_image("color", small_image(VK_FORMAT_R8G8B8A8_UNORM));
    NodeBuilder draw = g.add_node("draw", rg::NodeKind::Graphics, noop());
    (void)draw.write(g.create_buffer("args", {16}), Usage::TransferDst);
    g.mark_output(draw.color(color, rg::Attachment::cleared()));
    expect_error([&] { g.compile(); }, {"'draw'", "'args'", "renders", "without attachments"});
}

TEST(GraphMisuse, TwoLayoutsInOnePass) {
    RenderGraph g;
    ImageHandle x = g.create_image("x", small_image());
    x = g.add_node("w", rg::NodeKind::Compute, noop()).write(x);
    NodeBuilder n = g.add_node("both", rg::NodeKind::Compute, noop());
    n.read(x, Usage::Sampled);
    g.mark_output(n.modify(x, Usage::StorageReadWrite));
    expect_error([&] { g.compile(); }, {"'both'", "'x'", "one layout"});
}

TEST(GraphMisuse, AMultiPassNodeThatSkipsPasses) {
    RenderGraph g;
    ImageHandle x = g.create_image("x", small_image());
    struct D {};
    g.add_multipass_node<D>(
        "loop", rg::NodeKind::Compute, 3,
        [&](NodeBuilder& b, D&) {
            ImageHandle h = x;
            for (uint32_t i = 0; i < 3; ++i) h = b.pass(i).write(h);
            b.side_effect();
        },
        [](const D&, rg::NodeContext& ctx) {
            ctx.begin_pass(0);
            ctx.end_pass();
        });
    const auto compiled = g.compile();
    rg::NullBackend backend;
    expect_error([&] { rg::execute(compiled, backend); }, {"'loop'", "1 of its 3 passes"});
}

TEST(GraphMisuse, APassReadingWhatItsOwnLaterPassWrites) {
    RenderGraph g;
    ImageHandle x = g.create_image("x", small_image());
    x = g.add_node("w", rg::NodeKind::Compute, noop()).write(x);
    NodeBuilder loop = g.add_node("loop", rg::NodeKind::Compute, noop(), 2);
    ImageHandle x2 = loop.pass(1).write(x);
    loop.pass(0).read(x2);
    g.mark_output(x2);
    expect_error([&] { g.compile(); }, {"'loop'", "pass 0", "x@2"});
}

TEST(GraphMisuse, AnOutputNobodyWrites) {
    RenderGraph g;
    g.mark_output(g.create_image("final", small_image()));
    expect_error([&] { g.compile(); }, {"'final'", "no node writes"});
}

TEST(GraphMisuse, BlackboardNamesWhatIsMissing) {
    RenderGraph g;
    g.blackboard().put("gbuffer.albedo", g.create_image("albedo", small_image()));
    expect_error([&] { g.blackboard().image("rsm.flux"); }, {"'rsm.flux'", "gbuffer.albedo"});
}

}  // namespace
}  // namespace eng::test
