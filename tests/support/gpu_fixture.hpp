#pragma once
// GPU tests: one validated Vulkan context per test process (validation layers and synchronization
// validation always on), and a fixture that fails the test if the layers reported any error while
// it ran.
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <span>
#include <string>

#include "engine/util/error.hpp"
#include "engine/util/glm.hpp"
#include "engine/vk/context.hpp"
#include "engine/vk/pipeline.hpp"
#include "engine/vk/shaders.hpp"

namespace eng::test {

// The world position seen at pixel (x, y) of a width x height image at (standard) depth
// `depth`: the pixel centre's NDC through the camera's inverse view-projection.
inline glm::vec3 pixel_position(const glm::mat4& inv_view_proj, uint32_t x, uint32_t y,
                                uint32_t width, uint32_t height, float depth) {
    const glm::vec2 ndc((float(x) + 0.5f) / float(width) * 2.0f - 1.0f,
                        (float(y) + 0.5f) / float(height) * 2.0f - 1.0f);
    const glm::vec4 w = inv_view_proj * glm::vec4(ndc, depth, 1.0f);
    return glm::vec3(w) / w.w;
}

struct Gpu {
    std::unique_ptr<vk::Context> context;
    std::unique_ptr<vk::ShaderLibrary> shaders;
    std::unique_ptr<vk::PipelineCache> pipelines;
};

// The SPIR-V of shaders/tests/, embedded in test_support; register_test_shaders() makes it known
// to every ShaderLibrary (gpu() does; tests that build their own library call it).
std::span<const vk::EmbeddedShader> embedded_shaders();
inline void register_test_shaders() {
    vk::register_embedded_shaders(embedded_shaders());
}

// Created on first use with validation; `requirements` only matter on that first call.
Gpu& gpu(const vk::DeviceRequirements& requirements = {});

// Where tests write images: <build>/test-output/<suite>/.
std::filesystem::path output_dir();
// ../shared next to the checkout (scenes, truth images), or empty when absent.
std::filesystem::path shared_dir();
// Whether the tests run under CI: the CI environment variable set to anything but "", "0" or
// "false" (.ci/run sets it). There what a test needs must be there: a failure, not a skip.
bool in_ci();
// A file under ../shared/scenes/, or empty when it (or ../shared) is absent: tests then skip,
// except where the CI environment variable is set (CI always has ../shared): there an absent file
// also records a failure of the calling test.
std::filesystem::path shared_scene(const std::string& relative);

class GpuTest : public ::testing::Test {
protected:
    void SetUp() override;
    void TearDown() override;
    vk::Context& context() { return *gpu().context; }
    vk::ShaderLibrary& shaders() { return *gpu().shaders; }
    vk::PipelineCache& pipelines() { return *gpu().pipelines; }

private:
    uint32_t errors_before_ = 0;
};

}  // namespace eng::test
