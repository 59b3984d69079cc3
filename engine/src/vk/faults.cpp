#include "engine/vk/faults.hpp"

#include <charconv>
#include <cstdlib>
#include <string_view>

#include "engine/vk/check.hpp"

namespace eng::vk {

void DeviceFaults::inject(Fault fault, uint32_t skip) {
    std::lock_guard lock(mutex_);
    armed_[static_cast<int>(fault)] = {true, skip};
}

void DeviceFaults::inject_from_environment() {
    const char* value = std::getenv("ENGINE_INJECT_FAULT");
    if (!value || !*value) return;
    const std::string_view text(value);
    const size_t colon = text.find(':');
    const std::string_view name = text.substr(0, colon);
    uint32_t skip = 0;
    if (colon != std::string_view::npos) {
        const std::string_view number = text.substr(colon + 1);
        const auto [end, ec] = std::from_chars(number.data(), number.data() + number.size(), skip);
        if (ec != std::errc() || end != number.data() + number.size()) {
            fail("ENGINE_INJECT_FAULT='{}': after the colon comes a count of calls to let pass",
                 text);
        }
    }
    if (name == "device-lost") {
        inject(Fault::DeviceLost, skip);
    } else if (name == "out-of-memory") {
        inject(Fault::OutOfDeviceMemory, skip);
    } else {
        fail("ENGINE_INJECT_FAULT='{}' is not device-lost[:N] or out-of-memory[:N]", text);
    }
}

VkResult DeviceFaults::take(Fault fault) {
    std::lock_guard lock(mutex_);
    Armed& a = armed_[static_cast<int>(fault)];
    if (!a.armed) return VK_SUCCESS;
    if (a.skip > 0) {
        --a.skip;
        return VK_SUCCESS;
    }
    a.armed = false;
    return fault == Fault::DeviceLost ? VK_ERROR_DEVICE_LOST : VK_ERROR_OUT_OF_DEVICE_MEMORY;
}

void throw_device_lost(const std::string& where) {
    throw VulkanError(
        VK_ERROR_DEVICE_LOST,
        fmt::format("the GPU device was lost ({}: VK_ERROR_DEVICE_LOST): the driver reset the "
                    "device or the GPU faulted, and the work in flight is gone. Nothing more can "
                    "run on this Vulkan device: a host recreates its device and the engine's "
                    "Context; a program exits. If it recurs, try smaller settings (resolution, "
                    "--grid, --rsm, --propagations) or another driver.",
                    where));
}

}  // namespace eng::vk
