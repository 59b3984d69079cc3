#include "engine/platform/swapchain.hpp"

#include <algorithm>

#include "engine/util/error.hpp"
#include "engine/vk/check.hpp"
#include "engine/vk/context.hpp"

namespace eng::platform {

Swapchain::Swapchain(vk::Context& context, VkExtent2D extent, uint32_t slots, bool vsync)
    : context_(context), vsync_(vsync) {
    if (context.surface() == VK_NULL_HANDLE) {
        fail("a swapchain needs a windowed Context (ContextDesc::create_surface)");
    }
    VkSemaphoreCreateInfo info{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    acquired_.resize(std::max(slots, 1u));
    for (auto& s : acquired_) {
        ENG_VK_CHECK(vkCreateSemaphore(context.device(), &info, nullptr, &s));
        context.name(s, "swapchain acquired");
    }
    create(extent);
}

Swapchain::~Swapchain() {
    VkDevice device = context_.device();
    vkDeviceWaitIdle(device);
    destroy_views();
    for (VkSemaphore s : acquired_) vkDestroySemaphore(device, s, nullptr);
    for (VkSemaphore s : presented_) vkDestroySemaphore(device, s, nullptr);
    if (swapchain_) vkDestroySwapchainKHR(device, swapchain_, nullptr);
}

void Swapchain::destroy_views() {
    for (VkImageView v : views_) vkDestroyImageView(context_.device(), v, nullptr);
    views_.clear();
}

void Swapchain::create(VkExtent2D wanted) {
    VkPhysicalDevice physical = context_.physical_device();
    VkSurfaceKHR surface = context_.surface();
    VkSurfaceCapabilitiesKHR caps;
    ENG_VK_CHECK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(physical, surface, &caps));

    uint32_t count = 0;
    vkGetPhysicalDeviceSurfaceFormatsKHR(physical, surface, &count, nullptr);
    std::vector<VkSurfaceFormatKHR> formats(count);
    vkGetPhysicalDeviceSurfaceFormatsKHR(physical, surface, &count, formats.data());
    if (formats.empty()) fail("the window surface offers no formats");
    // An sRGB format makes the hardware encode: the tone-map pass writes linear values.
    VkSurfaceFormatKHR chosen = formats[0];
    for (const auto& f : formats) {
        if ((f.format == VK_FORMAT_B8G8R8A8_SRGB || f.format == VK_FORMAT_R8G8B8A8_SRGB) &&
            f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR) {
            chosen = f;
            break;
        }
    }
    vkGetPhysicalDeviceSurfacePresentModesKHR(physical, surface, &count, nullptr);
    std::vector<VkPresentModeKHR> modes(count);
    vkGetPhysicalDeviceSurfacePresentModesKHR(physical, surface, &count, modes.data());
    VkPresentModeKHR mode = VK_PRESENT_MODE_FIFO_KHR;  // always available
    if (!vsync_) {
        for (VkPresentModeKHR m : modes) {
            if (m == VK_PRESENT_MODE_MAILBOX_KHR || m == VK_PRESENT_MODE_IMMEDIATE_KHR) mode = m;
        }
    }

    VkExtent2D extent = caps.currentExtent;
    if (extent.width == UINT32_MAX) {
        extent.width =
            std::clamp(wanted.width, caps.minImageExtent.width, caps.maxImageExtent.width);
        extent.height =
            std::clamp(wanted.height, caps.minImageExtent.height, caps.maxImageExtent.height);
    }
    uint32_t image_count = caps.minImageCount + 1;
    if (caps.maxImageCount) image_count = std::min(image_count, caps.maxImageCount);

    VkSwapchainCreateInfoKHR info{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
    info.surface = surface;
    info.minImageCount = image_count;
    info.imageFormat = chosen.format;
    info.imageColorSpace = chosen.colorSpace;
    info.imageExtent = extent;
    info.imageArrayLayers = 1;
    // Transfer source: screenshots of what was presented.
    info.imageUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT |
                      (caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
    usage_ = info.imageUsage;
    info.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
    info.preTransform = caps.currentTransform;
    info.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
    info.presentMode = mode;
    info.clipped = VK_TRUE;
    info.oldSwapchain = swapchain_;
    VkSwapchainKHR created = VK_NULL_HANDLE;
    ENG_VK_CHECK(vkCreateSwapchainKHR(context_.device(), &info, nullptr, &created));
    if (swapchain_) vkDestroySwapchainKHR(context_.device(), swapchain_, nullptr);
    swapchain_ = created;
    context_.name(swapchain_, "swapchain");
    format_ = chosen.format;
    extent_ = extent;

    vkGetSwapchainImagesKHR(context_.device(), swapchain_, &count, nullptr);
    images_.resize(count);
    vkGetSwapchainImagesKHR(context_.device(), swapchain_, &count, images_.data());
    destroy_views();
    for (uint32_t i = 0; i < count; ++i) {
        context_.name(images_[i], fmt::format("swapchain image {}", i));
        VkImageViewCreateInfo view{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
        view.image = images_[i];
        view.viewType = VK_IMAGE_VIEW_TYPE_2D;
        view.format = format_;
        view.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        VkImageView v = VK_NULL_HANDLE;
        ENG_VK_CHECK(vkCreateImageView(context_.device(), &view, nullptr, &v));
        context_.name(v, fmt::format("swapchain view {}", i));
        views_.push_back(v);
    }
    VkSemaphoreCreateInfo sem{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    while (presented_.size() < count) {
        VkSemaphore s = VK_NULL_HANDLE;
        ENG_VK_CHECK(vkCreateSemaphore(context_.device(), &sem, nullptr, &s));
        context_.name(s, "swapchain presented");
        presented_.push_back(s);
    }
}

void Swapchain::recreate(VkExtent2D extent) {
    vkDeviceWaitIdle(context_.device());
    create(extent);
    ++recreations_;
}

std::optional<SwapchainImage> Swapchain::acquire(uint64_t frame, VkExtent2D window_extent) {
    VkSemaphore acquired = acquired_[frame % acquired_.size()];
    uint32_t index = 0;
    const VkResult r = vkAcquireNextImageKHR(context_.device(), swapchain_, UINT64_MAX, acquired,
                                             VK_NULL_HANDLE, &index);
    if (r == VK_ERROR_OUT_OF_DATE_KHR) {
        recreate(window_extent);
        return std::nullopt;
    }
    if (r != VK_SUBOPTIMAL_KHR) ENG_VK_CHECK(r);
    return SwapchainImage{index,   images_[index], views_[index],    format_,
                          extent_, acquired,       presented_[index]};
}

bool Swapchain::present(const SwapchainImage& image, VkExtent2D window_extent) {
    VkPresentInfoKHR info{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
    info.waitSemaphoreCount = 1;
    info.pWaitSemaphores = &image.presented;
    info.swapchainCount = 1;
    info.pSwapchains = &swapchain_;
    info.pImageIndices = &image.index;
    VkResult r = VK_SUCCESS;
    {
        const auto queue_lock = context_.lock_queue();
        r = vkQueuePresentKHR(context_.queue(), &info);
    }
    const bool resized =
        window_extent.width != extent_.width || window_extent.height != extent_.height;
    if (r == VK_ERROR_OUT_OF_DATE_KHR || r == VK_SUBOPTIMAL_KHR || resized) {
        recreate(window_extent);
        return false;
    }
    ENG_VK_CHECK(r);
    return true;
}

rg::ImportedImage Swapchain::import_desc(const SwapchainImage& image) const {
    rg::ImportedImage imp;
    imp.image = image.image;
    imp.view = image.view;
    imp.info = rg::ImageInfo::image_2d(image.format, image.extent.width, image.extent.height);
    imp.usage = usage_;
    imp.initial = {VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                   VK_ACCESS_2_NONE};
    imp.final = rg::ResourceState{VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_PIPELINE_STAGE_2_NONE,
                                  VK_ACCESS_2_NONE};
    return imp;
}

}  // namespace eng::platform
