// Device choice, feature checks, host-owned devices and the validation counter.
#include <gtest/gtest.h>

#include <algorithm>

#include <cstdlib>

#include "engine/graph/executor.hpp"
#include "engine/graph/node_context.hpp"
#include "engine/module/registry.hpp"
#include "engine/vk/check.hpp"
#include "engine/vk/resources.hpp"
#include "gpu_fixture.hpp"
#include "lpv/lpv_module.hpp"

namespace eng::test {
namespace {

std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

TEST(Context, PicksADeviceAndReportsWhatItIs) {
    vk::Context ctx(vk::ContextDesc{});
    EXPECT_FALSE(ctx.info().name.empty());
    EXPECT_FALSE(ctx.info().driver.empty());
    EXPECT_GE(ctx.info().api_version, VK_API_VERSION_1_3);
    EXPECT_TRUE(ctx.has(vk::Feature::DynamicRendering));
    EXPECT_TRUE(ctx.has(vk::Feature::Synchronization2));
    EXPECT_TRUE(ctx.has_extension(VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME));
}

TEST(Context, AnUnknownDeviceNameListsTheDevices) {
    vk::ContextDesc desc;
    desc.device = "no-such-gpu-9000";
    const std::string m = error_of([&] { vk::Context ctx(desc); });
    EXPECT_NE(m.find("'no-such-gpu-9000'"), std::string::npos) << m;
    EXPECT_NE(m.find("devices:"), std::string::npos) << m;
}

TEST(Context, TheDeviceCanBeChosenByEnvironment) {
    vk::Context probe(vk::ContextDesc{});
    const std::string name = probe.info().name;
    ::setenv("ENGINE_DEVICE", name.substr(0, 4).c_str(), 1);
    vk::Context ctx(vk::ContextDesc{});
    ::unsetenv("ENGINE_DEVICE");
    EXPECT_EQ(ctx.info().name.substr(0, 4), name.substr(0, 4));
    ::setenv("ENGINE_DEVICE", "no-such-gpu-9000", 1);
    const std::string m = error_of([] { vk::Context c(vk::ContextDesc{}); });
    ::unsetenv("ENGINE_DEVICE");
    EXPECT_NE(m.find("no-such-gpu-9000"), std::string::npos) << m;
}

TEST(Context, AnUnreadableValidationSwitchIsAnError) {
    // ENGINE_VALIDATION=maybe used to mean on; now only the usual spellings mean anything.
    const char* before = std::getenv("ENGINE_VALIDATION");
    const std::string saved = before ? before : "";
    ::setenv("ENGINE_VALIDATION", "maybe", 1);
    const std::string m = error_of([] { vk::Context c(vk::ContextDesc{}); });
    ::setenv("ENGINE_VALIDATION", "OFF", 1);
    EXPECT_FALSE(vk::Context(vk::ContextDesc{}).validation_enabled());
    if (before) {
        ::setenv("ENGINE_VALIDATION", saved.c_str(), 1);
    } else {
        ::unsetenv("ENGINE_VALIDATION");
    }
    EXPECT_NE(m.find("ENGINE_VALIDATION=maybe"), std::string::npos) << m;
    EXPECT_NE(m.find("expected 1 or 0"), std::string::npos) << m;
}

TEST(Context, AMissingRequirementIsNamed) {
    vk::ContextDesc desc;
    desc.requirements.require_extension("VK_NV_imaginary_extension");
    const std::string m = error_of([&] { vk::Context ctx(desc); });
    EXPECT_NE(m.find("VK_NV_imaginary_extension"), std::string::npos) << m;
    EXPECT_NE(m.find("no Vulkan device can run the engine"), std::string::npos) << m;
}

TEST(Context, TheValidationCounterSeesErrors) {
    // Without this, "zero validation errors" in every other test would prove nothing.
    vk::ContextDesc desc;
    desc.validation = true;
    desc.print_validation_messages = false;
    vk::Context ctx(desc);
    ASSERT_TRUE(ctx.validation_enabled());
    VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = 0;  // VUID-VkBufferCreateInfo-size-00912
    info.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    VkBuffer buffer = VK_NULL_HANDLE;
    vkCreateBuffer(ctx.device(), &info, nullptr, &buffer);
    if (buffer) vkDestroyBuffer(ctx.device(), buffer, nullptr);
    EXPECT_GE(ctx.validation().errors(), 1u);
}

TEST(Context, SynchronizationValidationCatchesAMissingBarrier) {
    vk::ContextDesc desc;
    desc.validation = true;
    desc.print_validation_messages = false;
    vk::Context ctx(desc);
    vk::Buffer a(ctx, {1024, VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                       vk::MemoryUsage::GpuOnly, "a"});
    vk::Buffer b(ctx, {1024, VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                       vk::MemoryUsage::GpuOnly, "b"});
    ctx.immediate([&](VkCommandBuffer cmd) {
        VkBufferCopy region{0, 0, 1024};
        vkCmdCopyBuffer(cmd, a.handle(), b.handle(), 1, &region);
        vkCmdCopyBuffer(cmd, b.handle(), a.handle(), 1, &region);  // read-after-write, no barrier
    });
    EXPECT_GE(ctx.validation().errors(), 1u) << "synchronization validation is not active";
}

// A host engine creates its own instance and device and lends them to the engine.
struct HostDevice {
    VkInstance instance = VK_NULL_HANDLE;
    VkPhysicalDevice physical = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    uint32_t family = 0;

    // `validated`: the host's instance has the validation layer and VK_EXT_debug_utils.
    explicit HostDevice(bool enable_engine_features, bool validated = false) {
        VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
        app.apiVersion = VK_API_VERSION_1_3;
        VkInstanceCreateInfo ii{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
        ii.pApplicationInfo = &app;
        const char* layer = "VK_LAYER_KHRONOS_validation";
        const char* debug_utils = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
        if (validated) {
            ii.enabledLayerCount = 1;
            ii.ppEnabledLayerNames = &layer;
            ii.enabledExtensionCount = 1;
            ii.ppEnabledExtensionNames = &debug_utils;
        }
        ENG_VK_CHECK(vkCreateInstance(&ii, nullptr, &instance));
        uint32_t count = 1;
        vkEnumeratePhysicalDevices(instance, &count, &physical);
        VkPhysicalDeviceVulkan13Features v13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
        v13.dynamicRendering = v13.synchronization2 = v13.maintenance4 = enable_engine_features;
        VkPhysicalDeviceFeatures2 f{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
        f.pNext = &v13;
        f.features.geometryShader = f.features.independentBlend = enable_engine_features;
        const float priority = 1.0f;
        VkDeviceQueueCreateInfo qi{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
        qi.queueFamilyIndex = family;
        qi.queueCount = 1;
        qi.pQueuePriorities = &priority;
        const char* ext = VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME;
        VkDeviceCreateInfo di{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
        di.pNext = &f;
        di.queueCreateInfoCount = 1;
        di.pQueueCreateInfos = &qi;
        di.enabledExtensionCount = enable_engine_features ? 1 : 0;
        di.ppEnabledExtensionNames = &ext;
        ENG_VK_CHECK(vkCreateDevice(physical, &di, nullptr, &device));
        vkGetDeviceQueue(device, family, 0, &queue);
    }
    ~HostDevice() {
        vkDestroyDevice(device, nullptr);
        vkDestroyInstance(instance, nullptr);
    }
    vk::ExternalDevice lend(bool with_features) const {
        vk::ExternalDevice e;
        e.instance = instance;
        e.physical_device = physical;
        e.device = device;
        e.queue = queue;
        e.queue_family = family;
        if (with_features) {
            e.enabled_features = {vk::Feature::DynamicRendering, vk::Feature::Synchronization2,
                                  vk::Feature::GeometryShader, vk::Feature::IndependentBlend,
                                  vk::Feature::Maintenance4};
            e.enabled_extensions = {VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME};
        }
        return e;
    }
};

TEST(Context, DeviceEnablesListWhatAHostMustTurnOnAndNameWhatIsMissing) {
    HostDevice host(false);
    vk::DeviceRequirements needs = vk::engine_requirements();
    needs.require(vk::Feature::FragmentStoresAndAtomics)
        .want(vk::Feature::ShaderBufferFloat32AtomicAdd);
    {
        vk::DeviceEnables enables(host.physical, needs);
        EXPECT_TRUE(enables.missing().empty());
        const auto& f = enables.features();
        for (vk::Feature want : {vk::Feature::DynamicRendering, vk::Feature::Synchronization2,
                                 vk::Feature::FragmentStoresAndAtomics}) {
            EXPECT_NE(std::find(f.begin(), f.end(), want), f.end()) << vk::feature_name(want);
        }
        const auto& e = enables.extensions();
        EXPECT_NE(std::find(e.begin(), e.end(), VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME), e.end());
        // An optional feature comes with its extension (lavapipe has float atomics).
        if (std::find(f.begin(), f.end(), vk::Feature::ShaderBufferFloat32AtomicAdd) != f.end()) {
            EXPECT_NE(std::find(e.begin(), e.end(), VK_EXT_SHADER_ATOMIC_FLOAT_EXTENSION_NAME),
                      e.end());
        }
        EXPECT_EQ(enables.extension_names().size(), e.size());
    }
    needs.require_extension("VK_LPV_no_such_extension");
    vk::DeviceEnables lacking(host.physical, needs);
    ASSERT_EQ(lacking.missing().size(), 1u);
    EXPECT_EQ(lacking.missing()[0], "extension VK_LPV_no_such_extension");
}

TEST(Context, RunsOnADeviceTheHostOwns) {
    // The host's instance has the validation layer and debug utils, so that the engine counts
    // the messages of the work it records on the lent device.
    HostDevice host(true, /*validated=*/true);
    {
        vk::ExternalDevice lent = host.lend(true);
        lent.debug_utils = true;
        vk::Context ctx(lent, {});
        EXPECT_FALSE(ctx.owns_device());
        EXPECT_TRUE(ctx.validation().sees_messages());
        register_test_shaders();
        vk::ShaderLibrary shaders(ctx);
        vk::PipelineCache pipelines(ctx, shaders);
        vk::Buffer out(
            ctx, {64 * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryUsage::Readback, "out"});
        rg::RenderGraph g;
        auto img = g.create_image("img", rg::ImageInfo::image_2d(VK_FORMAT_R32_SFLOAT, 8, 8));
        img = g.add_node("fill", rg::NodeKind::Compute, [&](rg::NodeContext& c) {
                   c.bind(c.compute_pipeline("tests/fill.comp"), {{0, img}});
                   struct {
                       float offset;
                       uint32_t w, h;
                   } push{2.0f, 8, 8};
                   c.push(push);
                   c.dispatch(1, 1);
               }).write(img);
        rg::ImportedBuffer ib;
        ib.buffer = out.handle();
        ib.info.size = out.size();
        ib.final = rg::ResourceState{VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_HOST_BIT,
                                     VK_ACCESS_2_HOST_READ_BIT};
        auto dst = g.import_buffer("out", ib);
        rg::NodeBuilder copy = g.add_node("copy", rg::NodeKind::Transfer, [&](rg::NodeContext& c) {
            VkBufferImageCopy region{};
            region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
            region.imageExtent = {8, 8, 1};
            vkCmdCopyImageToBuffer(c.cmd(), c.image(img), c.layout(img), c.buffer(dst), 1, &region);
        });
        copy.read(img, rg::Usage::TransferSrc);
        dst = copy.write(dst, rg::Usage::TransferDst);
        rg::GraphExecutor executor(ctx, pipelines);
        executor.run(g.compile());
        const float* v = static_cast<const float*>(out.mapped());
        for (int i = 0; i < 64; ++i) ASSERT_FLOAT_EQ(v[i], float(i) + 2.0f);
        executor.wait_idle();
        EXPECT_EQ(ctx.validation().errors(), 0u);
    }
    // The host's device is still alive and usable after the engine is gone.
    EXPECT_EQ(vkDeviceWaitIdle(host.device), VK_SUCCESS);
}

TEST(Context, AHostDeviceWithoutTheEngineFeaturesIsRefusedByName) {
    HostDevice host(false);
    // The engine's own needs, and what the host says its modules need (geometry shaders for the
    // GI's graphics paths).
    vk::DeviceRequirements modules;
    modules.require(vk::Feature::GeometryShader);
    const std::string m = error_of([&] { vk::Context ctx(host.lend(false), modules); });
    for (const char* what : {"dynamicRendering", "synchronization2", "geometryShader",
                             VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME}) {
        EXPECT_NE(m.find(what), std::string::npos) << m;
    }
}

TEST(Context, ValidationMessagesOfALentDeviceAreCountedWhenTheHostHasDebugUtils) {
    HostDevice host(true, /*validated=*/true);
    vk::ExternalDevice lent = host.lend(true);
    lent.debug_utils = true;
    vk::Context ctx(lent, {});
    EXPECT_TRUE(ctx.validation().sees_messages());
    ctx.validation().print = false;
    VkBufferCreateInfo bad{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    bad.size = 64;
    bad.usage = 0;  // VUID-VkBufferCreateInfo-usage-requiredbitmask
    VkBuffer buffer = VK_NULL_HANDLE;
    vkCreateBuffer(ctx.device(), &bad, nullptr, &buffer);
    if (buffer) vkDestroyBuffer(ctx.device(), buffer, nullptr);
    EXPECT_GE(ctx.validation().errors(), 1u);
}

TEST(Context, ALentDeviceWithoutDebugUtilsSaysItsLogCannotSeeValidation) {
    HostDevice host(true);
    vk::Context ctx(host.lend(true), {});
    EXPECT_FALSE(ctx.validation().sees_messages());
    const auto messages = ctx.validation().messages();
    ASSERT_FALSE(messages.empty());
    EXPECT_NE(messages.front().find("cannot see validation messages"), std::string::npos);
    EXPECT_EQ(ctx.validation().errors(), 0u);
}

TEST(Context, AModuleWhoseNeedsTheLentDeviceLacksIsRefusedWhenRegistered) {
    // The host enabled what the engine needs but not what the GI module needs, and lent the
    // device with no module requirements: the registry refuses the module by name.
    HostDevice host(true);
    vk::Context ctx(host.lend(true), {});
    mod::Registry registry(&ctx);
    const std::string m = error_of([&] { registry.add<lpv::LpvModule>(ctx); });
    EXPECT_NE(m.find("module 'lpv' needs"), std::string::npos) << m;
    for (vk::Feature f : lpv::device_requirements().features) {
        if (!ctx.has(f)) {
            EXPECT_NE(m.find(vk::feature_name(f)), std::string::npos) << m;
        }
    }
    EXPECT_EQ(registry.module("lpv"), nullptr);
}

}  // namespace
}  // namespace eng::test
