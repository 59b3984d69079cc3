#pragma once
// The engine's two kinds of error (STYLE.md §11):
//  - eng::Error: misuse of an API or bad input. The message names the object (node, resource, file)
//    and says how to fix it.
//  - eng::vk::VulkanError (vk/check.hpp): a Vulkan call failed; the message has the call, the
//    VkResult and the object involved.
#include <fmt/format.h>

#include <stdexcept>
#include <string>

namespace eng {

class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

template <typename... Args>
[[noreturn]] void fail(fmt::format_string<Args...> format, Args&&... args) {
    throw Error(fmt::format(format, std::forward<Args>(args)...));
}

}  // namespace eng
