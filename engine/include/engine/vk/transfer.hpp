#pragma once
// Staging uploads and readbacks, outside the render graph (scene loading, tests, image output).
// Each call submits and waits; `layout` is the layout the image is in before and after.
#include <vulkan/vulkan.h>

#include <cstddef>
#include <span>
#include <vector>

namespace eng::vk {

class Context;
class Buffer;
class Image;

void upload_buffer(Context& context, const Buffer& buffer, std::span<const std::byte> data,
                   VkDeviceSize offset = 0);
std::vector<std::byte> read_buffer(Context& context, const Buffer& buffer);

// Uploads mip 0 of every layer (tightly packed, layer after layer) and leaves the image in
// `final_layout` (from UNDEFINED).
void upload_image(Context& context, const Image& image, std::span<const std::byte> data,
                  VkImageLayout final_layout);
// Reads mip 0 of every layer / slice, tightly packed; the image is in `layout` before and after.
std::vector<std::byte> read_image(Context& context, const Image& image, VkImageLayout layout);

// A whole-image barrier, for work outside the render graph (uploads, one-time clears).
void image_barrier(VkCommandBuffer cmd, const Image& image, VkImageLayout from, VkImageLayout to,
                   VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access,
                   VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access);

template <typename T>
std::span<const std::byte> as_bytes(const std::vector<T>& v) {
    return std::as_bytes(std::span<const T>(v));
}

}  // namespace eng::vk
