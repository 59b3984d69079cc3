#include "engine/vk/transfer.hpp"

#include <cstring>

#include "engine/util/error.hpp"
#include "engine/vk/context.hpp"
#include "engine/vk/resources.hpp"

namespace eng::vk {
namespace {

VkDeviceSize image_bytes(const Image& image) {
    const ImageDesc& d = image.desc();
    const uint32_t texel = format_texel_size(d.format);
    if (texel == 0)
        fail("image '{}': format {} cannot be staged", d.name, static_cast<int>(d.format));
    return VkDeviceSize(texel) * d.extent.width * d.extent.height * d.extent.depth * d.array_layers;
}

VkBufferImageCopy full_copy(const Image& image) {
    VkBufferImageCopy region{};
    region.imageSubresource = {aspect_of(image.format()), 0, 0, image.desc().array_layers};
    region.imageExtent = image.extent();
    return region;
}

}  // namespace

namespace {

void handle_barrier(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect,
                    VkImageLayout from, VkImageLayout to, VkPipelineStageFlags2 src_stage,
                    VkAccessFlags2 src_access, VkPipelineStageFlags2 dst_stage,
                    VkAccessFlags2 dst_access) {
    VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
    b.srcStageMask = src_stage;
    b.srcAccessMask = src_access;
    b.dstStageMask = dst_stage;
    b.dstAccessMask = dst_access;
    b.oldLayout = from;
    b.newLayout = to;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = image;
    b.subresourceRange = {aspect, 0, VK_REMAINING_MIP_LEVELS, 0, VK_REMAINING_ARRAY_LAYERS};
    VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.imageMemoryBarrierCount = 1;
    dep.pImageMemoryBarriers = &b;
    vkCmdPipelineBarrier2(cmd, &dep);
}

}  // namespace

void image_barrier(VkCommandBuffer cmd, const Image& image, VkImageLayout from, VkImageLayout to,
                   VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access,
                   VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access) {
    handle_barrier(cmd, image.handle(), aspect_of(image.format()), from, to, src_stage, src_access,
                   dst_stage, dst_access);
}

UploadBatch::UploadBatch(Context& context) : context_(context) {}
UploadBatch::~UploadBatch() = default;

void UploadBatch::buffer(const Buffer& buffer, std::span<const std::byte> data,
                         VkDeviceSize offset) {
    if (offset + data.size() > buffer.size()) {
        fail("upload of {} bytes at offset {} overflows buffer '{}' of {} bytes", data.size(),
             offset, buffer.desc().name, buffer.size());
    }
    if (data.empty()) return;
    auto staging = std::make_unique<Buffer>(
        context_, BufferDesc{data.size(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUsage::Upload,
                             buffer.desc().name + " staging"});
    std::memcpy(staging->mapped(), data.data(), data.size());
    staging->flush();
    const VkBuffer src = staging->handle(), dst = buffer.handle();
    const VkDeviceSize size = data.size();
    copies_.push_back([src, dst, offset, size](VkCommandBuffer cmd) {
        VkBufferCopy region{0, offset, size};
        vkCmdCopyBuffer(cmd, src, dst, 1, &region);
        VkMemoryBarrier2 b{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
        b.srcStageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
        b.srcAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT;
        b.dstStageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
        b.dstAccessMask = VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT;
        VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
        dep.memoryBarrierCount = 1;
        dep.pMemoryBarriers = &b;
        vkCmdPipelineBarrier2(cmd, &dep);
    });
    staging_bytes_ += size;
    staging_.push_back(std::move(staging));
}

void UploadBatch::image(const Image& image, std::span<const std::byte> data,
                        VkImageLayout final_layout) {
    const VkDeviceSize bytes = image_bytes(image);
    if (data.size() != bytes) {
        fail("upload to image '{}': got {} bytes, the image's mip 0 holds {}", image.desc().name,
             data.size(), bytes);
    }
    auto staging = std::make_unique<Buffer>(
        context_, BufferDesc{bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUsage::Upload,
                             image.desc().name + " staging"});
    std::memcpy(staging->mapped(), data.data(), data.size());
    staging->flush();
    // Handles, not the Image: it may move (into a vector) before the copy is recorded.
    const VkBuffer src = staging->handle();
    const VkImage dst = image.handle();
    const VkImageAspectFlags aspect = aspect_of(image.format());
    const VkBufferImageCopy region = full_copy(image);
    copies_.push_back([src, dst, aspect, region, final_layout](VkCommandBuffer cmd) {
        handle_barrier(cmd, dst, aspect, VK_IMAGE_LAYOUT_UNDEFINED,
                       VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_NONE,
                       VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_COPY_BIT,
                       VK_ACCESS_2_TRANSFER_WRITE_BIT);
        vkCmdCopyBufferToImage(cmd, src, dst, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
        handle_barrier(cmd, dst, aspect, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, final_layout,
                       VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                       VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                       VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT);
    });
    staging_bytes_ += bytes;
    staging_.push_back(std::move(staging));
}

void UploadBatch::record(VkCommandBuffer cmd) {
    for (const auto& copy : copies_) copy(cmd);
    copies_.clear();
}

void UploadBatch::submit_and_wait() {
    if (copies_.empty()) return;
    context_.immediate([&](VkCommandBuffer cmd) { record(cmd); });
    release();
}

void UploadBatch::release() {
    if (!copies_.empty()) {
        fail("UploadBatch::release(): {} uploads were never recorded; record() them first",
             copies_.size());
    }
    staging_.clear();
    staging_bytes_ = 0;
}

void upload_buffer(Context& context, const Buffer& buffer, std::span<const std::byte> data,
                   VkDeviceSize offset) {
    if (buffer.mapped() && offset + data.size() <= buffer.size()) {
        std::memcpy(static_cast<char*>(buffer.mapped()) + offset, data.data(), data.size());
        buffer.flush();
        return;
    }
    UploadBatch batch(context);
    batch.buffer(buffer, data, offset);
    batch.submit_and_wait();
}

std::vector<std::byte> read_buffer(Context& context, const Buffer& buffer) {
    std::vector<std::byte> out(buffer.size());
    if (buffer.mapped()) {
        context.wait_idle();
        buffer.invalidate();
        std::memcpy(out.data(), buffer.mapped(), out.size());
        return out;
    }
    Buffer staging(context, {buffer.size(), VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUsage::Readback,
                             buffer.desc().name + " readback"});
    context.immediate([&](VkCommandBuffer cmd) {
        VkMemoryBarrier2 b{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
        b.srcStageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
        b.srcAccessMask = VK_ACCESS_2_MEMORY_WRITE_BIT;
        b.dstStageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
        b.dstAccessMask = VK_ACCESS_2_TRANSFER_READ_BIT;
        VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
        dep.memoryBarrierCount = 1;
        dep.pMemoryBarriers = &b;
        vkCmdPipelineBarrier2(cmd, &dep);
        VkBufferCopy region{0, 0, buffer.size()};
        vkCmdCopyBuffer(cmd, buffer.handle(), staging.handle(), 1, &region);
        b.srcStageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
        b.srcAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT;
        b.dstStageMask = VK_PIPELINE_STAGE_2_HOST_BIT;
        b.dstAccessMask = VK_ACCESS_2_HOST_READ_BIT;
        vkCmdPipelineBarrier2(cmd, &dep);
    });
    staging.invalidate();
    std::memcpy(out.data(), staging.mapped(), out.size());
    return out;
}

void upload_image(Context& context, const Image& image, std::span<const std::byte> data,
                  VkImageLayout final_layout) {
    UploadBatch batch(context);
    batch.image(image, data, final_layout);
    batch.submit_and_wait();
}

std::vector<std::byte> read_image(Context& context, const Image& image, VkImageLayout layout) {
    const VkDeviceSize bytes = image_bytes(image);
    Buffer staging(context, {bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUsage::Readback,
                             image.desc().name + " readback"});
    context.immediate([&](VkCommandBuffer cmd) {
        image_barrier(cmd, image, layout, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                      VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
        VkBufferImageCopy region = full_copy(image);
        vkCmdCopyImageToBuffer(cmd, image.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                               staging.handle(), 1, &region);
        image_barrier(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, layout,
                      VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_NONE,
                      VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                      VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT);
        VkMemoryBarrier2 host{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
        host.srcStageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
        host.srcAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT;
        host.dstStageMask = VK_PIPELINE_STAGE_2_HOST_BIT;
        host.dstAccessMask = VK_ACCESS_2_HOST_READ_BIT;
        VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
        dep.memoryBarrierCount = 1;
        dep.pMemoryBarriers = &host;
        vkCmdPipelineBarrier2(cmd, &dep);
    });
    staging.invalidate();
    std::vector<std::byte> out(bytes);
    std::memcpy(out.data(), staging.mapped(), bytes);
    return out;
}

}  // namespace eng::vk
