#pragma once
// SPIR-V by name. Shaders are compiled at build time (cmake/EngineShaders.cmake) and embedded in
// the library that owns them, which registers them (register_embedded_shaders) before it asks
// for them; "lpv/propagate.gather.comp" is then found wherever the library is installed. Asked
// for by $ENGINE_SHADER_PATH (':'-separated folders, each holding lpv/propagate.gather.comp.spv
// and the like), files there win over the embedded copies: that is how a shader is tried
// without relinking. A small reflection of the SPIR-V gives each pipeline its descriptor layout,
// push-constant size and workgroup size, so C++ never restates them.
#include <vulkan/vulkan.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace eng::vk {

class Context;

struct DescriptorBinding {
    uint32_t set = 0;
    uint32_t binding = 0;
    VkDescriptorType type = VK_DESCRIPTOR_TYPE_MAX_ENUM;
    uint32_t count = 1;
    VkImageViewType view_type = VK_IMAGE_VIEW_TYPE_2D;  // images: the dimensionality declared
    std::string name;
};

struct ShaderReflection {
    VkShaderStageFlagBits stage = VK_SHADER_STAGE_ALL;
    std::array<uint32_t, 3> local_size{1, 1, 1};
    std::vector<DescriptorBinding> bindings;
    uint32_t push_constant_size = 0;
};

// Throws eng::Error (naming `what`) when the words are not a SPIR-V module.
ShaderReflection reflect_spirv(std::span<const uint32_t> words, std::string_view what);

struct ShaderModule {
    std::string name;
    std::string origin;  // the file it was read from, or "embedded"
    VkShaderModule module = VK_NULL_HANDLE;
    ShaderReflection reflection;
};

// A shader compiled into a library: its runtime name and its SPIR-V words (static storage).
struct EmbeddedShader {
    std::string_view name;
    std::span<const uint32_t> words;
};

// Makes `shaders` known to every ShaderLibrary of the process. Registering the same table again
// does nothing; another shader under a name already taken is an eng::Error naming it.
void register_embedded_shaders(std::span<const EmbeddedShader> shaders);

// The folders of $ENGINE_SHADER_PATH, in order; empty when it is not set.
std::vector<std::filesystem::path> default_shader_paths();

class ShaderLibrary {
public:
    explicit ShaderLibrary(Context& context,
                           std::vector<std::filesystem::path> search = default_shader_paths());
    ~ShaderLibrary();
    ShaderLibrary(const ShaderLibrary&) = delete;
    ShaderLibrary& operator=(const ShaderLibrary&) = delete;

    // Loads (once) and returns the shader: from the first search folder holding <name>.spv, else
    // the embedded copy; throws naming the folders searched when neither has it.
    const ShaderModule& get(std::string_view name);
    const std::vector<std::filesystem::path>& search_paths() const { return search_; }

private:
    Context& context_;
    std::vector<std::filesystem::path> search_;
    std::map<std::string, std::unique_ptr<ShaderModule>, std::less<>> modules_;
};

}  // namespace eng::vk
