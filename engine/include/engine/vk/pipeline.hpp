#pragma once
// Pipelines built from shaders by name. Every pipeline uses one push-descriptor set (set 0) laid
// out from reflection, so a node binds resources by binding number and nothing else.
#include <vulkan/vulkan.h>

#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "engine/vk/shaders.hpp"

namespace eng::vk {

class Context;

struct Pipeline {
    std::string name;
    VkPipeline pipeline = VK_NULL_HANDLE;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
    VkPipelineBindPoint bind_point = VK_PIPELINE_BIND_POINT_COMPUTE;
    std::vector<DescriptorBinding> bindings;  // merged over stages
    uint32_t push_constant_size = 0;
    VkShaderStageFlags push_stages = 0;
    std::array<uint32_t, 3> local_size{1, 1, 1};

    const DescriptorBinding* binding(uint32_t index) const;
};

struct VertexInput {
    std::vector<VkVertexInputBindingDescription> bindings;
    std::vector<VkVertexInputAttributeDescription> attributes;
};

VkPipelineColorBlendAttachmentState blend_disabled();
VkPipelineColorBlendAttachmentState blend_additive();
// "Over": source alpha for colour, and alpha accumulates coverage (overlays, UI).
VkPipelineColorBlendAttachmentState blend_alpha();

struct GraphicsPipelineDesc {
    std::string vertex;
    std::string geometry;  // optional
    std::string fragment;  // optional (depth-only passes)
    VertexInput vertex_input;
    VkPrimitiveTopology topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    VkCullModeFlags cull = VK_CULL_MODE_NONE;
    VkFrontFace front_face = VK_FRONT_FACE_COUNTER_CLOCKWISE;
    bool depth_test = false;
    bool depth_write = false;
    VkCompareOp depth_compare = VK_COMPARE_OP_LESS_OR_EQUAL;
    bool depth_clamp = false;
    bool depth_bias = false;  // dynamic depth bias (vkCmdSetDepthBias)
    // Attachment formats; NodeContext::graphics_pipeline fills them from the current pass.
    std::vector<VkFormat> color_formats;
    VkFormat depth_format = VK_FORMAT_UNDEFINED;
    // Per colour attachment; missing entries are blend_disabled().
    std::vector<VkPipelineColorBlendAttachmentState> blend;
};

class PipelineCache {
public:
    PipelineCache(Context& context, ShaderLibrary& shaders);
    ~PipelineCache();
    PipelineCache(const PipelineCache&) = delete;
    PipelineCache& operator=(const PipelineCache&) = delete;

    const Pipeline& compute(std::string_view shader);
    const Pipeline& graphics(const GraphicsPipelineDesc& desc);
    ShaderLibrary& shaders() { return shaders_; }
    size_t size() const { return pipelines_.size(); }

private:
    Pipeline& create_layout(std::string key, std::string name,
                            const std::vector<const ShaderModule*>& stages);
    Context& context_;
    ShaderLibrary& shaders_;
    std::map<std::string, std::unique_ptr<Pipeline>, std::less<>> pipelines_;
};

}  // namespace eng::vk
