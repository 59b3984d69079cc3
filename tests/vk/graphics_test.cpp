// A graphics node draws into an image; the result is compared against a CPU rasterization.
#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include "engine/graph/executor.hpp"
#include "engine/graph/node_context.hpp"
#include "engine/image/image.hpp"
#include "engine/vk/resources.hpp"
#include "engine/vk/transfer.hpp"
#include "gpu_fixture.hpp"
#include "image_compare.hpp"

namespace eng::test {
namespace {

struct TrianglePush {
    glm::vec4 vertices[3];
    glm::vec4 color;
};

// Pixel-centre coverage of a clip-space triangle on a w x h target (Vulkan: y down).
img::Image rasterize(const TrianglePush& t, uint32_t w, uint32_t h, glm::vec4 clear) {
    img::Image out(w, h);
    auto to_pixels = [&](glm::vec4 v) {
        return glm::vec2((v.x * 0.5f + 0.5f) * float(w), (v.y * 0.5f + 0.5f) * float(h));
    };
    const glm::vec2 a = to_pixels(t.vertices[0]), b = to_pixels(t.vertices[1]),
                    c = to_pixels(t.vertices[2]);
    auto edge = [](glm::vec2 p, glm::vec2 q, glm::vec2 r) {
        return (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x);
    };
    const float area = edge(a, b, c);
    for (uint32_t y = 0; y < h; ++y) {
        for (uint32_t x = 0; x < w; ++x) {
            const glm::vec2 p(float(x) + 0.5f, float(y) + 0.5f);
            const float e0 = edge(b, c, p) / area, e1 = edge(c, a, p) / area,
                        e2 = edge(a, b, p) / area;
            const glm::vec4 v = (e0 >= 0 && e1 >= 0 && e2 >= 0) ? t.color : clear;
            float* px = out.at(x, y);
            for (int k = 0; k < 4; ++k) px[k] = v[k];
        }
    }
    return out;
}

class Graphics : public GpuTest {};

// An RGBA8 colour target the tests read back, and its import, left ready to copy from.
vk::Image make_target(vk::Context& context, uint32_t w, uint32_t h) {
    return vk::Image(context,
                     {VK_IMAGE_TYPE_2D,
                      VK_FORMAT_R8G8B8A8_UNORM,
                      {w, h, 1},
                      1,
                      1,
                      VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                      false,
                      "target"});
}

rg::ImageHandle import_target(rg::RenderGraph& g, const vk::Image& target, uint32_t w, uint32_t h) {
    rg::ImportedImage imp;
    imp.image = target.handle();
    imp.view = target.view();
    imp.info = rg::ImageInfo::image_2d(VK_FORMAT_R8G8B8A8_UNORM, w, h);
    imp.final = rg::ResourceState{VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                                  VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT};
    return g.import_image("target", imp);
}

TEST_F(Graphics, NodeDrawsATriangleMatchingTheCpuRasterization) {
    const uint32_t w = 96, h = 64;
    const glm::vec4 clear(0.1f, 0.2f, 0.3f, 1.0f);
    TrianglePush tri{{{-0.8f, -0.7f, 0, 0}, {0.9f, -0.2f, 0, 0}, {-0.1f, 0.85f, 0, 0}},
                     {1.0f, 0.5f, 0.25f, 1.0f}};

    vk::Image target = make_target(context(), w, h);
    rg::RenderGraph g;
    auto color = import_target(g, target, w, h);
    struct D {
        rg::ImageHandle color;
    };
    g.add_graphics_node<D>(
        "triangle",
        [&](rg::NodeBuilder& b, D& d) {
            d.color = b.color(color, rg::Attachment::cleared(clear.r, clear.g, clear.b, clear.a));
        },
        [&](const D&, rg::NodeContext& c) {
            vk::GraphicsPipelineDesc desc;
            desc.vertex = "tests/triangle.vert";
            desc.fragment = "tests/triangle.frag";
            c.bind(c.graphics_pipeline(desc), {});
            c.push(tri);
            c.draw(3);
        });
    rg::GraphExecutor executor(context(), pipelines());
    executor.run(g.compile());

    const auto bytes = vk::read_image(context(), target, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
    const img::Image actual = img::decode(bytes, VK_FORMAT_R8G8B8A8_UNORM, w, h);
    const img::Image expected = rasterize(tri, w, h, clear);
    // Pixels whose centre lies on an edge may go either way; 8-bit quantization is < 1/255.
    EXPECT_TRUE(images_match(actual, expected, 2.0f / 255.0f, 0.01, "triangle"));
    // And the image is not trivially the clear colour.
    EXPECT_GT(img::mean(actual).r, clear.r + 0.1);
}

// A node that throws while its rendering is open must not leave the command buffer
// inside a render pass: the error reaches the caller and the executor stays usable, with no
// validation messages (the fixture counts them), and renders the next frame.
TEST_F(Graphics, ANodeThatThrowsInsideItsRenderingLeavesNoRenderPassOpen) {
    const uint32_t w = 32, h = 32;
    vk::Image target = make_target(context(), w, h);
    rg::GraphExecutor executor(context(), pipelines());
    for (const bool fail_inside : {true, false}) {
        rg::RenderGraph g;
        auto color = import_target(g, target, w, h);
        struct D {
            rg::ImageHandle color;
        };
        g.add_graphics_node<D>(
            "clear",
            [&](rg::NodeBuilder& b, D& d) {
                d.color = b.color(color, rg::Attachment::cleared(0.0f, 1.0f, 0.0f, 1.0f));
            },
            [fail_inside](const D&, rg::NodeContext& c) {
                if (fail_inside) fail("node '{}' gives up halfway", c.name());
            });
        if (fail_inside) {
            try {
                executor.run(g.compile());
                FAIL() << "the node's error should reach the caller";
            } catch (const Error& e) {
                EXPECT_NE(std::string(e.what()).find("gives up halfway"), std::string::npos)
                    << e.what();
            }
            continue;
        }
        executor.run(g.compile());
        const auto bytes = vk::read_image(context(), target, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
        const img::Image actual = img::decode(bytes, VK_FORMAT_R8G8B8A8_UNORM, w, h);
        EXPECT_FLOAT_EQ(img::mean(actual).g, 1.0f);
    }
}

}  // namespace
}  // namespace eng::test
