// Faults during a frame, injected (Vulkan cannot cause them on demand): each one must end in a
// VulkanError that says what happened, tear down without throwing or waiting on a device that is
// gone, and leave the validation layers silent. Each test makes a Context of its own, so that a
// "lost" device does not outlive it.
#include <gtest/gtest.h>

#include <string>

#include "engine/image/image.hpp"
#include "engine/scene/builtin.hpp"
#include "engine/vk/check.hpp"
#include "engine/vk/context.hpp"
#include "gpu_fixture.hpp"
#include "samples/renderer.hpp"

namespace eng::test {
namespace {

#define EXPECT_CONTAINS(text, fragment)                            \
    EXPECT_NE(std::string(text).find(fragment), std::string::npos) \
        << "expected \"" << (fragment) << "\" in: " << (text)

std::unique_ptr<vk::Context> validated_context() {
    vk::ContextDesc desc;
    desc.validation = true;
    desc.requirements = samples::Renderer::requirements();
    return std::make_unique<vk::Context>(desc);
}

struct Frame {
    scene::Scene scene = scene::cornell_box();
    void render(samples::Renderer& r, const std::vector<std::string>& capture = {}) const {
        r.settings.width = 96;
        r.settings.height = 72;
        r.render(scene.cameras[0], scene.lights[0], capture);
    }
};

// The VulkanError `f` throws, with its result.
template <typename F>
std::pair<VkResult, std::string> vulkan_error(F&& f) {
    try {
        f();
    } catch (const vk::VulkanError& e) {
        return {e.result(), e.what()};
    } catch (const std::exception& e) {
        ADD_FAILURE() << "expected a VulkanError, got: " << e.what();
        return {VK_SUCCESS, e.what()};
    }
    ADD_FAILURE() << "expected a VulkanError, nothing was thrown";
    return {VK_SUCCESS, ""};
}

TEST(DeviceFaults, ALostDeviceDuringAFrameIsAClearErrorAndEveryLaterFrameToo) {
    auto context = validated_context();
    const Frame frame;
    {
        samples::Renderer r(*context, frame.scene);
        frame.render(r);  // frame 1 runs
        context->faults().inject(vk::Fault::DeviceLost);
        const auto [result, message] = vulkan_error([&] { frame.render(r); });
        EXPECT_EQ(result, VK_ERROR_DEVICE_LOST);
        EXPECT_CONTAINS(message, "the GPU device was lost (vkQueueSubmit2 of frame 2");
        EXPECT_CONTAINS(message, "recreates its device");
        EXPECT_TRUE(context->faults().lost());
        // Later frames fail at once, without a call to the device: the error is the earlier
        // frame's, not a new submission's (no timed assertion: speed is the benchmark's).
        const auto [again, later] = vulkan_error([&] { frame.render(r); });
        EXPECT_EQ(again, VK_ERROR_DEVICE_LOST);
        EXPECT_CONTAINS(later, "an earlier frame");
        EXPECT_EQ(later.find("vkQueueSubmit2 of frame 3"), std::string::npos) << later;
        EXPECT_THROW(context->immediate([](VkCommandBuffer) {}), vk::VulkanError);
    }  // the renderer, executor and scene tear down without throwing or waiting
    EXPECT_EQ(context->validation().errors(), 0u);
}

TEST(DeviceFaults, OutOfDeviceMemoryFailsTheFrameAndTheNextFrameWorks) {
    auto context = validated_context();
    const Frame frame;
    img::Image after;
    {
        // A renderer's first frame allocates its frame resources: in a fresh Context that needs
        // a new memory block, whose allocation fails.
        samples::Renderer r(*context, frame.scene);
        context->faults().inject(vk::Fault::OutOfDeviceMemory);
        const auto [result, message] = vulkan_error([&] { frame.render(r, {"final"}); });
        EXPECT_EQ(result, VK_ERROR_OUT_OF_DEVICE_MEMORY);
        EXPECT_CONTAINS(message, "out of device memory: a ");
        EXPECT_CONTAINS(message, "MiB block");
        EXPECT_CONTAINS(message, "Lower the resolution or the GI settings");
        EXPECT_FALSE(context->faults().lost());
        // Nothing was lost: the next frame works.
        frame.render(r, {"final"});
        after = r.layer("final");
    }
    // ... and shows what an untroubled renderer shows.
    samples::Renderer fresh(*context, frame.scene);
    frame.render(fresh, {"final"});
    const img::Image expected = fresh.layer("final");
    ASSERT_EQ(after.pixels.size(), expected.pixels.size());
    double worst = 0.0;
    for (size_t i = 0; i < after.pixels.size(); ++i) {
        const double d = std::abs(double(after.pixels[i]) - double(expected.pixels[i]));
        worst = std::isfinite(d) ? std::max(worst, d) : INFINITY;
    }
    EXPECT_LT(worst, 1e-5) << "the frame after the fault differs from an untroubled one";
    EXPECT_GT(img::mean(expected).r, 0.0);
    EXPECT_EQ(context->validation().errors(), 0u);
}

TEST(DeviceFaults, TheEnvironmentVariableIsParsedAndABadValueNamed) {
    vk::DeviceFaults faults;
    ::setenv("ENGINE_INJECT_FAULT", "device-lost:2", 1);
    faults.inject_from_environment();
    EXPECT_EQ(faults.take(vk::Fault::DeviceLost), VK_SUCCESS);
    EXPECT_EQ(faults.take(vk::Fault::DeviceLost), VK_SUCCESS);
    EXPECT_EQ(faults.take(vk::Fault::DeviceLost), VK_ERROR_DEVICE_LOST);
    EXPECT_EQ(faults.take(vk::Fault::DeviceLost), VK_SUCCESS);  // once
    EXPECT_EQ(faults.take(vk::Fault::OutOfDeviceMemory), VK_SUCCESS);
    ::setenv("ENGINE_INJECT_FAULT", "gpu-on-fire", 1);
    try {
        faults.inject_from_environment();
        ADD_FAILURE() << "a bad ENGINE_INJECT_FAULT was accepted";
    } catch (const Error& e) {
        EXPECT_CONTAINS(e.what(), "ENGINE_INJECT_FAULT='gpu-on-fire'");
    }
    ::unsetenv("ENGINE_INJECT_FAULT");
}

}  // namespace
}  // namespace eng::test
