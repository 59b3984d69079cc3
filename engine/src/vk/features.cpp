#include "engine/vk/features.hpp"

#include <algorithm>
#include <cstddef>
#include <string_view>

namespace eng::vk {
namespace {

struct FeatureEntry {
    const char* name;
    const char* extension;
};

constexpr FeatureEntry kFeatures[] = {
    {"geometryShader", nullptr},
    {"independentBlend", nullptr},
    {"fragmentStoresAndAtomics", nullptr},
    {"vertexPipelineStoresAndAtomics", nullptr},
    {"samplerAnisotropy", nullptr},
    {"shaderStorageImageWriteWithoutFormat", nullptr},
    {"depthClamp", nullptr},
    {"shaderInt64", nullptr},
    {"shaderClipDistance", nullptr},
    {"shaderDrawParameters", nullptr},
    {"timelineSemaphore", nullptr},
    {"hostQueryReset", nullptr},
    {"scalarBlockLayout", nullptr},
    {"shaderOutputLayer", nullptr},
    {"dynamicRendering", nullptr},
    {"synchronization2", nullptr},
    {"maintenance4", nullptr},
    {"shaderImageFloat32AtomicAdd", VK_EXT_SHADER_ATOMIC_FLOAT_EXTENSION_NAME},
    {"shaderBufferFloat32AtomicAdd", VK_EXT_SHADER_ATOMIC_FLOAT_EXTENSION_NAME},
};
static_assert(std::size(kFeatures) == static_cast<size_t>(Feature::Count));

template <typename T>
void add_unique(std::vector<T>& list, const T& value) {
    if (std::find(list.begin(), list.end(), value) == list.end()) list.push_back(value);
}

}  // namespace

const char* feature_name(Feature feature) {
    return kFeatures[static_cast<size_t>(feature)].name;
}

const char* feature_extension(Feature feature) {
    return kFeatures[static_cast<size_t>(feature)].extension;
}

FeatureChain::FeatureChain() {
    core_.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2;
    v11_.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_FEATURES;
    v12_.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES;
    v13_.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES;
    atomic_float_.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SHADER_ATOMIC_FLOAT_FEATURES_EXT;
    link(true);
}

FeatureChain::FeatureChain(const FeatureChain& other) {
    *this = other;
}

FeatureChain& FeatureChain::operator=(const FeatureChain& other) {
    core_ = other.core_;
    v11_ = other.v11_;
    v12_ = other.v12_;
    v13_ = other.v13_;
    atomic_float_ = other.atomic_float_;
    link(true);
    return *this;
}

void FeatureChain::link(bool with_atomic_float) {
    core_.pNext = &v11_;
    v11_.pNext = &v12_;
    v12_.pNext = &v13_;
    v13_.pNext = with_atomic_float ? &atomic_float_ : nullptr;
    atomic_float_.pNext = nullptr;
}

VkPhysicalDeviceFeatures2* FeatureChain::chain(bool with_atomic_float) {
    link(with_atomic_float);
    return &core_;
}

VkBool32& FeatureChain::operator[](Feature feature) {
    VkPhysicalDeviceFeatures& f = core_.features;
    switch (feature) {
        case Feature::GeometryShader:
            return f.geometryShader;
        case Feature::IndependentBlend:
            return f.independentBlend;
        case Feature::FragmentStoresAndAtomics:
            return f.fragmentStoresAndAtomics;
        case Feature::VertexPipelineStoresAndAtomics:
            return f.vertexPipelineStoresAndAtomics;
        case Feature::SamplerAnisotropy:
            return f.samplerAnisotropy;
        case Feature::ShaderStorageImageWriteWithoutFormat:
            return f.shaderStorageImageWriteWithoutFormat;
        case Feature::DepthClamp:
            return f.depthClamp;
        case Feature::ShaderInt64:
            return f.shaderInt64;
        case Feature::ShaderClipDistance:
            return f.shaderClipDistance;
        case Feature::ShaderDrawParameters:
            return v11_.shaderDrawParameters;
        case Feature::TimelineSemaphore:
            return v12_.timelineSemaphore;
        case Feature::HostQueryReset:
            return v12_.hostQueryReset;
        case Feature::ScalarBlockLayout:
            return v12_.scalarBlockLayout;
        case Feature::ShaderOutputLayer:
            return v12_.shaderOutputLayer;
        case Feature::DynamicRendering:
            return v13_.dynamicRendering;
        case Feature::Synchronization2:
            return v13_.synchronization2;
        case Feature::Maintenance4:
            return v13_.maintenance4;
        case Feature::ShaderImageFloat32AtomicAdd:
            return atomic_float_.shaderImageFloat32AtomicAdd;
        case Feature::ShaderBufferFloat32AtomicAdd:
            return atomic_float_.shaderBufferFloat32AtomicAdd;
        case Feature::Count:
            break;
    }
    static VkBool32 invalid = VK_FALSE;
    return invalid;
}

VkBool32 FeatureChain::operator[](Feature feature) const {
    return const_cast<FeatureChain&>(*this)[feature];
}

DeviceRequirements& DeviceRequirements::require(Feature f) {
    add_unique(features, f);
    return *this;
}
DeviceRequirements& DeviceRequirements::want(Feature f) {
    add_unique(optional_features, f);
    return *this;
}
DeviceRequirements& DeviceRequirements::require_extension(std::string name) {
    add_unique(extensions, name);
    return *this;
}
DeviceRequirements& DeviceRequirements::want_extension(std::string name) {
    add_unique(optional_extensions, name);
    return *this;
}
DeviceRequirements& DeviceRequirements::merge(const DeviceRequirements& other) {
    for (const auto& e : other.extensions) require_extension(e);
    for (const auto& e : other.optional_extensions) want_extension(e);
    for (Feature f : other.features) require(f);
    for (Feature f : other.optional_features) want(f);
    return *this;
}

DeviceRequirements engine_requirements() {
    DeviceRequirements r;
    // Every feature here is one that Vulkan 1.3 devices must support; what only some nodes use
    // (geometry shaders, independent blending) their modules require.
    r.require(Feature::DynamicRendering)
        .require(Feature::Synchronization2)
        .require(
            Feature::Maintenance4)  // SPIR-V 1.6 (glslang --target-env vulkan1.3) uses LocalSizeId
        .require_extension(VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME);
    r.want(Feature::SamplerAnisotropy);
    return r;
}

std::vector<std::string> device_extensions(VkPhysicalDevice device) {
    uint32_t count = 0;
    vkEnumerateDeviceExtensionProperties(device, nullptr, &count, nullptr);
    std::vector<VkExtensionProperties> props(count);
    vkEnumerateDeviceExtensionProperties(device, nullptr, &count, props.data());
    std::vector<std::string> names;
    for (const auto& p : props) names.emplace_back(p.extensionName);
    return names;
}

DeviceEnables::DeviceEnables(VkPhysicalDevice physical, const DeviceRequirements& requirements,
                             const std::vector<std::string>& extra_extensions) {
    const auto has = [](const std::vector<std::string>& list, std::string_view name) {
        return std::find(list.begin(), list.end(), name) != list.end();
    };
    const auto available = device_extensions(physical);
    extensions_ = requirements.extensions;
    for (const auto& e : requirements.optional_extensions) {
        if (has(available, e) && !has(extensions_, e)) extensions_.push_back(e);
    }
    for (const auto& e : extra_extensions) {
        if (!has(extensions_, e)) extensions_.push_back(e);
    }
    const bool atomic_float = has(available, VK_EXT_SHADER_ATOMIC_FLOAT_EXTENSION_NAME);
    FeatureChain supported;
    vkGetPhysicalDeviceFeatures2(physical, supported.chain(atomic_float));
    const auto turn_on = [&](Feature f) {
        if (std::find(features_.begin(), features_.end(), f) != features_.end()) return;
        enable_[f] = VK_TRUE;
        features_.push_back(f);
        if (const char* ext = feature_extension(f); ext && !has(extensions_, ext)) {
            extensions_.emplace_back(ext);
        }
    };
    for (Feature f : requirements.features) {
        const char* ext = feature_extension(f);
        if (!supported[f] || (ext && !has(available, ext))) missing_.emplace_back(feature_name(f));
        turn_on(f);
    }
    for (Feature f : requirements.optional_features) {
        const char* ext = feature_extension(f);
        if ((!ext || has(available, ext)) && supported[f]) turn_on(f);
    }
    for (const auto& e : extensions_) {
        if (!has(available, e)) missing_.push_back("extension " + e);
    }
    chain_atomic_float_ = has(extensions_, VK_EXT_SHADER_ATOMIC_FLOAT_EXTENSION_NAME);
    for (const auto& e : extensions_) names_.push_back(e.c_str());
}

}  // namespace eng::vk
