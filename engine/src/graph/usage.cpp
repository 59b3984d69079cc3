#include "engine/graph/usage.hpp"

#include <cstddef>
#include <string>
#include <utility>

#include <fmt/format.h>

namespace eng::rg {
namespace {

// Placeholder resolved per node kind in usage_info().
constexpr VkPipelineStageFlags2 kShaderStages = ~VkPipelineStageFlags2{0};

constexpr VkPipelineStageFlags2 kDepthStages =
    VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT;

// clang-format off
constexpr UsageInfo kTable[] = {
    //  name                    stages                                       access                                                                          layout                                       reads  writes images buffers image usage                                       buffer usage
    {"sampled",               kShaderStages,                                VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,                                            VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,      true,  false, true,  false, VK_IMAGE_USAGE_SAMPLED_BIT,                       0},
    {"storage-read",          kShaderStages,                                VK_ACCESS_2_SHADER_STORAGE_READ_BIT,                                            VK_IMAGE_LAYOUT_GENERAL,                       true,  false, true,  true,  VK_IMAGE_USAGE_STORAGE_BIT,                       VK_BUFFER_USAGE_STORAGE_BUFFER_BIT},
    {"storage-write",         kShaderStages,                                VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,                                           VK_IMAGE_LAYOUT_GENERAL,                       false, true,  true,  true,  VK_IMAGE_USAGE_STORAGE_BIT,                       VK_BUFFER_USAGE_STORAGE_BUFFER_BIT},
    {"storage-read-write",    kShaderStages,                                VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,     VK_IMAGE_LAYOUT_GENERAL,                       true,  true,  true,  true,  VK_IMAGE_USAGE_STORAGE_BIT,                       VK_BUFFER_USAGE_STORAGE_BUFFER_BIT},
    {"atomic",                kShaderStages,                                VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,     VK_IMAGE_LAYOUT_GENERAL,                       true,  true,  true,  true,  VK_IMAGE_USAGE_STORAGE_BIT,                       VK_BUFFER_USAGE_STORAGE_BUFFER_BIT},
    {"uniform",               kShaderStages,                                VK_ACCESS_2_UNIFORM_READ_BIT,                                                   VK_IMAGE_LAYOUT_UNDEFINED,                     true,  false, false, true,  0,                                                VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT},
    {"vertex-buffer",         VK_PIPELINE_STAGE_2_VERTEX_ATTRIBUTE_INPUT_BIT, VK_ACCESS_2_VERTEX_ATTRIBUTE_READ_BIT,                                        VK_IMAGE_LAYOUT_UNDEFINED,                     true,  false, false, true,  0,                                                VK_BUFFER_USAGE_VERTEX_BUFFER_BIT},
    {"index-buffer",          VK_PIPELINE_STAGE_2_INDEX_INPUT_BIT,          VK_ACCESS_2_INDEX_READ_BIT,                                                     VK_IMAGE_LAYOUT_UNDEFINED,                     true,  false, false, true,  0,                                                VK_BUFFER_USAGE_INDEX_BUFFER_BIT},
    {"indirect-buffer",       VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT,        VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT,                                          VK_IMAGE_LAYOUT_UNDEFINED,                     true,  false, false, true,  0,                                                VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT},
    {"color-attachment",      VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,                                      VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,      false, true,  true,  false, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT,              0},
    {"color-attachment-blend", VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,     true,  true,  true,  false, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT,              0},
    {"depth-attachment",      kDepthStages,                                 VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, true, true, true, false, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, 0},
    {"depth-read",            kDepthStages,                                 VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT,                                  VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL,       true,  false, true,  false, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,      0},
    {"transfer-src",          VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,         VK_ACCESS_2_TRANSFER_READ_BIT,                                                  VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,          true,  false, true,  true,  VK_IMAGE_USAGE_TRANSFER_SRC_BIT,                  VK_BUFFER_USAGE_TRANSFER_SRC_BIT},
    {"transfer-dst",          VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,         VK_ACCESS_2_TRANSFER_WRITE_BIT,                                                 VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,          false, true,  true,  true,  VK_IMAGE_USAGE_TRANSFER_DST_BIT,                  VK_BUFFER_USAGE_TRANSFER_DST_BIT},
};
// clang-format on
static_assert(std::size(kTable) == static_cast<size_t>(Usage::Count));

}  // namespace

UsageInfo usage_info(Usage usage, NodeKind kind, VkPipelineStageFlags2 stages_override) {
    UsageInfo info = kTable[static_cast<size_t>(usage)];
    if (info.stages == kShaderStages) {
        if (stages_override) {
            info.stages = stages_override;
        } else if (kind == NodeKind::Compute) {
            info.stages = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
        } else {
            info.stages = VK_PIPELINE_STAGE_2_PRE_RASTERIZATION_SHADERS_BIT |
                          VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT;
        }
    }
    return info;
}

const char* usage_name(Usage usage) {
    return kTable[static_cast<size_t>(usage)].name;
}

const char* node_kind_name(NodeKind kind) {
    switch (kind) {
        case NodeKind::Compute:
            return "compute";
        case NodeKind::Graphics:
            return "graphics";
        case NodeKind::Transfer:
            return "transfer";
    }
    return "?";
}

bool is_attachment(Usage usage) {
    return usage == Usage::ColorAttachment || usage == Usage::ColorAttachmentBlend ||
           usage == Usage::DepthAttachment || usage == Usage::DepthRead;
}

bool is_transfer(Usage usage) {
    return usage == Usage::TransferSrc || usage == Usage::TransferDst;
}

namespace {

template <typename Flags, size_t N>
std::string flag_names(Flags flags, const std::pair<Flags, const char*> (&names)[N],
                       const char* none) {
    if (flags == 0) return none;
    std::string out;
    Flags rest = flags;
    for (const auto& [bit, name] : names) {
        if ((flags & bit) == bit && (rest & bit)) {
            if (!out.empty()) out += '|';
            out += name;
            rest &= ~bit;
        }
    }
    if (rest) {
        if (!out.empty()) out += '|';
        out += fmt::format("0x{:x}", static_cast<unsigned long long>(rest));
    }
    return out;
}

}  // namespace

std::string stage_names(VkPipelineStageFlags2 stages) {
    static const std::pair<VkPipelineStageFlags2, const char*> names[] = {
        {VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, "ALL_COMMANDS"},
        {VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT, "TOP_OF_PIPE"},
        {VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT, "DRAW_INDIRECT"},
        {VK_PIPELINE_STAGE_2_INDEX_INPUT_BIT, "INDEX_INPUT"},
        {VK_PIPELINE_STAGE_2_VERTEX_ATTRIBUTE_INPUT_BIT, "VERTEX_ATTRIBUTE_INPUT"},
        {VK_PIPELINE_STAGE_2_PRE_RASTERIZATION_SHADERS_BIT, "PRE_RASTERIZATION_SHADERS"},
        {VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT, "VERTEX_SHADER"},
        {VK_PIPELINE_STAGE_2_GEOMETRY_SHADER_BIT, "GEOMETRY_SHADER"},
        {VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, "FRAGMENT_SHADER"},
        {VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT, "EARLY_FRAGMENT_TESTS"},
        {VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT, "LATE_FRAGMENT_TESTS"},
        {VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, "COLOR_ATTACHMENT_OUTPUT"},
        {VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, "COMPUTE_SHADER"},
        {VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, "ALL_TRANSFER"},
        {VK_PIPELINE_STAGE_2_COPY_BIT, "COPY"},
        {VK_PIPELINE_STAGE_2_CLEAR_BIT, "CLEAR"},
        {VK_PIPELINE_STAGE_2_BOTTOM_OF_PIPE_BIT, "BOTTOM_OF_PIPE"},
        {VK_PIPELINE_STAGE_2_HOST_BIT, "HOST"},
        {VK_PIPELINE_STAGE_2_ALL_GRAPHICS_BIT, "ALL_GRAPHICS"},
    };
    return flag_names(stages, names, "NONE");
}

std::string access_names(VkAccessFlags2 access) {
    static const std::pair<VkAccessFlags2, const char*> names[] = {
        {VK_ACCESS_2_MEMORY_READ_BIT, "MEMORY_READ"},
        {VK_ACCESS_2_MEMORY_WRITE_BIT, "MEMORY_WRITE"},
        {VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT, "INDIRECT_COMMAND_READ"},
        {VK_ACCESS_2_INDEX_READ_BIT, "INDEX_READ"},
        {VK_ACCESS_2_VERTEX_ATTRIBUTE_READ_BIT, "VERTEX_ATTRIBUTE_READ"},
        {VK_ACCESS_2_UNIFORM_READ_BIT, "UNIFORM_READ"},
        {VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, "SHADER_SAMPLED_READ"},
        {VK_ACCESS_2_SHADER_STORAGE_READ_BIT, "SHADER_STORAGE_READ"},
        {VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, "SHADER_STORAGE_WRITE"},
        {VK_ACCESS_2_SHADER_READ_BIT, "SHADER_READ"},
        {VK_ACCESS_2_SHADER_WRITE_BIT, "SHADER_WRITE"},
        {VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT, "COLOR_ATTACHMENT_READ"},
        {VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, "COLOR_ATTACHMENT_WRITE"},
        {VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT, "DEPTH_STENCIL_ATTACHMENT_READ"},
        {VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, "DEPTH_STENCIL_ATTACHMENT_WRITE"},
        {VK_ACCESS_2_TRANSFER_READ_BIT, "TRANSFER_READ"},
        {VK_ACCESS_2_TRANSFER_WRITE_BIT, "TRANSFER_WRITE"},
        {VK_ACCESS_2_HOST_READ_BIT, "HOST_READ"},
        {VK_ACCESS_2_HOST_WRITE_BIT, "HOST_WRITE"},
    };
    return flag_names(access, names, "NONE");
}

const char* layout_name(VkImageLayout layout) {
    switch (layout) {
        case VK_IMAGE_LAYOUT_UNDEFINED:
            return "UNDEFINED";
        case VK_IMAGE_LAYOUT_GENERAL:
            return "GENERAL";
        case VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL:
            return "COLOR_ATTACHMENT_OPTIMAL";
        case VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL:
            return "DEPTH_STENCIL_ATTACHMENT_OPTIMAL";
        case VK_IMAGE_LAYOUT_DEPTH_STENCIL_READ_ONLY_OPTIMAL:
            return "DEPTH_STENCIL_READ_ONLY_OPTIMAL";
        case VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL:
            return "SHADER_READ_ONLY_OPTIMAL";
        case VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL:
            return "TRANSFER_SRC_OPTIMAL";
        case VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL:
            return "TRANSFER_DST_OPTIMAL";
        case VK_IMAGE_LAYOUT_PREINITIALIZED:
            return "PREINITIALIZED";
        case VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL:
            return "DEPTH_ATTACHMENT_OPTIMAL";
        case VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL:
            return "DEPTH_READ_ONLY_OPTIMAL";
        case VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL:
            return "READ_ONLY_OPTIMAL";
        case VK_IMAGE_LAYOUT_ATTACHMENT_OPTIMAL:
            return "ATTACHMENT_OPTIMAL";
        case VK_IMAGE_LAYOUT_PRESENT_SRC_KHR:
            return "PRESENT_SRC";
        default:
            return "LAYOUT?";
    }
}

}  // namespace eng::rg
