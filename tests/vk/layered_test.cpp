// Layered rendering into the slices of a 3D image (the LPV graphics variant renders this way).
#include <gtest/gtest.h>

#include <cstring>

#include "engine/graph/executor.hpp"
#include "engine/graph/node_context.hpp"
#include "engine/image/image.hpp"
#include "engine/vk/resources.hpp"
#include "engine/vk/transfer.hpp"
#include "gpu_fixture.hpp"

namespace eng::test {
namespace {

constexpr uint32_t kSize = 16, kSlices = 8;

// Reads the volume into floats (RGBA per texel).
std::vector<float> read_volume(vk::Context& ctx, const vk::Image& volume) {
    const auto bytes = vk::read_image(ctx, volume, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    std::vector<float> out(bytes.size() / 2);
    for (size_t i = 0; i < out.size(); ++i) {
        uint16_t bits;
        std::memcpy(&bits, bytes.data() + i * 2, 2);
        out[i] = img::half_to_float(bits);
    }
    return out;
}

struct Fixture {
    vk::Image volume;
    rg::ImportedImage imported;
};

Fixture make_volume(vk::Context& ctx) {
    Fixture f;
    f.volume = vk::Image(ctx, {VK_IMAGE_TYPE_3D,
                               VK_FORMAT_R16G16B16A16_SFLOAT,
                               {kSize, kSize, kSlices},
                               1,
                               1,
                               VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT |
                                   VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                               true,
                               "volume"});
    f.imported.image = f.volume.handle();
    f.imported.view = f.volume.view();
    f.imported.layered_view = f.volume.layered_view();
    f.imported.info =
        rg::ImageInfo::image_3d(VK_FORMAT_R16G16B16A16_SFLOAT, kSize, kSize, kSlices, true);
    f.imported.final =
        rg::ResourceState{VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                          VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT};
    return f;
}

void draw_slices(rg::NodeContext& c, uint32_t instances, float base) {
    vk::GraphicsPipelineDesc desc;
    desc.vertex = "tests/slices.vert";
    desc.geometry = "tests/slices.geom";
    desc.fragment = "tests/slices.frag";
    c.bind(c.graphics_pipeline(desc), {});
    c.push(base);
    c.draw(3, instances);
}

class Layered : public GpuTest {};

TEST_F(Layered, AGeometryShaderRoutesEachInstanceToItsSlice) {
    Fixture f = make_volume(context());
    rg::RenderGraph g;
    auto vol = g.import_image("volume", f.imported);
    (void)
        g.add_node("slices", rg::NodeKind::Graphics, [](rg::NodeContext& c) {
             EXPECT_EQ(c.rendering()->layer_count, kSlices);
             draw_slices(c, kSlices, 0.5f);
         }).color(vol, rg::Attachment::cleared());
    rg::GraphExecutor executor(context(), pipelines());
    executor.run(g.compile());
    const auto v = read_volume(context(), f.volume);
    for (uint32_t s = 0; s < kSlices; ++s) {
        for (uint32_t y = 0; y < kSize; ++y) {
            for (uint32_t x = 0; x < kSize; ++x) {
                const float* t = &v[((size_t(s) * kSize + y) * kSize + x) * 4];
                ASSERT_FLOAT_EQ(t[0], float(s + 1) * 0.5f) << "slice " << s;
                ASSERT_FLOAT_EQ(t[1], float(x) + 0.5f);
                ASSERT_FLOAT_EQ(t[2], float(y) + 0.5f);
            }
        }
    }
}

TEST_F(Layered, RenderingOneSliceLeavesTheOthers) {
    Fixture f = make_volume(context());
    rg::RenderGraph g;
    auto vol = g.import_image("volume", f.imported);
    vol = g.add_node("clear", rg::NodeKind::Graphics, [](rg::NodeContext&) {
           }).color(vol, rg::Attachment::cleared(-1, -1, -1, -1));
    rg::Attachment slice5 = rg::Attachment::loaded();
    slice5.base_layer = 5;
    slice5.layer_count = 1;
    (void)
        g.add_node("slice5", rg::NodeKind::Graphics, [](rg::NodeContext& c) {
             EXPECT_EQ(c.rendering()->layer_count, 1u);
             draw_slices(c, 1, 2.0f);
         }).color(vol, slice5);
    rg::GraphExecutor executor(context(), pipelines());
    executor.run(g.compile());
    const auto v = read_volume(context(), f.volume);
    for (uint32_t s = 0; s < kSlices; ++s) {
        const float* t = &v[(size_t(s) * kSize * kSize) * 4];
        // Instance 0 of a one-layer view lands in that view's first layer: slice 5.
        EXPECT_FLOAT_EQ(t[0], s == 5 ? 2.0f : -1.0f) << "slice " << s;
    }
}

}  // namespace
}  // namespace eng::test
