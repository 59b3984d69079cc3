// The dumps of a compiled graph read like the graph: nodes, resources, versions, barriers, culling.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "engine/graph/node_context.hpp"
#include "graph_test_util.hpp"

namespace eng::test {
namespace {

using rg::Attachment;
using rg::ImageHandle;
using rg::NodeBuilder;
using rg::RenderGraph;
using rg::Usage;

std::filesystem::path dump_dir() {
    std::filesystem::path dir = std::filesystem::path(TEST_OUTPUT_DIR) / "GraphDump";
    std::filesystem::create_directories(dir);
    return dir;
}

// A miniature of the GI frame: inject, two interchangeable propagation variants of which one is
// used, and a resolve into an imported target.
void build_example(RenderGraph& g, const std::string& variant) {
    rg::ImportedImage target;
    target.image = reinterpret_cast<VkImage>(uintptr_t(0x77));
    target.info = small_image(VK_FORMAT_R8G8B8A8_UNORM);
    target.final = rg::ResourceState{VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                                     VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                                     VK_ACCESS_2_SHADER_SAMPLED_READ_BIT};
    ImageHandle out = g.import_image("frame", target);
    const auto volume = rg::ImageInfo::image_3d(VK_FORMAT_R16G16B16A16_SFLOAT, 32, 32, 32);
    ImageHandle lpv = g.create_image("lpv", volume);
    lpv = g.add_node("inject", rg::NodeKind::Compute, noop()).write(lpv);
    std::map<std::string, ImageHandle> results;
    for (const char* v : {"gather", "scatter"}) {
        NodeBuilder b = g.add_node(std::string("propagate.") + v, rg::NodeKind::Compute, noop());
        b.read(lpv);
        ImageHandle acc = g.create_image(std::string("accum.") + v, volume);
        results[v] =
            b.write(acc, std::string(v) == "scatter" ? Usage::Atomic : Usage::StorageWrite);
    }
    NodeBuilder resolve = g.add_node("resolve", rg::NodeKind::Graphics, noop());
    resolve.read(results.at(variant));
    (void)resolve.color(out, Attachment::cleared());
}

TEST(GraphDump, TextReadsLikeTheGraph) {
    RenderGraph g;
    build_example(g, "gather");
    const auto compiled = g.compile();
    const std::string text = rg::dump_text(compiled);
    std::ofstream(dump_dir() / "example.txt") << text;
    for (const char* expected : {
             "4 nodes (3 kept, 1 culled)",
             "inject (compute)",
             "propagate.gather (compute)",
             "resolve (graphics)",
             "write   lpv@1  storage-write",
             "read    lpv@1  sampled",
             "barrier lpv: GENERAL -> SHADER_READ_ONLY_OPTIMAL  "
             "COMPUTE_SHADER/SHADER_STORAGE_WRITE -> "
             "COMPUTE_SHADER/SHADER_SAMPLED_READ",
             "barrier frame: UNDEFINED -> COLOR_ATTACHMENT_OPTIMAL",
             "culled (nothing kept reads what they write):\n  propagate.scatter (compute) writes "
             "accum.scatter@1",
             "accum.scatter",
             "unused",
             "imported",
             "final transitions:\n  barrier frame: COLOR_ATTACHMENT_OPTIMAL -> "
             "SHADER_READ_ONLY_OPTIMAL",
         }) {
        EXPECT_NE(text.find(expected), std::string::npos) << "missing: " << expected << "\n"
                                                          << text;
    }
    // Times, when given, are printed beside the nodes.
    std::vector<double> ms(g.node_count(), 0.25);
    EXPECT_NE(rg::dump_text(compiled, &ms).find("inject (compute)  0.250 ms"), std::string::npos);
}

TEST(GraphDump, SwappingTheVariantCullsTheOther) {
    RenderGraph g;
    build_example(g, "scatter");
    const std::string text = rg::dump_text(g.compile());
    EXPECT_NE(text.find("propagate.gather (compute) writes accum.gather@1"), std::string::npos)
        << text;
    EXPECT_NE(text.find("write   accum.scatter@1  atomic"), std::string::npos) << text;
}

TEST(GraphDump, GraphvizHasNodesVersionsAndCulledNodes) {
    RenderGraph g;
    build_example(g, "gather");
    const std::string dot = rg::dump_graphviz(g.compile());
    std::ofstream(dump_dir() / "example.dot") << dot;
    for (const char* expected :
         {"digraph render_graph", "inject", "\"lpv@1\"", "propagate.scatter\\ncompute (culled)",
          "style=\"dashed\"", "GENERAL -> SHADER_READ_ONLY_OPTIMAL", "\"frame@0\""}) {
        EXPECT_NE(dot.find(expected), std::string::npos) << "missing: " << expected << "\n" << dot;
    }
}

}  // namespace
}  // namespace eng::test
