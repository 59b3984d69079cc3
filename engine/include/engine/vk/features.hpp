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
// maintenance4 (SPIR-V 1.6), push descriptors (node bindings). What only some nodes use
// (geometry shaders, independent blend) their modules require.
DeviceRequirements engine_requirements();

// The extensions a physical device offers.
std::vector<std::string> device_extensions(VkPhysicalDevice device);

// What to enable on `physical` for `requirements`: the required features and extensions, the
// optional ones where the device has them, and the extension each enabled feature needs. The
// engine creates its own devices with it; a host that creates the device it lends does too:
//
//   eng::vk::DeviceEnables enables(physical, needs);
//   if (!enables.missing().empty()) ...            // names what the device lacks
//   VkDeviceCreateInfo info{...};
//   info.pNext = enables.chain();
//   info.enabledExtensionCount = uint32_t(enables.extension_names().size());
//   info.ppEnabledExtensionNames = enables.extension_names().data();
//   ... vkCreateDevice, then ExternalDevice::enabled_features = enables.features(),
//   enabled_extensions = enables.extensions().
class DeviceEnables {
public:
    DeviceEnables(VkPhysicalDevice physical, const DeviceRequirements& requirements,
                  const std::vector<std::string>& extra_extensions = {});
    DeviceEnables(const DeviceEnables&) = delete;  // extension_names() points into it
    DeviceEnables& operator=(const DeviceEnables&) = delete;

    // The feature structs for VkDeviceCreateInfo::pNext.
    VkPhysicalDeviceFeatures2* chain() { return enable_.chain(chain_atomic_float_); }
    const std::vector<const char*>& extension_names() const { return names_; }
    const std::vector<Feature>& features() const { return features_; }
    const std::vector<std::string>& extensions() const { return extensions_; }
    // Required features and extensions the device does not have, by name ("geometryShader",
    // "extension VK_KHR_push_descriptor"); empty when it has them all.
    const std::vector<std::string>& missing() const { return missing_; }

private:
    FeatureChain enable_;
    bool chain_atomic_float_ = false;
    std::vector<Feature> features_;
    std::vector<std::string> extensions_;
    std::vector<const char*> names_;
    std::vector<std::string> missing_;
};

}  // namespace eng::vk
