#pragma once
#include <vulkan/vulkan.h>

#include <string>
#include <string_view>

#include "engine/util/error.hpp"

namespace eng::vk {

class VulkanError : public Error {
public:
    VulkanError(VkResult result, std::string message)
        : Error(std::move(message)), result_(result) {}
    VkResult result() const { return result_; }

private:
    VkResult result_;
};

const char* result_name(VkResult result);

// Throws VulkanError naming the call, the result and (when given) the object it concerned.
void check(VkResult result, const char* call, std::string_view object = {});

}  // namespace eng::vk

#define ENG_VK_CHECK(call) ::eng::vk::check((call), #call)
#define ENG_VK_CHECK_NAMED(call, object) ::eng::vk::check((call), #call, (object))
