#include "engine/vk/pipeline.hpp"

#include <algorithm>

#include "engine/util/error.hpp"
#include "engine/vk/check.hpp"
#include "engine/vk/context.hpp"

namespace eng::vk {

const DescriptorBinding* Pipeline::binding(uint32_t index) const {
    for (const auto& b : bindings) {
        if (b.binding == index) return &b;
    }
    return nullptr;
}

VkPipelineColorBlendAttachmentState blend_disabled() {
    VkPipelineColorBlendAttachmentState s{};
    s.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT |
                       VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
    return s;
}

VkPipelineColorBlendAttachmentState blend_additive() {
    VkPipelineColorBlendAttachmentState s = blend_disabled();
    s.blendEnable = VK_TRUE;
    s.srcColorBlendFactor = s.dstColorBlendFactor = VK_BLEND_FACTOR_ONE;
    s.srcAlphaBlendFactor = s.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
    s.colorBlendOp = s.alphaBlendOp = VK_BLEND_OP_ADD;
    return s;
}

VkPipelineColorBlendAttachmentState blend_alpha() {
    VkPipelineColorBlendAttachmentState s = blend_disabled();
    s.blendEnable = VK_TRUE;
    s.srcColorBlendFactor = VK_BLEND_FACTOR_SRC_ALPHA;
    s.dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
    s.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
    s.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
    s.colorBlendOp = s.alphaBlendOp = VK_BLEND_OP_ADD;
    return s;
}

PipelineCache::PipelineCache(Context& context, ShaderLibrary& shaders)
    : context_(context), shaders_(shaders) {}

PipelineCache::~PipelineCache() {
    VkDevice device = context_.device();
    for (auto& [key, p] : pipelines_) {
        if (p->pipeline) vkDestroyPipeline(device, p->pipeline, nullptr);
        if (p->layout) vkDestroyPipelineLayout(device, p->layout, nullptr);
        if (p->set_layout) vkDestroyDescriptorSetLayout(device, p->set_layout, nullptr);
    }
}

Pipeline& PipelineCache::create_layout(std::string key, std::string name,
                                       const std::vector<const ShaderModule*>& stages) {
    auto pipeline = std::make_unique<Pipeline>();
    pipeline->name = std::move(name);
    std::vector<VkDescriptorSetLayoutBinding> layout_bindings;
    for (const ShaderModule* s : stages) {
        const ShaderReflection& r = s->reflection;
        if (r.push_constant_size) {
            pipeline->push_constant_size =
                std::max(pipeline->push_constant_size, r.push_constant_size);
            pipeline->push_stages |= r.stage;
        }
        for (const DescriptorBinding& b : r.bindings) {
            if (b.set != 0) {
                fail(
                    "shader '{}' puts binding {} in set {}; engine pipelines use one "
                    "push-descriptor set, set 0",
                    s->name, b.binding, b.set);
            }
            auto it = std::find_if(layout_bindings.begin(), layout_bindings.end(),
                                   [&](const auto& l) { return l.binding == b.binding; });
            if (it == layout_bindings.end()) {
                layout_bindings.push_back({b.binding, b.type, b.count,
                                           static_cast<VkShaderStageFlags>(r.stage), nullptr});
                pipeline->bindings.push_back(b);
            } else if (it->descriptorType != b.type) {
                fail("pipeline '{}': binding {} has different descriptor types in its stages",
                     pipeline->name, b.binding);
            } else {
                it->stageFlags |= r.stage;
            }
        }
    }
    const uint32_t max_push = context_.info().limits.maxPushConstantsSize;
    if (pipeline->push_constant_size > max_push) {
        fail("pipeline '{}' has {} bytes of push constants; the device allows {}", pipeline->name,
             pipeline->push_constant_size, max_push);
    }

    VkDescriptorSetLayoutCreateInfo set_info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    set_info.flags = VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR;
    set_info.bindingCount = static_cast<uint32_t>(layout_bindings.size());
    set_info.pBindings = layout_bindings.data();
    ENG_VK_CHECK_NAMED(
        vkCreateDescriptorSetLayout(context_.device(), &set_info, nullptr, &pipeline->set_layout),
        pipeline->name);
    context_.name(pipeline->set_layout, pipeline->name + " set layout");

    VkPushConstantRange range{pipeline->push_stages, 0, (pipeline->push_constant_size + 3u) & ~3u};
    VkPipelineLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    layout_info.setLayoutCount = 1;
    layout_info.pSetLayouts = &pipeline->set_layout;
    layout_info.pushConstantRangeCount = pipeline->push_constant_size ? 1 : 0;
    layout_info.pPushConstantRanges = &range;
    ENG_VK_CHECK_NAMED(
        vkCreatePipelineLayout(context_.device(), &layout_info, nullptr, &pipeline->layout),
        pipeline->name);
    context_.name(pipeline->layout, pipeline->name + " layout");
    return *pipelines_.emplace(std::move(key), std::move(pipeline)).first->second;
}

const Pipeline& PipelineCache::compute(std::string_view shader_name) {
    const std::string key = "compute:" + std::string(shader_name);
    if (auto it = pipelines_.find(key); it != pipelines_.end()) return *it->second;
    const ShaderModule& shader = shaders_.get(shader_name);
    if (shader.reflection.stage != VK_SHADER_STAGE_COMPUTE_BIT) {
        fail("shader '{}' is not a compute shader", shader_name);
    }
    Pipeline& p = create_layout(key, std::string(shader_name), {&shader});
    p.bind_point = VK_PIPELINE_BIND_POINT_COMPUTE;
    p.local_size = shader.reflection.local_size;
    VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    info.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    info.stage.module = shader.module;
    info.stage.pName = "main";
    info.layout = p.layout;
    ENG_VK_CHECK_NAMED(
        vkCreateComputePipelines(context_.device(), VK_NULL_HANDLE, 1, &info, nullptr, &p.pipeline),
        p.name);
    context_.name(p.pipeline, p.name);
    return p;
}

namespace {

std::string graphics_key(const GraphicsPipelineDesc& d) {
    std::string key = fmt::format("graphics:{}|{}|{}|t{}|c{}|f{}|d{}{}{}{}{}|df{}", d.vertex,
                                  d.geometry, d.fragment, static_cast<int>(d.topology), d.cull,
                                  static_cast<int>(d.front_face), d.depth_test, d.depth_write,
                                  static_cast<int>(d.depth_compare), d.depth_clamp, d.depth_bias,
                                  static_cast<int>(d.depth_format));
    for (const auto& b : d.vertex_input.bindings) {
        key += fmt::format("|vb{},{},{}", b.binding, b.stride, static_cast<int>(b.inputRate));
    }
    for (const auto& a : d.vertex_input.attributes) {
        key += fmt::format("|va{},{},{},{}", a.location, a.binding, static_cast<int>(a.format),
                           a.offset);
    }
    for (VkFormat f : d.color_formats) key += fmt::format("|cf{}", static_cast<int>(f));
    for (const auto& b : d.blend) {
        key += fmt::format("|b{}{}{}{}{}", b.blendEnable, static_cast<int>(b.srcColorBlendFactor),
                           static_cast<int>(b.dstColorBlendFactor),
                           static_cast<int>(b.colorBlendOp), b.colorWriteMask);
    }
    return key;
}

}  // namespace

const Pipeline& PipelineCache::graphics(const GraphicsPipelineDesc& d) {
    const std::string key = graphics_key(d);
    if (auto it = pipelines_.find(key); it != pipelines_.end()) return *it->second;

    std::vector<const ShaderModule*> modules;
    modules.push_back(&shaders_.get(d.vertex));
    if (!d.geometry.empty()) modules.push_back(&shaders_.get(d.geometry));
    if (!d.fragment.empty()) modules.push_back(&shaders_.get(d.fragment));
    std::string name = d.vertex;
    if (!d.geometry.empty()) name += " + " + d.geometry;
    if (!d.fragment.empty()) name += " + " + d.fragment;
    Pipeline& p = create_layout(key, name, modules);
    p.bind_point = VK_PIPELINE_BIND_POINT_GRAPHICS;

    std::vector<VkPipelineShaderStageCreateInfo> stages;
    for (const ShaderModule* m : modules) {
        VkPipelineShaderStageCreateInfo s{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
        s.stage = m->reflection.stage;
        s.module = m->module;
        s.pName = "main";
        stages.push_back(s);
    }
    VkPipelineVertexInputStateCreateInfo vertex{
        VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    vertex.vertexBindingDescriptionCount = static_cast<uint32_t>(d.vertex_input.bindings.size());
    vertex.pVertexBindingDescriptions = d.vertex_input.bindings.data();
    vertex.vertexAttributeDescriptionCount =
        static_cast<uint32_t>(d.vertex_input.attributes.size());
    vertex.pVertexAttributeDescriptions = d.vertex_input.attributes.data();
    VkPipelineInputAssemblyStateCreateInfo assembly{
        VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    assembly.topology = d.topology;
    VkPipelineViewportStateCreateInfo viewport{
        VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    viewport.viewportCount = 1;
    viewport.scissorCount = 1;
    VkPipelineRasterizationStateCreateInfo raster{
        VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    raster.polygonMode = VK_POLYGON_MODE_FILL;
    raster.cullMode = d.cull;
    raster.frontFace = d.front_face;
    raster.depthClampEnable = d.depth_clamp;
    raster.depthBiasEnable = d.depth_bias;
    raster.lineWidth = 1.0f;
    if (d.depth_clamp && !context_.has(Feature::DepthClamp)) {
        fail(
            "pipeline '{}' clamps depth, but the device was created without depthClamp; add "
            "Feature::DepthClamp to the requirements",
            name);
    }
    VkPipelineMultisampleStateCreateInfo multisample{
        VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
    VkPipelineDepthStencilStateCreateInfo depth{
        VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    depth.depthTestEnable = d.depth_test;
    depth.depthWriteEnable = d.depth_write;
    depth.depthCompareOp = d.depth_compare;
    std::vector<VkPipelineColorBlendAttachmentState> blend(d.color_formats.size(),
                                                           blend_disabled());
    for (size_t i = 0; i < d.blend.size() && i < blend.size(); ++i) blend[i] = d.blend[i];
    VkPipelineColorBlendStateCreateInfo blending{
        VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    blending.attachmentCount = static_cast<uint32_t>(blend.size());
    blending.pAttachments = blend.data();
    std::vector<VkDynamicState> dynamic{VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
    if (d.depth_bias) dynamic.push_back(VK_DYNAMIC_STATE_DEPTH_BIAS);
    VkPipelineDynamicStateCreateInfo dynamic_info{
        VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
    dynamic_info.dynamicStateCount = static_cast<uint32_t>(dynamic.size());
    dynamic_info.pDynamicStates = dynamic.data();
    VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    rendering.colorAttachmentCount = static_cast<uint32_t>(d.color_formats.size());
    rendering.pColorAttachmentFormats = d.color_formats.data();
    rendering.depthAttachmentFormat = d.depth_format;

    VkGraphicsPipelineCreateInfo info{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
    info.pNext = &rendering;
    info.stageCount = static_cast<uint32_t>(stages.size());
    info.pStages = stages.data();
    info.pVertexInputState = &vertex;
    info.pInputAssemblyState = &assembly;
    info.pViewportState = &viewport;
    info.pRasterizationState = &raster;
    info.pMultisampleState = &multisample;
    info.pDepthStencilState = &depth;
    info.pColorBlendState = &blending;
    info.pDynamicState = &dynamic_info;
    info.layout = p.layout;
    ENG_VK_CHECK_NAMED(vkCreateGraphicsPipelines(context_.device(), VK_NULL_HANDLE, 1, &info,
                                                 nullptr, &p.pipeline),
                       p.name);
    context_.name(p.pipeline, p.name);
    return p;
}

}  // namespace eng::vk
