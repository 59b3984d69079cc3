// Per-node GPU timestamps, readable by the caller after each frame.
#include <gtest/gtest.h>

#include "engine/graph/executor.hpp"
#include "engine/graph/node_context.hpp"
#include "gpu_fixture.hpp"

namespace eng::test {
namespace {

struct FillPush {
    float offset;
    uint32_t width, height;
};

class Timestamps : public GpuTest {};

TEST_F(Timestamps, EveryKeptNodeHasAPositiveTimeEachFrame) {
    ASSERT_GT(context().info().timestamp_valid_bits, 0u) << "the queue has no timestamps";
    rg::GraphExecutor executor(context(), pipelines());
    for (int frame = 0; frame < 3; ++frame) {
        rg::RenderGraph g;
        auto a = g.create_image("a", rg::ImageInfo::image_2d(VK_FORMAT_R32_SFLOAT, 256, 256));
        auto b = g.create_image("b", rg::ImageInfo::image_2d(VK_FORMAT_R32_SFLOAT, 256, 256));
        for (auto [name, handle] : {std::pair{"first", &a}, std::pair{"second", &b}}) {
            rg::ImageHandle h = *handle;
            *handle = g.add_node(name, rg::NodeKind::Compute, [h](rg::NodeContext& c) {
                           c.bind(c.compute_pipeline("tests/fill.comp"), {{0, h}});
                           c.push(FillPush{1.0f, 256, 256});
                           c.dispatch_threads(256, 256);
                       }).write(h);
            g.mark_output(*handle);
        }
        (void)g.add_node("culled", rg::NodeKind::Compute, [](rg::NodeContext&) {})
            .write(g.create_image("c", rg::ImageInfo::image_2d(VK_FORMAT_R32_SFLOAT, 4, 4)));
        const auto compiled = g.compile();
        executor.submit(compiled);
        executor.wait_idle();
        const auto& t = executor.timings();
        ASSERT_EQ(t.size(), 2u) << "frame " << frame;
        EXPECT_EQ(t[0].name, "first");
        EXPECT_EQ(t[1].name, "second");
        for (const auto& timing : t) EXPECT_GT(timing.ms, 0.0) << timing.name;
        const auto by_node = executor.timings_by_node(g.node_count());
        EXPECT_EQ(by_node[g.find_node("culled")], 0.0);
        EXPECT_GT(executor.total_ms(), 0.0);
    }
    EXPECT_EQ(executor.frames_submitted(), 3u);
}

}  // namespace
}  // namespace eng::test
