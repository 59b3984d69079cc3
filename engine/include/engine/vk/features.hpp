#pragma once
// Device features and extensions, named, so that requirements can be collected from the engine
// and every module before the device is created and a missing one reported by name.
#include <vulkan/vulkan.h>

#include <string>
#include <vector>

namespace eng::vk {

enum class Feature : unsigned {
    // Vulkan 1.0
    GeometryShader,
    IndependentBlend,
    FragmentStoresAndAtomics,
    VertexPipelineStoresAndAtomics,
    SamplerAnisotropy,
    ShaderStorageImageWriteWithoutFormat,
    DepthClamp,
    ShaderInt64,
    ShaderClipDistance,
    // Vulkan 1.1
    ShaderDrawParameters,
    // Vulkan 1.2
    TimelineSemaphore,
    HostQueryReset,
    ScalarBlockLayout,
    ShaderOutputLayer,
    // Vulkan 1.3
    DynamicRendering,
    Synchronization2,
    Maintenance4,
    // VK_EXT_shader_atomic_float
    ShaderImageFloat32AtomicAdd,
    ShaderBufferFloat32AtomicAdd,
    Count
};

// The name used by the Vulkan spec for the feature's VkBool32 ("geometryShader").
const char* feature_name(Feature feature);
// The device extension that provides the feature, or nullptr for core features.
const char* feature_extension(Feature feature);

// Owns a pNext chain of every feature struct the engine knows; used both to query support and to
// enable features at device creation.
class FeatureChain {
public:
    FeatureChain();
    FeatureChain(const FeatureChain& other);
    FeatureChain& operator=(const FeatureChain& other);

    VkBool32& operator[](Feature feature);
    VkBool32 operator[](Feature feature) const;

    // Head of the chain; `with_atomic_float` adds VkPhysicalDeviceShaderAtomicFloatFeaturesEXT,
    // which may only be chained when its extension is present.
    VkPhysicalDeviceFeatures2* chain(bool with_atomic_float);

private:
    void link(bool with_atomic_float);

    VkPhysicalDeviceFeatures2 core_{};
    VkPhysicalDeviceVulkan11Features v11_{};
    VkPhysicalDeviceVulkan12Features v12_{};
    VkPhysicalDeviceVulkan13Features v13_{};
    VkPhysicalDeviceShaderAtomicFloatFeaturesEXT atomic_float_{};
};

// What a device must (or may) provide. The engine core has its own; each module adds its own
// (Module::requirements) and the caller merges them before creating the Context.
struct DeviceRequirements {
    std::vector<std::string> extensions;
    std::vector<std::string> optional_extensions;
    std::vector<Feature> features;
    std::vector<Feature> optional_features;

    DeviceRequirements& require(Feature f);
    DeviceRequirements& want(Feature f);
    DeviceRequirements& require_extension(std::string name);
    DeviceRequirements& want_extension(std::string name);
    DeviceRequirements& merge(const DeviceRequirements& other);
};

// The engine core's own needs: dynamic rendering and synchronization2 (the render graph),
// push descriptors (node bindings), geometry shaders and independent blend (layered rendering).
DeviceRequirements engine_requirements();

}  // namespace eng::vk
