// The barriers and layout transitions the graph derives from the usage table.
#include <gtest/gtest.h>

#include <algorithm>

#include "engine/graph/node_context.hpp"
#include "graph_test_util.hpp"

namespace eng::test {
namespace {

using rg::Attachment;
using rg::Barrier;
using rg::ImageHandle;
using rg::NodeBuilder;
using rg::RenderGraph;
using rg::Usage;

constexpr VkPipelineStageFlags2 kGraphicsShaders =
    VK_PIPELINE_STAGE_2_PRE_RASTERIZATION_SHADERS_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT;

struct Expected {
    const char* resource;
    VkImageLayout old_layout, new_layout;
    VkPipelineStageFlags2 src_stages;
    VkAccessFlags2 src_access;
    VkPipelineStageFlags2 dst_stages;
    VkAccessFlags2 dst_access;
};

void expect_barriers(const RenderGraph& g, const std::vector<Barrier>& actual,
                     const std::vector<Expected>& expected, const std::string& where) {
    ASSERT_EQ(actual.size(), expected.size()) << where;
    for (size_t i = 0; i < expected.size(); ++i) {
        const Barrier& b = actual[i];
        const Expected& e = expected[i];
        SCOPED_TRACE(where + " barrier " + std::to_string(i));
        EXPECT_EQ(g.resource(b.resource).name, e.resource);
        EXPECT_EQ(b.old_layout, e.old_layout) << rg::layout_name(b.old_layout);
        EXPECT_EQ(b.new_layout, e.new_layout) << rg::layout_name(b.new_layout);
        EXPECT_EQ(b.src_stages, e.src_stages) << rg::stage_names(b.src_stages);
        EXPECT_EQ(b.src_access, e.src_access) << rg::access_names(b.src_access);
        EXPECT_EQ(b.dst_stages, e.dst_stages) << rg::stage_names(b.dst_stages);
        EXPECT_EQ(b.dst_access, e.dst_access) << rg::access_names(b.dst_access);
    }
}

// compute (storage write) -> graphics (sample it, render a colour target) -> compute (sample the
// colour target, write a buffer the host reads).
TEST(GraphBarriers, ComputeGraphicsComputeChain) {
    RenderGraph g;
    rg::ImportedBuffer host;
    host.buffer = reinterpret_cast<VkBuffer>(uintptr_t(0xb0));
    host.info.size = 1024;
    host.final = rg::ResourceState{VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_HOST_BIT,
                                   VK_ACCESS_2_HOST_READ_BIT};
    auto result = g.import_buffer("result", host);

    ImageHandle field = g.create_image("field", small_image());
    ImageHandle color = g.create_image("color", small_image(VK_FORMAT_R8G8B8A8_UNORM));
    field = g.add_node("simulate", rg::NodeKind::Compute, noop()).write(field);
    NodeBuilder draw = g.add_node("draw", rg::NodeKind::Graphics, noop());
    draw.read(field);
    color = draw.color(color, Attachment::cleared());
    NodeBuilder reduce = g.add_node("reduce", rg::NodeKind::Compute, noop());
    reduce.read(color);
    (void)reduce.write(result);

    const auto c = g.compile();
    ASSERT_EQ(order_names(c), (std::vector<std::string>{"simulate", "draw", "reduce"}));
    expect_barriers(
        g, c.step(0).barriers,
        {{"field", VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_NONE,
          VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
          VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT}},
        "simulate");
    expect_barriers(
        g, c.step(1).barriers,
        {{"field", VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
          VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
          kGraphicsShaders, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT},
         {"color", VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
          VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE,
          VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT}},
        "draw");
    // The host buffer starts idle: writing it needs no barrier.
    expect_barriers(
        g, c.step(2).barriers,
        {{"color", VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
          VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
          VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
          VK_ACCESS_2_SHADER_SAMPLED_READ_BIT}},
        "reduce");
    expect_barriers(g, c.final_barriers,
                    {{"result", VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_UNDEFINED,
                      VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT}},
                    "final");
}

// A multi-pass graphics node whose passes alternate between preparing a draw (a pass without
// attachments: a compute dispatch writing indirect arguments, after a copy that resets them) and
// the draw: the preparing passes are recorded outside rendering with compute stages, the draws
// inside rendering, and the arguments cross from one to the other with a barrier to the
// indirect stage (the graphics propagators' tile lists, tiles.hpp).
TEST(GraphBarriers, AGraphicsNodesPassWithoutAttachmentsIsAComputePass) {
    RenderGraph g;
    ImageHandle color = g.create_image("color", small_image(VK_FORMAT_R8G8B8A8_UNORM));
    struct D {};
    g.add_multipass_node<D>(
        "draws", rg::NodeKind::Graphics, 3,
        [&](NodeBuilder& node, D&) {
            auto args = node.pass(0).write(g.create_buffer("args", {16}), Usage::TransferDst);
            args = node.pass(1).modify(args, Usage::Atomic);
            NodeBuilder draw = node.pass(2);
            draw.read(args, Usage::IndirectBuffer);
            g.mark_output(draw.color(color, Attachment::cleared()));
        },
        [](const D&, rg::NodeContext& ctx) {
            for (uint32_t i = 0; i < ctx.pass_count(); ++i) {
                ctx.begin_pass(i);
                EXPECT_EQ(ctx.rendering() != nullptr, i == 2) << "pass " << i;
                ctx.end_pass();
            }
        });
    const auto c = g.compile();
    const uint32_t node = g.find_node("draws");
    EXPECT_EQ(g.node(node).pass_kind(0), rg::NodeKind::Compute);
    EXPECT_EQ(g.node(node).pass_kind(2), rg::NodeKind::Graphics);
    expect_barriers(g, c.step(node, 1).barriers,
                    {{"args", VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_UNDEFINED,
                      VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                      VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT}},
                    "the dispatch");
    const auto& draw = c.step(node, 2).barriers;
    ASSERT_EQ(draw.size(), 2u);
    EXPECT_EQ(g.resource(draw[0].resource).name, "args");
    EXPECT_EQ(draw[0].src_stages, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT);
    EXPECT_EQ(draw[0].dst_stages, VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT);
    EXPECT_EQ(draw[0].dst_access, VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT);
    rg::NullBackend backend;
    rg::execute(c, backend);
    const auto& t = backend.trace();
    EXPECT_EQ(
        std::count_if(t.begin(), t.end(),
                      [](const std::string& l) { return l.rfind("begin rendering", 0) == 0; }),
        1);
}

TEST(GraphBarriers, ReadsOfOneWriteShareOneBarrierPerStage) {
    RenderGraph g;
    ImageHandle x = g.create_image("x", small_image());
    x = g.add_node("write", rg::NodeKind::Compute, noop()).write(x);
    g.add_node("read1", rg::NodeKind::Compute, noop()).side_effect().read(x);
    g.add_node("read2", rg::NodeKind::Compute, noop()).side_effect().read(x);
    const auto c = g.compile();
    EXPECT_EQ(c.step(1).barriers.size(), 1u);
    EXPECT_TRUE(c.step(2).barriers.empty()) << "the second read needs nothing new";
}

TEST(GraphBarriers, WriteAfterReadWaitsForTheReaders) {
    RenderGraph g;
    auto buf = g.create_buffer("buf", {256});
    buf = g.add_node("fill", rg::NodeKind::Compute, noop()).write(buf);
    NodeBuilder reader = g.add_node("reader", rg::NodeKind::Graphics, noop());
    reader.read(buf, Usage::VertexBuffer);
    (void)reader.color(g.create_image("target", small_image()));
    reader.side_effect();
    auto buf2 = g.add_node("refill", rg::NodeKind::Compute, noop()).write(buf);
    g.mark_output(buf2);
    const auto c = g.compile();
    const auto& refill = c.step(g.find_node("refill")).barriers;
    ASSERT_EQ(refill.size(), 1u);
    // Waits for the vertex-input read (write after read) and, conservatively, orders after the
    // first write again (write after write).
    EXPECT_EQ(refill[0].src_stages, VK_PIPELINE_STAGE_2_VERTEX_ATTRIBUTE_INPUT_BIT |
                                        VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT);
    EXPECT_EQ(refill[0].src_access, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
    EXPECT_EQ(refill[0].dst_access, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
}

TEST(GraphBarriers, AtomicAccumulationsSerializeOnTheSameImage) {
    RenderGraph g;
    ImageHandle acc = g.create_image("accum", small_image(VK_FORMAT_R32_SFLOAT));
    acc = g.add_node("clear", rg::NodeKind::Transfer, noop()).write(acc, Usage::TransferDst);
    acc = g.add_node("add1", rg::NodeKind::Compute, noop()).modify(acc, Usage::Atomic);
    acc = g.add_node("add2", rg::NodeKind::Compute, noop()).modify(acc, Usage::Atomic);
    g.mark_output(acc);
    const auto c = g.compile();
    constexpr VkAccessFlags2 rw =
        VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
    expect_barriers(g, c.step(0).barriers,
                    {{"accum", VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 0,
                      0, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT}},
                    "clear");
    expect_barriers(g, c.step(1).barriers,
                    {{"accum", VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_GENERAL,
                      VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, rw}},
                    "add1");
    expect_barriers(g, c.step(2).barriers,
                    {{"accum", VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_GENERAL,
                      VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, rw}},
                    "add2");
}

TEST(GraphBarriers, AReadAfterAReadWriteWaitsForTheNewWrite) {
    // Found by synchronization validation: after modify() in the same stage as an earlier read,
    // the next read must still wait for the new write, even though an earlier barrier had made
    // the previous contents visible to that stage.
    RenderGraph g;
    auto buf = g.create_buffer("accum", {256});
    buf = g.add_node("init", rg::NodeKind::Compute, noop()).write(buf);
    NodeBuilder reader = g.add_node("read", rg::NodeKind::Compute, noop());
    reader.read(buf);
    reader.side_effect();
    buf = g.add_node("add", rg::NodeKind::Compute, noop()).modify(buf, Usage::StorageReadWrite);
    NodeBuilder pack = g.add_node("pack", rg::NodeKind::Compute, noop());
    pack.read(buf, Usage::StorageRead);
    pack.side_effect();
    const auto c = g.compile();
    const auto& barriers = c.step(g.find_node("pack")).barriers;
    ASSERT_EQ(barriers.size(), 1u);
    EXPECT_EQ(barriers[0].src_access, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
    EXPECT_EQ(barriers[0].dst_access, VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
}

TEST(GraphBarriers, ImportedImageStartsInItsStateAndEndsInTheRequestedOne) {
    RenderGraph g;
    rg::ImportedImage swap;
    swap.image = reinterpret_cast<VkImage>(uintptr_t(0x5));
    swap.info = small_image(VK_FORMAT_B8G8R8A8_SRGB);
    swap.initial = {VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, 0};
    swap.final = rg::ResourceState{VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_PIPELINE_STAGE_2_NONE,
                                   VK_ACCESS_2_NONE};
    ImageHandle back = g.import_image("backbuffer", swap);
    (void)g.add_node("tonemap", rg::NodeKind::Graphics, noop()).color(back);
    const auto c = g.compile();
    expect_barriers(
        g, c.step(0).barriers,
        {{"backbuffer", VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
          VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_NONE,
          VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT}},
        "tonemap");
    expect_barriers(
        g, c.final_barriers,
        {{"backbuffer", VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
          VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
          VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE}},
        "final");
    EXPECT_EQ(c.final_state_of(back).layout, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR);
}

TEST(GraphBarriers, ImportedImageAlreadyInTheRightLayoutNeedsOnlyADependency) {
    RenderGraph g;
    rg::ImportedImage tex;
    tex.image = reinterpret_cast<VkImage>(uintptr_t(0x6));
    tex.info = small_image();
    tex.initial = {VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, 0};
    ImageHandle h = g.import_image("texture", tex);
    NodeBuilder n = g.add_node("use", rg::NodeKind::Compute, noop());
    n.read(h);
    n.side_effect();
    const auto c = g.compile();
    EXPECT_TRUE(c.step(0).barriers.empty());
    EXPECT_TRUE(c.final_barriers.empty());
    EXPECT_EQ(c.final_state_of(h).layout, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
}

TEST(GraphBarriers, AnAliasedTransientWaitsForThePreviousOccupant) {
    RenderGraph g;
    auto info = small_image();
    ImageHandle a = g.create_image("a", info);
    ImageHandle b = g.create_image("b", info);
    a = g.add_node("make_a", rg::NodeKind::Compute, noop()).write(a);
    NodeBuilder use_a = g.add_node("use_a", rg::NodeKind::Compute, noop());
    use_a.read(a);
    ImageHandle mid =
        use_a.write(g.create_image("mid", rg::ImageInfo::image_2d(VK_FORMAT_R8_UNORM, 4, 4)));
    NodeBuilder make_b = g.add_node("make_b", rg::NodeKind::Compute, noop());
    make_b.read(mid);
    b = make_b.write(b);
    g.mark_output(b);
    const auto c = g.compile();
    ASSERT_EQ(c.plan.physical_of[a.index], c.plan.physical_of[b.index]);
    const auto& barriers = c.step(g.find_node("make_b")).barriers;
    const auto it = std::find_if(barriers.begin(), barriers.end(),
                                 [&](const Barrier& x) { return x.resource == b.index; });
    ASSERT_NE(it, barriers.end());
    EXPECT_EQ(it->old_layout, VK_IMAGE_LAYOUT_UNDEFINED) << "contents of 'a' are discarded";
    EXPECT_EQ(it->src_stages, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT)
        << "but its reads finish first";
}

}  // namespace
}  // namespace eng::test
