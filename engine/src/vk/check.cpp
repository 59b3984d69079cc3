#include "engine/vk/check.hpp"

namespace eng::vk {

const char* result_name(VkResult result) {
    switch (result) {
#define ENG_RESULT(r) \
    case r:           \
        return #r;
        ENG_RESULT(VK_SUCCESS)
        ENG_RESULT(VK_NOT_READY)
        ENG_RESULT(VK_TIMEOUT)
        ENG_RESULT(VK_EVENT_SET)
        ENG_RESULT(VK_EVENT_RESET)
        ENG_RESULT(VK_INCOMPLETE)
        ENG_RESULT(VK_ERROR_OUT_OF_HOST_MEMORY)
        ENG_RESULT(VK_ERROR_OUT_OF_DEVICE_MEMORY)
        ENG_RESULT(VK_ERROR_INITIALIZATION_FAILED)
        ENG_RESULT(VK_ERROR_DEVICE_LOST)
        ENG_RESULT(VK_ERROR_MEMORY_MAP_FAILED)
        ENG_RESULT(VK_ERROR_LAYER_NOT_PRESENT)
        ENG_RESULT(VK_ERROR_EXTENSION_NOT_PRESENT)
        ENG_RESULT(VK_ERROR_FEATURE_NOT_PRESENT)
        ENG_RESULT(VK_ERROR_INCOMPATIBLE_DRIVER)
        ENG_RESULT(VK_ERROR_TOO_MANY_OBJECTS)
        ENG_RESULT(VK_ERROR_FORMAT_NOT_SUPPORTED)
        ENG_RESULT(VK_ERROR_FRAGMENTED_POOL)
        ENG_RESULT(VK_ERROR_OUT_OF_POOL_MEMORY)
        ENG_RESULT(VK_ERROR_SURFACE_LOST_KHR)
        ENG_RESULT(VK_ERROR_NATIVE_WINDOW_IN_USE_KHR)
        ENG_RESULT(VK_SUBOPTIMAL_KHR)
        ENG_RESULT(VK_ERROR_OUT_OF_DATE_KHR)
#undef ENG_RESULT
        default:
            return "VK_RESULT_UNKNOWN";
    }
}

void check(VkResult result, const char* call, std::string_view object) {
    if (result >= 0) return;
    std::string message =
        fmt::format("{} failed with {} ({})", call, result_name(result), static_cast<int>(result));
    if (!object.empty()) message += fmt::format(" for '{}'", object);
    throw VulkanError(result, std::move(message));
}

}  // namespace eng::vk
