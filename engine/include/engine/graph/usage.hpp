#pragma once
// Every access a node declares is a Usage. One table (usage.cpp) maps a usage, in a node of a given
// kind, to its synchronization2 stages, access flags and image layout; every barrier and layout
// transition the graph emits is derived from it. Nothing else in the engine spells out a stage or
// access mask for graph resources.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <string>

namespace eng::rg {

enum class NodeKind : uint8_t { Compute, Graphics, Transfer };

enum class ResourceKind : uint8_t { Image, Buffer };

enum class Usage : uint8_t {
    Sampled,               // image read through a sampler or texelFetch
    StorageRead,           // storage image / buffer, read only
    StorageWrite,          // storage image / buffer, write only
    StorageReadWrite,      // storage image / buffer, read and write
    Atomic,                // storage image / buffer, atomic read-modify-write
    Uniform,               // uniform buffer
    VertexBuffer,          // vertex attributes
    IndexBuffer,           // indices
    IndirectBuffer,        // indirect draw/dispatch arguments
    ColorAttachment,       // colour target, cleared or fully overwritten
    ColorAttachmentBlend,  // colour target, loaded or blended (reads the previous contents)
    DepthAttachment,       // depth target, tested and written
    DepthRead,             // depth target, tested only
    TransferSrc,           // copy source
    TransferDst,           // copy / clear destination
    Count
};

struct UsageInfo {
    const char* name;  // for dumps and errors: "storage-write"
    VkPipelineStageFlags2 stages;
    VkAccessFlags2 access;
    VkImageLayout layout;  // images only
    bool reads;
    bool writes;
    bool images;   // allowed on images
    bool buffers;  // allowed on buffers
    VkImageUsageFlags image_usage;
    VkBufferUsageFlags buffer_usage;
};

// The stages of a shader access depend on the node: compute nodes run the compute stage, graphics
// nodes any of the graphics shader stages (narrow it per access with `stages` when known).
UsageInfo usage_info(Usage usage, NodeKind kind, VkPipelineStageFlags2 stages_override = 0);
const char* usage_name(Usage usage);
const char* node_kind_name(NodeKind kind);

bool is_attachment(Usage usage);
bool is_transfer(Usage usage);

// Names for dumps: "COMPUTE_SHADER|FRAGMENT_SHADER", "SHADER_STORAGE_WRITE", "GENERAL".
std::string stage_names(VkPipelineStageFlags2 stages);
std::string access_names(VkAccessFlags2 access);
const char* layout_name(VkImageLayout layout);

}  // namespace eng::rg
