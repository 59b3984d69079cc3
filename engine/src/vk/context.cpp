#include "engine/vk/context.hpp"

#include <dlfcn.h>
#include <link.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "engine/vk/allocator.hpp"
#include "engine/vk/check.hpp"

namespace eng::vk {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

std::string lower(std::string_view s) {
    std::string out(s);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

#if defined(__SANITIZE_ADDRESS__)
#define ENGINE_ADDRESS_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ENGINE_ADDRESS_SANITIZER 1
#endif
#endif

// Under AddressSanitizer only: keeps the Vulkan driver and layer libraries that are loaded now
// loaded for the life of the process (RTLD_NODELETE). The Vulkan loader unloads them at
// vkDestroyInstance, before the leak check at exit; their allocations would then be reported
// with "<unknown module>" frames, which no suppression can match. Pinned, they keep their names,
// and tests/sanitize/lsan.supp suppresses exactly those libraries. (Preloading them instead
// would let the layer's exported vkGetInstanceProcAddr interpose the loader's in every process.)
void pin_vulkan_libraries_for_leak_checks() {
#ifdef ENGINE_ADDRESS_SANITIZER
    std::vector<std::string> names;
    dl_iterate_phdr(
        [](dl_phdr_info* info, size_t, void* out) {
            const std::string_view path = info->dlpi_name ? info->dlpi_name : "";
            const std::string_view file = path.substr(path.rfind('/') + 1);
            if (file.starts_with("libVkLayer_") || file.starts_with("libvulkan_")) {
                static_cast<std::vector<std::string>*>(out)->emplace_back(path);
            }
            return 0;
        },
        &names);
    // After the iteration: dlopen must not run under dl_iterate_phdr's lock.
    for (const auto& name : names) dlopen(name.c_str(), RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
#endif
}

// An on/off environment variable: unset or empty is off; anything but the usual spellings is an
// error (ENGINE_VALIDATION=maybe must not quietly mean on).
bool env_flag(const char* name) {
    const char* v = std::getenv(name);
    if (!v || !*v) return false;
    const std::string s = lower(v);
    if (s == "1" || s == "on" || s == "true" || s == "yes") return true;
    if (s == "0" || s == "off" || s == "false" || s == "no") return false;
    fail("{}={}: expected 1 or 0 (on/off, true/false, yes/no)", name, v);
}

VKAPI_ATTR VkBool32 VKAPI_CALL debug_callback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                              VkDebugUtilsMessageTypeFlagsEXT /*types*/,
                                              const VkDebugUtilsMessengerCallbackDataEXT* data,
                                              void* user) {
    static_cast<ValidationLog*>(user)->record(severity, data->pMessage);
    return VK_FALSE;
}

VkDebugUtilsMessengerCreateInfoEXT messenger_info(ValidationLog* log) {
    VkDebugUtilsMessengerCreateInfoEXT info{
        VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    info.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                           VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                       VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                       VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    info.pfnUserCallback = debug_callback;
    info.pUserData = log;
    return info;
}

bool contains(const std::vector<std::string>& list, std::string_view name) {
    return std::find(list.begin(), list.end(), name) != list.end();
}

DeviceInfo read_info(VkPhysicalDevice device) {
    VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
    VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    props.pNext = &driver;
    vkGetPhysicalDeviceProperties2(device, &props);
    DeviceInfo info;
    info.name = props.properties.deviceName;
    info.driver = fmt::format("{} {}", driver.driverName, driver.driverInfo);
    info.api_version = props.properties.apiVersion;
    info.type = props.properties.deviceType;
    info.timestamp_period_ns = props.properties.limits.timestampPeriod;
    info.limits = props.properties.limits;
    return info;
}

// The queue family used for everything: graphics + compute (+ present in windowed mode).
int find_queue_family(VkPhysicalDevice device, VkSurfaceKHR surface, uint32_t* timestamp_bits) {
    uint32_t count = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(device, &count, nullptr);
    std::vector<VkQueueFamilyProperties> families(count);
    vkGetPhysicalDeviceQueueFamilyProperties(device, &count, families.data());
    for (uint32_t i = 0; i < count; ++i) {
        const VkQueueFlags need = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
        if ((families[i].queueFlags & need) != need) continue;
        if (surface != VK_NULL_HANDLE) {
            VkBool32 present = VK_FALSE;
            vkGetPhysicalDeviceSurfaceSupportKHR(device, i, surface, &present);
            if (!present) continue;
        }
        if (timestamp_bits) *timestamp_bits = families[i].timestampValidBits;
        return static_cast<int>(i);
    }
    return -1;
}

int type_rank(VkPhysicalDeviceType type) {
    switch (type) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
            return 0;
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
            return 1;
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
            return 2;
        case VK_PHYSICAL_DEVICE_TYPE_CPU:
            return 3;
        default:
            return 4;
    }
}

std::string join(const std::vector<std::string>& items, const char* separator = ", ") {
    std::string out;
    for (const auto& item : items) {
        if (!out.empty()) out += separator;
        out += item;
    }
    return out;
}

std::vector<DeviceReport> survey_with_surface(VkInstance instance,
                                              const DeviceRequirements& requirements,
                                              VkSurfaceKHR surface) {
    uint32_t count = 0;
    ENG_VK_CHECK(vkEnumeratePhysicalDevices(instance, &count, nullptr));
    std::vector<VkPhysicalDevice> devices(count);
    ENG_VK_CHECK(vkEnumeratePhysicalDevices(instance, &count, devices.data()));

    std::vector<DeviceReport> reports;
    for (VkPhysicalDevice device : devices) {
        DeviceReport report;
        report.handle = device;
        report.info = read_info(device);
        if (report.info.api_version < VK_API_VERSION_1_3) {
            report.missing.push_back(fmt::format("Vulkan 1.3 (device has {}.{})",
                                                 VK_API_VERSION_MAJOR(report.info.api_version),
                                                 VK_API_VERSION_MINOR(report.info.api_version)));
            reports.push_back(std::move(report));
            continue;
        }
        const auto extensions = device_extensions(device);
        for (const auto& e : requirements.extensions) {
            if (!contains(extensions, e)) report.missing.push_back("extension " + e);
        }
        if (surface != VK_NULL_HANDLE && !contains(extensions, VK_KHR_SWAPCHAIN_EXTENSION_NAME)) {
            report.missing.push_back("extension " VK_KHR_SWAPCHAIN_EXTENSION_NAME);
        }
        FeatureChain supported;
        const bool atomic_float = contains(extensions, VK_EXT_SHADER_ATOMIC_FLOAT_EXTENSION_NAME);
        vkGetPhysicalDeviceFeatures2(device, supported.chain(atomic_float));
        for (Feature f : requirements.features) {
            const char* ext = feature_extension(f);
            if (ext && !contains(extensions, ext)) {
                report.missing.push_back(
                    fmt::format("feature {} (extension {})", feature_name(f), ext));
            } else if (!supported[f]) {
                report.missing.push_back(fmt::format("feature {}", feature_name(f)));
            }
        }
        uint32_t timestamp_bits = 0;
        if (find_queue_family(device, surface, &timestamp_bits) < 0) {
            report.missing.push_back(surface != VK_NULL_HANDLE
                                         ? "a graphics+compute queue that can present"
                                         : "a graphics+compute queue");
        }
        report.info.timestamp_valid_bits = timestamp_bits;
        reports.push_back(std::move(report));
    }
    return reports;
}

}  // namespace

const char* device_type_name(VkPhysicalDeviceType type) {
    switch (type) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
            return "discrete GPU";
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
            return "integrated GPU";
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
            return "virtual GPU";
        case VK_PHYSICAL_DEVICE_TYPE_CPU:
            return "CPU";
        default:
            return "other";
    }
}

// ---------------------------------------------------------------------------------------------

std::vector<std::string> ValidationLog::messages() const {
    std::lock_guard lock(mutex_);
    return messages_;
}

void ValidationLog::reset() {
    std::lock_guard lock(mutex_);
    errors_ = 0;
    warnings_ = 0;
    messages_.clear();
}

void ValidationLog::record(VkDebugUtilsMessageSeverityFlagBitsEXT severity, const char* message) {
    const bool error = severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    (error ? errors_ : warnings_)++;
    std::lock_guard lock(mutex_);
    if (messages_.size() < 256) messages_.emplace_back(message);
    if (print) std::fprintf(stderr, "[vulkan %s] %s\n", error ? "error" : "warning", message);
}

void ValidationLog::cannot_see(const std::string& why) {
    sees_messages_ = false;
    std::lock_guard lock(mutex_);
    messages_.push_back("note: " + why);
    if (print) std::fprintf(stderr, "[vulkan note] %s\n", why.c_str());
}

// ---------------------------------------------------------------------------------------------

Context::Context(const ContextDesc& desc) : log_(std::make_unique<ValidationLog>()) {
    faults_.inject_from_environment();
    log_->print = desc.print_validation_messages;
    DeviceRequirements requirements = engine_requirements();
    requirements.merge(desc.requirements);
    try {
        create_instance(desc);
        if (desc.create_surface) surface_ = desc.create_surface(instance_);
        pick_device(desc, requirements);
        create_device(requirements);
    } catch (...) {
        destroy_instance();
        throw;
    }
}

Context::Context(const ExternalDevice& external, const DeviceRequirements& module_requirements)
    : log_(std::make_unique<ValidationLog>()) {
    faults_.inject_from_environment();
    owns_ = false;
    if (!external.instance || !external.physical_device || !external.device || !external.queue) {
        fail("ExternalDevice: instance, physical_device, device and queue must all be set");
    }
    instance_ = external.instance;
    physical_ = external.physical_device;
    device_ = external.device;
    queue_ = external.queue;
    queue_family_ = external.queue_family;
    debug_utils_ = external.debug_utils;
    if (external.queue_mutex) queue_mutex_ = external.queue_mutex;
    enabled_features_ = external.enabled_features;
    enabled_extensions_ = external.enabled_extensions;
    info_ = read_info(physical_);

    DeviceRequirements requirements = engine_requirements();
    requirements.merge(module_requirements);
    std::vector<std::string> missing;
    if (info_.api_version < VK_API_VERSION_1_3) missing.emplace_back("Vulkan 1.3");
    for (const auto& e : requirements.extensions) {
        if (!contains(enabled_extensions_, e)) missing.push_back("extension " + e);
    }
    for (Feature f : requirements.features) {
        if (std::find(enabled_features_.begin(), enabled_features_.end(), f) ==
            enabled_features_.end()) {
            missing.push_back(fmt::format("feature {}", feature_name(f)));
        }
    }
    if (!missing.empty()) {
        fail(
            "the host's device '{}' was not created with what the engine needs: {}. Enable "
            "these at vkCreateDevice (see eng::vk::engine_requirements() and each module's "
            "requirements()).",
            info_.name, join(missing));
    }
    uint32_t count = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(physical_, &count, nullptr);
    std::vector<VkQueueFamilyProperties> families(count);
    vkGetPhysicalDeviceQueueFamilyProperties(physical_, &count, families.data());
    if (queue_family_ >= count)
        fail("ExternalDevice: queue_family {} does not exist", queue_family_);
    info_.timestamp_valid_bits = families[queue_family_].timestampValidBits;
    load_functions();
    pin_vulkan_libraries_for_leak_checks();  // the host's driver and layers, likewise
    if (debug_utils_) {
        // Our own messenger on the host's instance: the host's messengers keep theirs.
        VkDebugUtilsMessengerCreateInfoEXT messenger = messenger_info(log_.get());
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
        if (!create) fail("ExternalDevice::debug_utils is set but the host's instance lacks it");
        ENG_VK_CHECK(create(instance_, &messenger, nullptr, &messenger_));
    } else {
        log_->cannot_see(
            "the device is lent by a host whose instance was not described with "
            "VK_EXT_debug_utils (ExternalDevice::debug_utils): the engine cannot see validation "
            "messages, which reach only the host's own messenger");
    }
}

Context::~Context() {
    // A lent device is the host's to wait for: no implicit vkDeviceWaitIdle on it (the engine's
    // own submissions through immediate() have finished when immediate() returned).
    if (owns_) wait_idle();
    if (immediate_pool_) vkDestroyCommandPool(device_, immediate_pool_, nullptr);
    allocator_.reset();
    if (!owns_) {
        if (messenger_) {
            auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
                vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
            destroy(instance_, messenger_, nullptr);
        }
        return;
    }
    if (device_) vkDestroyDevice(device_, nullptr);
    destroy_instance();
}

void Context::destroy_instance() {
    if (surface_) vkDestroySurfaceKHR(instance_, surface_, nullptr);
    if (messenger_) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
        destroy(instance_, messenger_, nullptr);
    }
    if (instance_) vkDestroyInstance(instance_, nullptr);
    surface_ = VK_NULL_HANDLE;
    messenger_ = VK_NULL_HANDLE;
    instance_ = VK_NULL_HANDLE;
}

void Context::create_instance(const ContextDesc& desc) {
    validation_ = desc.validation || env_flag("ENGINE_VALIDATION");

    uint32_t count = 0;
    vkEnumerateInstanceLayerProperties(&count, nullptr);
    std::vector<VkLayerProperties> layers(count);
    vkEnumerateInstanceLayerProperties(&count, layers.data());
    const bool have_layer = std::any_of(layers.begin(), layers.end(), [](const auto& l) {
        return std::strcmp(l.layerName, kValidationLayer) == 0;
    });
    if (validation_ && !have_layer) {
        fail(
            "validation was requested but {} is not installed; install the Debian package "
            "vulkan-validationlayers (bash .ci/setup does) or run without validation",
            kValidationLayer);
    }

    vkEnumerateInstanceExtensionProperties(nullptr, &count, nullptr);
    std::vector<VkExtensionProperties> props(count);
    vkEnumerateInstanceExtensionProperties(nullptr, &count, props.data());
    std::vector<std::string> available;
    for (const auto& p : props) available.emplace_back(p.extensionName);

    std::vector<const char*> extensions;
    debug_utils_ = contains(available, VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    if (debug_utils_) extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    std::vector<std::string> missing;
    for (const auto& e : desc.instance_extensions) {
        if (!contains(available, e)) missing.push_back(e);
        extensions.push_back(e.c_str());
    }
    if (!missing.empty()) {
        fail(
            "the Vulkan instance lacks extensions {} (needed for windowed mode); run headless "
            "or install a Vulkan driver with window-system support",
            join(missing));
    }

    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = desc.app_name.c_str();
    app.pEngineName = "lpv-engine";
    app.apiVersion = VK_API_VERSION_1_3;

    VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    info.pApplicationInfo = &app;
    info.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
    info.ppEnabledExtensionNames = extensions.data();

    VkDebugUtilsMessengerCreateInfoEXT messenger = messenger_info(log_.get());
    const VkValidationFeatureEnableEXT sync =
        VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT;
    VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = &sync;
    if (validation_) {
        info.enabledLayerCount = 1;
        info.ppEnabledLayerNames = &kValidationLayer;
        if (desc.synchronization_validation) features.pNext = &messenger;
        info.pNext = desc.synchronization_validation ? static_cast<void*>(&features)
                                                     : static_cast<void*>(&messenger);
    }
    ENG_VK_CHECK(vkCreateInstance(&info, nullptr, &instance_));
    pin_vulkan_libraries_for_leak_checks();

    if (debug_utils_) {
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
        ENG_VK_CHECK(create(instance_, &messenger, nullptr, &messenger_));
    }
}

std::vector<DeviceReport> Context::survey(VkInstance instance,
                                          const DeviceRequirements& requirements) {
    DeviceRequirements all = engine_requirements();
    all.merge(requirements);
    return survey_with_surface(instance, all, VK_NULL_HANDLE);
}

void Context::pick_device(const ContextDesc& desc, const DeviceRequirements& requirements) {
    auto reports = survey_with_surface(instance_, requirements, surface_);
    if (reports.empty()) {
        fail(
            "no Vulkan device found; install Mesa's lavapipe (Debian package "
            "mesa-vulkan-drivers, bash .ci/setup) or a GPU driver");
    }
    auto describe = [&] {
        std::string s;
        for (const auto& r : reports) {
            s += fmt::format("\n  - '{}' ({}): {}", r.info.name, device_type_name(r.info.type),
                             r.missing.empty() ? "usable" : "lacks " + join(r.missing));
        }
        return s;
    };

    std::string wanted = desc.device;
    const char* env = std::getenv("ENGINE_DEVICE");
    if (wanted.empty() && env) wanted = env;

    const DeviceReport* chosen = nullptr;
    if (!wanted.empty()) {
        for (const auto& r : reports) {
            if (lower(r.info.name).find(lower(wanted)) != std::string::npos) {
                chosen = &r;
                break;
            }
        }
        if (!chosen) fail("no Vulkan device matches '{}'; devices:{}", wanted, describe());
        if (!chosen->missing.empty()) {
            fail("device '{}' cannot run the engine: it lacks {}", chosen->info.name,
                 join(chosen->missing));
        }
    } else {
        for (const auto& r : reports) {
            if (!r.missing.empty()) continue;
            if (!chosen || type_rank(r.info.type) < type_rank(chosen->info.type)) chosen = &r;
        }
        if (!chosen) fail("no Vulkan device can run the engine:{}", describe());
    }
    physical_ = chosen->handle;
    info_ = chosen->info;
    queue_family_ = static_cast<uint32_t>(find_queue_family(physical_, surface_, nullptr));
}

void Context::create_device(const DeviceRequirements& requirements) {
    std::vector<std::string> extra;
    if (surface_) extra.emplace_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);
    DeviceEnables enables(physical_, requirements, extra);
    enabled_features_ = enables.features();
    enabled_extensions_ = enables.extensions();

    const float priority = 1.0f;
    VkDeviceQueueCreateInfo queue{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    queue.queueFamilyIndex = queue_family_;
    queue.queueCount = 1;
    queue.pQueuePriorities = &priority;

    VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    info.pNext = enables.chain();
    info.queueCreateInfoCount = 1;
    info.pQueueCreateInfos = &queue;
    info.enabledExtensionCount = static_cast<uint32_t>(enables.extension_names().size());
    info.ppEnabledExtensionNames = enables.extension_names().data();
    ENG_VK_CHECK_NAMED(vkCreateDevice(physical_, &info, nullptr, &device_), info_.name);
    pin_vulkan_libraries_for_leak_checks();
    vkGetDeviceQueue(device_, queue_family_, 0, &queue_);
    load_functions();
}

void Context::load_functions() {
    if (debug_utils_) {
        set_object_name_ = reinterpret_cast<PFN_vkSetDebugUtilsObjectNameEXT>(
            vkGetInstanceProcAddr(instance_, "vkSetDebugUtilsObjectNameEXT"));
        cmd_begin_label_ = reinterpret_cast<PFN_vkCmdBeginDebugUtilsLabelEXT>(
            vkGetInstanceProcAddr(instance_, "vkCmdBeginDebugUtilsLabelEXT"));
        cmd_end_label_ = reinterpret_cast<PFN_vkCmdEndDebugUtilsLabelEXT>(
            vkGetInstanceProcAddr(instance_, "vkCmdEndDebugUtilsLabelEXT"));
    }
    cmd_push_descriptor_set = reinterpret_cast<PFN_vkCmdPushDescriptorSetKHR>(
        vkGetDeviceProcAddr(device_, "vkCmdPushDescriptorSetKHR"));
    if (!cmd_push_descriptor_set) {
        fail(
            "vkCmdPushDescriptorSetKHR is missing: the device must "
            "enable " VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME);
    }
    allocator_ =
        std::make_unique<Allocator>(physical_, device_, Allocator::kDefaultBlockSize, &faults_);

    VkCommandPoolCreateInfo pool{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pool.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pool.queueFamilyIndex = queue_family_;
    ENG_VK_CHECK(vkCreateCommandPool(device_, &pool, nullptr, &immediate_pool_));
    name(immediate_pool_, "immediate command pool");
}

bool Context::has(Feature feature) const {
    return std::find(enabled_features_.begin(), enabled_features_.end(), feature) !=
           enabled_features_.end();
}

bool Context::has_extension(std::string_view name) const {
    return contains(enabled_extensions_, name);
}

void Context::set_name(VkObjectType type, uint64_t handle, std::string_view name) const {
    if (!set_object_name_ || handle == 0) return;
    const std::string text(name);
    VkDebugUtilsObjectNameInfoEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_OBJECT_NAME_INFO_EXT};
    info.objectType = type;
    info.objectHandle = handle;
    info.pObjectName = text.c_str();
    set_object_name_(device_, &info);
}

void Context::begin_label(VkCommandBuffer cmd, std::string_view label) const {
    if (!cmd_begin_label_) return;
    const std::string text(label);
    VkDebugUtilsLabelEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_LABEL_EXT};
    info.pLabelName = text.c_str();
    cmd_begin_label_(cmd, &info);
}

void Context::end_label(VkCommandBuffer cmd) const {
    if (cmd_end_label_) cmd_end_label_(cmd);
}

void Context::immediate(const std::function<void(VkCommandBuffer)>& record) {
    if (faults_.lost()) throw_device_lost("an earlier submission");
    std::lock_guard lock(immediate_mutex_);
    VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    alloc.commandPool = immediate_pool_;
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = 1;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    ENG_VK_CHECK(vkAllocateCommandBuffers(device_, &alloc, &cmd));
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    ENG_VK_CHECK(vkBeginCommandBuffer(cmd, &begin));
    record(cmd);
    ENG_VK_CHECK(vkEndCommandBuffer(cmd));

    VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkFence fence = VK_NULL_HANDLE;
    ENG_VK_CHECK(vkCreateFence(device_, &fence_info, nullptr, &fence));
    VkCommandBufferSubmitInfo cmd_info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
    cmd_info.commandBuffer = cmd;
    VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
    submit.commandBufferInfoCount = 1;
    submit.pCommandBufferInfos = &cmd_info;
    VkResult result = VK_SUCCESS;
    {
        const auto queue_lock = lock_queue();
        result = vkQueueSubmit2(queue_, 1, &submit, fence);
        ++immediate_submissions_;
    }
    if (result == VK_SUCCESS) result = vkWaitForFences(device_, 1, &fence, VK_TRUE, UINT64_MAX);
    vkDestroyFence(device_, fence, nullptr);
    vkFreeCommandBuffers(device_, immediate_pool_, 1, &cmd);
    if (result == VK_ERROR_DEVICE_LOST) {
        faults_.mark_lost();
        throw_device_lost("an upload or readback");
    }
    ENG_VK_CHECK(result);
}

std::unique_lock<std::mutex> Context::lock_queue() const {
    return std::unique_lock<std::mutex>(*queue_mutex_);
}

void Context::wait_idle() const {
    // A lost device has nothing left to wait for (and a hung one would not return).
    if (device_ && !faults_.lost()) vkDeviceWaitIdle(device_);
}

}  // namespace eng::vk
