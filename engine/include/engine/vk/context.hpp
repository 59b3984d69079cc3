#pragma once
// The Vulkan context: instance (with VK_EXT_debug_utils), validation on request, device choice,
// feature checks, one graphics+compute queue, the memory allocator and object naming.
//
// Two ways to get one:
//  - Context(ContextDesc): the engine owns instance and device (sample app, tests).
//  - Context(ExternalDevice): a host engine owns them and lends them; the engine checks that what
//    the host enabled covers the requirements and destroys nothing of the host's.
#include <vulkan/vulkan.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "engine/vk/faults.hpp"
#include "engine/vk/features.hpp"

namespace eng::vk {

class Allocator;

struct ContextDesc {
    std::string app_name = "lpv-engine";
    // Validation layers (VK_LAYER_KHRONOS_validation). Also forced on by ENGINE_VALIDATION=1.
    bool validation = false;
    // With validation: synchronization validation (hazards between commands) as well.
    bool synchronization_validation = true;
    // Case-insensitive substring of the device name; empty: ENGINE_DEVICE, else the first real GPU,
    // else the CPU device (lavapipe).
    std::string device;
    // Merged with engine_requirements(); modules contribute theirs.
    DeviceRequirements requirements;
    // Windowed mode: the surface's instance extensions and a function that creates the surface.
    std::vector<std::string> instance_extensions;
    std::function<VkSurfaceKHR(VkInstance)> create_surface;
    // Print validation messages to stderr as they arrive (they are always counted).
    bool print_validation_messages = true;
};

// A device owned by a host engine. The host lists what it enabled so the engine can check it.
struct ExternalDevice {
    VkInstance instance = VK_NULL_HANDLE;
    VkPhysicalDevice physical_device = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;  // graphics + compute
    uint32_t queue_family = 0;
    std::vector<Feature> enabled_features;
    std::vector<std::string> enabled_extensions;
    // VK_EXT_debug_utils enabled on the host's instance: the Context then adds its own messenger
    // there, so that validation messages (when the host enabled the layer) are counted in
    // Context::validation() as well. Without it the engine cannot see them (see ValidationLog).
    bool debug_utils = false;
    // The host's lock of `queue` (Vulkan requires external synchronization of a queue): the
    // engine holds it around every vkQueueSubmit of its own (Context::immediate, the executor's
    // own frames), so that a host that submits from another thread can share the queue. Null:
    // the host promises not to submit while the engine does (one thread for both).
    std::mutex* queue_mutex = nullptr;
};

struct DeviceInfo {
    std::string name;
    std::string driver;  // driverName + driverInfo
    uint32_t api_version = 0;
    VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
    float timestamp_period_ns = 1.0f;
    uint32_t timestamp_valid_bits = 0;
    VkPhysicalDeviceLimits limits{};
    bool is_cpu() const { return type == VK_PHYSICAL_DEVICE_TYPE_CPU; }
};

// Counts what the debug messenger reports. Tests assert errors() == 0.
class ValidationLog {
public:
    uint32_t errors() const { return errors_.load(); }
    uint32_t warnings() const { return warnings_.load(); }
    std::vector<std::string> messages() const;
    void reset();
    void record(VkDebugUtilsMessageSeverityFlagBitsEXT severity, const char* message);
    bool print = true;
    // False on a lent device whose instance has no VK_EXT_debug_utils: messages then reach only
    // the host's own messenger, errors() stays 0 whatever happens, and messages() says so.
    bool sees_messages() const { return sees_messages_; }
    void cannot_see(const std::string& why);

private:
    bool sees_messages_ = true;
    std::atomic<uint32_t> errors_{0};
    std::atomic<uint32_t> warnings_{0};
    mutable std::mutex mutex_;
    std::vector<std::string> messages_;
};

// One candidate device and what it lacks against the requirements.
struct DeviceReport {
    VkPhysicalDevice handle = VK_NULL_HANDLE;
    DeviceInfo info;
    std::vector<std::string> missing;  // feature and extension names; empty: usable
};

class Context {
public:
    explicit Context(const ContextDesc& desc);
    Context(const ExternalDevice& external, const DeviceRequirements& requirements);
    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    VkInstance instance() const { return instance_; }
    VkPhysicalDevice physical_device() const { return physical_; }
    VkDevice device() const { return device_; }
    VkQueue queue() const { return queue_; }
    uint32_t queue_family() const { return queue_family_; }
    VkSurfaceKHR surface() const { return surface_; }
    const DeviceInfo& info() const { return info_; }
    bool owns_device() const { return owns_; }

    bool has(Feature feature) const;
    bool has_extension(std::string_view name) const;
    bool validation_enabled() const { return validation_; }
    ValidationLog& validation() { return *log_; }

    Allocator& allocator() { return *allocator_; }
    // Lost-device state and fault injection (faults.hpp).
    DeviceFaults& faults() { return faults_; }
    const DeviceFaults& faults() const { return faults_; }

    // Debug-utils names (no-ops where the instance has no VK_EXT_debug_utils).
    void set_name(VkObjectType type, uint64_t handle, std::string_view name) const;
    template <typename Handle>
    void name(Handle handle, std::string_view name) const;
    void begin_label(VkCommandBuffer cmd, std::string_view label) const;
    void end_label(VkCommandBuffer cmd) const;

    // Records `record` into a one-time command buffer, submits it and waits. On a lent device
    // this submits to the host's queue (under ExternalDevice::queue_mutex): a host that wants no
    // submission of the engine's records uploads into its own command buffer (UploadBatch).
    void immediate(const std::function<void(VkCommandBuffer)>& record);
    // Held around every submission to queue(): the host's ExternalDevice::queue_mutex, or the
    // context's own.
    std::unique_lock<std::mutex> lock_queue() const;
    // How many immediate() submissions this context has made (a host checks that its frames
    // made none).
    uint64_t immediate_submissions() const { return immediate_submissions_.load(); }
    // Waits for the device to be idle; returns at once when the device is lost.
    void wait_idle() const;

    PFN_vkCmdPushDescriptorSetKHR cmd_push_descriptor_set = nullptr;

    // Every physical device with what it lacks (for --list-devices and error messages).
    static std::vector<DeviceReport> survey(VkInstance instance,
                                            const DeviceRequirements& requirements);

private:
    void create_instance(const ContextDesc& desc);
    void pick_device(const ContextDesc& desc, const DeviceRequirements& requirements);
    void create_device(const DeviceRequirements& requirements);
    void load_functions();
    void destroy_instance();  // surface, messenger and instance (owned contexts)

    VkInstance instance_ = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
    VkSurfaceKHR surface_ = VK_NULL_HANDLE;
    VkPhysicalDevice physical_ = VK_NULL_HANDLE;
    VkDevice device_ = VK_NULL_HANDLE;
    VkQueue queue_ = VK_NULL_HANDLE;
    uint32_t queue_family_ = 0;
    VkCommandPool immediate_pool_ = VK_NULL_HANDLE;
    bool owns_ = true;
    bool validation_ = false;
    bool debug_utils_ = false;
    DeviceInfo info_;
    std::vector<Feature> enabled_features_;
    std::vector<std::string> enabled_extensions_;
    std::unique_ptr<ValidationLog> log_;
    DeviceFaults faults_;
    std::unique_ptr<Allocator> allocator_;
    std::mutex immediate_mutex_;
    mutable std::mutex own_queue_mutex_;
    std::atomic<uint64_t> immediate_submissions_{0};
    std::mutex* queue_mutex_ = &own_queue_mutex_;

    PFN_vkSetDebugUtilsObjectNameEXT set_object_name_ = nullptr;
    PFN_vkCmdBeginDebugUtilsLabelEXT cmd_begin_label_ = nullptr;
    PFN_vkCmdEndDebugUtilsLabelEXT cmd_end_label_ = nullptr;
};

template <typename Handle>
constexpr VkObjectType object_type_of();
#define ENG_OBJECT_TYPE(T, E)                    \
    template <>                                  \
    constexpr VkObjectType object_type_of<T>() { \
        return E;                                \
    }
ENG_OBJECT_TYPE(VkBuffer, VK_OBJECT_TYPE_BUFFER)
ENG_OBJECT_TYPE(VkImage, VK_OBJECT_TYPE_IMAGE)
ENG_OBJECT_TYPE(VkImageView, VK_OBJECT_TYPE_IMAGE_VIEW)
ENG_OBJECT_TYPE(VkSampler, VK_OBJECT_TYPE_SAMPLER)
ENG_OBJECT_TYPE(VkPipeline, VK_OBJECT_TYPE_PIPELINE)
ENG_OBJECT_TYPE(VkPipelineLayout, VK_OBJECT_TYPE_PIPELINE_LAYOUT)
ENG_OBJECT_TYPE(VkDescriptorSetLayout, VK_OBJECT_TYPE_DESCRIPTOR_SET_LAYOUT)
ENG_OBJECT_TYPE(VkShaderModule, VK_OBJECT_TYPE_SHADER_MODULE)
ENG_OBJECT_TYPE(VkCommandPool, VK_OBJECT_TYPE_COMMAND_POOL)
ENG_OBJECT_TYPE(VkCommandBuffer, VK_OBJECT_TYPE_COMMAND_BUFFER)
ENG_OBJECT_TYPE(VkQueryPool, VK_OBJECT_TYPE_QUERY_POOL)
ENG_OBJECT_TYPE(VkFence, VK_OBJECT_TYPE_FENCE)
ENG_OBJECT_TYPE(VkSemaphore, VK_OBJECT_TYPE_SEMAPHORE)
ENG_OBJECT_TYPE(VkDeviceMemory, VK_OBJECT_TYPE_DEVICE_MEMORY)
ENG_OBJECT_TYPE(VkSwapchainKHR, VK_OBJECT_TYPE_SWAPCHAIN_KHR)
ENG_OBJECT_TYPE(VkQueue, VK_OBJECT_TYPE_QUEUE)
#undef ENG_OBJECT_TYPE

template <typename Handle>
void Context::name(Handle handle, std::string_view name) const {
    set_name(object_type_of<Handle>(), reinterpret_cast<uint64_t>(handle), name);
}

const char* device_type_name(VkPhysicalDeviceType type);

}  // namespace eng::vk
