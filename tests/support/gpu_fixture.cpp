#include "gpu_fixture.hpp"

#include <cstdlib>

#include "lpv/lpv_module.hpp"

namespace eng::test {

Gpu& gpu(const vk::DeviceRequirements& requirements) {
    static Gpu instance = [&] {
        Gpu g;
        register_test_shaders();
        vk::ContextDesc desc;
        desc.app_name = "tests";
        desc.validation = true;
        desc.synchronization_validation = true;
        // Every module's needs, so that any test in this process can run any node.
        desc.requirements = lpv::device_requirements();
        desc.requirements.merge(requirements);
        g.context = std::make_unique<vk::Context>(desc);
        g.shaders = std::make_unique<vk::ShaderLibrary>(*g.context);
        g.pipelines = std::make_unique<vk::PipelineCache>(*g.context, *g.shaders);
        return g;
    }();
    return instance;
}

std::filesystem::path output_dir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::filesystem::path dir = TEST_OUTPUT_DIR;
    if (info) dir /= info->test_suite_name();
    std::filesystem::create_directories(dir);
    return dir;
}

std::filesystem::path shared_dir() {
    const std::filesystem::path dir = SHARED_DIR;
    std::error_code ec;
    return std::filesystem::is_directory(dir, ec) ? std::filesystem::canonical(dir)
                                                  : std::filesystem::path{};
}

bool in_ci() {
    const char* ci = std::getenv("CI");
    return ci && *ci && std::string(ci) != "false" && std::string(ci) != "0";
}

std::filesystem::path shared_scene(const std::string& relative) {
    const std::filesystem::path dir = shared_dir();
    const std::filesystem::path path = dir.empty() ? dir : dir / "scenes" / relative;
    if (!path.empty() && std::filesystem::exists(path)) return path;
    // CI always has ../shared: there a missing file is a failure, not a reason to skip.
    if (in_ci()) {
        ADD_FAILURE() << "../shared/scenes/" << relative << " is missing (looked in " << SHARED_DIR
                      << "), and the CI environment variable is set: CI must have ../shared";
    }
    return {};
}

void GpuTest::SetUp() {
    errors_before_ = gpu().context->validation().errors();
}

void GpuTest::TearDown() {
    vk::Context& ctx = *gpu().context;
    ctx.wait_idle();
    const uint32_t errors = ctx.validation().errors() - errors_before_;
    std::string messages;
    for (const auto& m : ctx.validation().messages()) messages += "\n  " + m;
    EXPECT_EQ(errors, 0u) << "validation errors during the test:" << messages;
}

}  // namespace eng::test
