#pragma once
// Staging uploads and readbacks, outside the render graph (scene loading, tests, image output).
// The free functions submit and wait (Context::immediate); `layout` is the layout the image is in
// before and after. UploadBatch records uploads into a command buffer the caller submits.
#include <vulkan/vulkan.h>

#include <cstddef>
#include <functional>
#include <memory>
#include <span>
#include <vector>

namespace eng::vk {

class Context;
class Buffer;
class Image;

// Uploads that a host records into its own command buffer: add() writes the data into staging
// buffers at once; record(cmd) records the copies added since the last record(), each followed
// by a barrier that makes it visible to every later command (and leaves images in their final
// layout); release() frees the staging once the host's submission of those commands has
// finished (the destructor does too: destroy the batch only after that). submit_and_wait() is
// record() into Context::immediate, for the engine's own device.
class UploadBatch {
public:
    explicit UploadBatch(Context& context);
    ~UploadBatch();
    UploadBatch(const UploadBatch&) = delete;
    UploadBatch& operator=(const UploadBatch&) = delete;

    void buffer(const Buffer& buffer, std::span<const std::byte> data, VkDeviceSize offset = 0);
    // Mip 0 of every layer (tightly packed, layer after layer); the image goes from UNDEFINED
    // to `final_layout`.
    void image(const Image& image, std::span<const std::byte> data, VkImageLayout final_layout);

    void record(VkCommandBuffer cmd);
    void submit_and_wait();
    void release();
    // Copies added and not yet recorded.
    size_t pending() const { return copies_.size(); }
    // Staging bytes held (recorded or not) until release().
    VkDeviceSize staging_bytes() const { return staging_bytes_; }

private:
    Context& context_;
    std::vector<std::unique_ptr<Buffer>> staging_;
    std::vector<std::function<void(VkCommandBuffer)>> copies_;
    VkDeviceSize staging_bytes_ = 0;
};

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
