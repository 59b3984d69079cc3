// Windowed mode under a virtual X server (ctest runs this program through xvfb-run): frames are
// presented, a resize recreates the swapchain, and what was presented is not black.
#include <gtest/gtest.h>

#include "engine/graph/executor.hpp"
#include "engine/graph/node_context.hpp"
#include "engine/image/image.hpp"
#include "engine/image/image_files.hpp"
#include "engine/platform/swapchain.hpp"
#include "engine/platform/window.hpp"
#include "engine/vk/resources.hpp"
#include "gpu_fixture.hpp"

namespace eng::test {
namespace {

TEST(Window, PresentsFramesAndSurvivesAResize) {
    if (!platform::Window::display_available()) GTEST_SKIP() << "no display (run under xvfb-run)";
    platform::Window window({"window test", 320, 240, true});
    vk::ContextDesc desc;
    desc.validation = true;
    desc.instance_extensions = platform::Window::required_instance_extensions();
    desc.create_surface = [&](VkInstance instance) { return window.create_surface(instance); };
    vk::Context context(desc);
    register_test_shaders();
    vk::ShaderLibrary shaders(context);
    vk::PipelineCache pipelines(context, shaders);
    rg::GraphExecutor executor(context, pipelines);
    platform::Swapchain swapchain(context, window.framebuffer_size(), 2);

    const float clear[4] = {0.2f, 0.4f, 0.8f, 1.0f};
    vk::Buffer readback(context, {1024 * 1024 * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                  vk::MemoryUsage::Readback, "screenshot"});
    VkExtent2D shot{};
    VkFormat shot_format = VK_FORMAT_UNDEFINED;
    int presented = 0;
    bool resized = false;
    for (int frame = 0; frame < 40 && presented < 8; ++frame) {
        window.poll_events();
        if (presented == 3 && !resized) {
            window.set_size(400, 300);
            resized = true;
        }
        executor.wait_for_slot();
        auto image = swapchain.acquire(executor.frames_submitted(), window.framebuffer_size());
        if (!image) continue;
        rg::RenderGraph g;
        auto target = g.import_image("swapchain", swapchain.import_desc(*image));
        target = g.add_node("clear", rg::NodeKind::Graphics, [](rg::NodeContext&) {
                  }).color(target, rg::Attachment::cleared(clear[0], clear[1], clear[2], clear[3]));
        rg::ImportedBuffer rb;
        rb.buffer = readback.handle();
        rb.info.size = readback.size();
        rb.final = rg::ResourceState{VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_HOST_BIT,
                                     VK_ACCESS_2_HOST_READ_BIT};
        auto dst = g.import_buffer("screenshot", rb);
        const VkExtent2D extent = image->extent;
        rg::NodeBuilder copy =
            g.add_node("screenshot", rg::NodeKind::Transfer, [&](rg::NodeContext& c) {
                VkBufferImageCopy region{};
                region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
                region.imageExtent = {extent.width, extent.height, 1};
                vkCmdCopyImageToBuffer(c.cmd(), c.image(target), c.layout(target), c.buffer(dst), 1,
                                       &region);
            });
        copy.read(target, rg::Usage::TransferSrc);
        dst = copy.write(dst, rg::Usage::TransferDst);
        rg::SubmitSync sync;
        sync.wait.push_back({VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO, nullptr, image->acquired, 0,
                             VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, 0});
        sync.signal.push_back({VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO, nullptr, image->presented,
                               0, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, 0});
        executor.submit(g.compile(), sync);
        swapchain.present(*image, window.framebuffer_size());
        ++presented;
        shot = extent;
        shot_format = image->format;
    }
    executor.wait_idle();
    EXPECT_GE(presented, 8);
    EXPECT_GE(swapchain.recreations(), 1u) << "the resize did not recreate the swapchain";
    EXPECT_EQ(shot.width, 400u);
    EXPECT_EQ(shot.height, 300u);
    const auto* bytes = static_cast<const std::byte*>(readback.mapped());
    const img::Image last = img::decode({bytes, size_t(shot.width) * shot.height * 4}, shot_format,
                                        shot.width, shot.height);
    const img::Mean m = img::mean(last);
    EXPECT_NEAR(m.r, clear[0], 0.02);
    EXPECT_NEAR(m.g, clear[1], 0.02);
    EXPECT_NEAR(m.b, clear[2], 0.02);
    img::write_png(output_dir() / "presented.png", last);
    EXPECT_EQ(context.validation().errors(), 0u);
}

}  // namespace
}  // namespace eng::test
