#pragma once
// The swapchain of a windowed Context. Each frame: acquire() an image, import it into the graph
// (import_desc), submit the graph waiting on `acquired` and signalling `presented`, present().
// Out-of-date or suboptimal swapchains (window resized) are recreated; acquire() then returns
// nullopt once so the caller rebuilds size-dependent state and skips that frame.
#include <vulkan/vulkan.h>

#include <optional>
#include <vector>

#include "engine/graph/resources.hpp"

namespace eng::vk {
class Context;
}

namespace eng::platform {

struct SwapchainImage {
    uint32_t index = 0;
    VkImage image = VK_NULL_HANDLE;
    VkImageView view = VK_NULL_HANDLE;
    VkFormat format = VK_FORMAT_UNDEFINED;
    VkExtent2D extent{};
    VkSemaphore acquired = VK_NULL_HANDLE;   // signalled when the image may be written
    VkSemaphore presented = VK_NULL_HANDLE;  // signal it when rendering is done
};

class Swapchain {
public:
    // `slots`: how many frames may be in flight (the executor's frames_in_flight).
    Swapchain(vk::Context& context, VkExtent2D extent, uint32_t slots = 2, bool vsync = true);
    ~Swapchain();
    Swapchain(const Swapchain&) = delete;
    Swapchain& operator=(const Swapchain&) = delete;

    // `frame` counts submitted frames; the caller must have waited for the frame that last used
    // this slot (GraphExecutor::wait_for_slot) so its acquire semaphore is free again.
    std::optional<SwapchainImage> acquire(uint64_t frame, VkExtent2D window_extent);
    // Returns false when the swapchain was recreated.
    bool present(const SwapchainImage& image, VkExtent2D window_extent);
    void recreate(VkExtent2D extent);

    // How the graph sees the image: contents undefined, written after the acquire semaphore's
    // wait at colour output, left for presentation.
    rg::ImportedImage import_desc(const SwapchainImage& image) const;

    VkFormat format() const { return format_; }
    VkExtent2D extent() const { return extent_; }
    uint32_t image_count() const { return static_cast<uint32_t>(images_.size()); }
    uint32_t recreations() const { return recreations_; }

private:
    void create(VkExtent2D extent);
    void destroy_views();

    vk::Context& context_;
    bool vsync_;
    VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
    VkFormat format_ = VK_FORMAT_UNDEFINED;
    VkExtent2D extent_{};
    std::vector<VkImage> images_;
    std::vector<VkImageView> views_;
    std::vector<VkSemaphore> acquired_;   // per slot
    std::vector<VkSemaphore> presented_;  // per image
    uint32_t recreations_ = 0;
    VkImageUsageFlags usage_ = 0;
};

}  // namespace eng::platform
