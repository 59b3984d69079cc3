// A persistent image keeps its contents and its state from one frame's graph to the next.
#include <gtest/gtest.h>

#include "engine/graph/executor.hpp"
#include "engine/graph/node_context.hpp"
#include "engine/graph/persistent.hpp"
#include "engine/graph/readback.hpp"
#include "gpu_fixture.hpp"

namespace eng::test {
namespace {

struct FillPush {
    float offset;
    uint32_t width, height;
};

class Persistent : public GpuTest {};

TEST_F(Persistent, ContentsAndStateCarryAcrossFrames) {
    auto info = rg::ImageInfo::image_2d(VK_FORMAT_R32_SFLOAT, 8, 8);
    info.extra_usage = VK_IMAGE_USAGE_TRANSFER_SRC_BIT;  // the readback
    rg::PersistentImage history(context(), info, "history");
    rg::ImageReadback readback(context(), rg::ImageInfo::image_2d(VK_FORMAT_R32_SFLOAT, 8, 8),
                               "history");
    rg::GraphExecutor executor(context(), pipelines());
    // Frame 1 writes it (storage), frame 2 only reads it back (transfer): frame 2's graph must
    // start from frame 1's final state, and find frame 1's values.
    for (int frame = 0; frame < 2; ++frame) {
        rg::RenderGraph g;
        rg::ImageHandle h = history.import_to(g);
        if (frame == 0) {
            h = g.add_node("fill", rg::NodeKind::Compute, [&](rg::NodeContext& c) {
                     c.bind(c.compute_pipeline("tests/fill.comp"), {{0, h}});
                     c.push(FillPush{7.0f, 8, 8});
                     c.dispatch(1, 1);
                 }).write(h);
        }
        readback.add_to(g, h);
        const auto compiled = g.compile();
        // A persistent resource is never culled away and never shares memory.
        EXPECT_EQ(compiled.plan.physical[compiled.plan.physical_of[h.index]].lifetime,
                  rg::Lifetime::Persistent);
        history.frame_compiled(compiled);
        executor.run(compiled);
    }
    EXPECT_EQ(history.state().layout, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
    const img::Image values = readback.image();
    EXPECT_FLOAT_EQ(values.at(3, 2)[0], float(3 + 8 * 2) + 7.0f);
}

TEST_F(Persistent, UsageTheImageWasNotCreatedWithIsNamed) {
    rg::PersistentImage plain(context(), rg::ImageInfo::image_2d(VK_FORMAT_R32_SFLOAT, 8, 8),
                              "plain");
    rg::ImageReadback readback(context(), rg::ImageInfo::image_2d(VK_FORMAT_R32_SFLOAT, 8, 8),
                               "plain");
    rg::RenderGraph g;
    readback.add_to(g, plain.import_to(g));
    try {
        g.compile();
        FAIL();
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("'plain'"), std::string::npos) << m;
        EXPECT_NE(m.find("transfer-src"), std::string::npos) << m;
    }
}

}  // namespace
}  // namespace eng::test
