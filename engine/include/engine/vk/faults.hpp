#pragma once
// Device faults. A lost device (VK_ERROR_DEVICE_LOST: a driver reset, a GPU crash) or exhausted
// device memory during a frame must end in an error that says what happened and a clean exit:
// no hang, no exception out of a destructor, no Vulkan call that waits on a device that is gone.
//
// The Context keeps the state (Context::faults()): once a submission or a wait has seen the
// device lost, or a frame has not finished within the executor's GPU timeout, lost() is true;
// nothing more is submitted, and destructors stop waiting for the GPU.
//
// Vulkan offers no way to cause either fault on demand, so they can be injected: the submission
// and memory-allocation paths ask take() first. Tests call inject(); programs take
// ENGINE_INJECT_FAULT from the environment when their Context is created:
//   ENGINE_INJECT_FAULT=device-lost[:N]     the (N+1)-th frame submission reports the device lost
//   ENGINE_INJECT_FAULT=out-of-memory[:N]   the (N+1)-th memory allocation fails as if its block
//                                           could not be allocated
#include <vulkan/vulkan.h>

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>

namespace eng::vk {

enum class Fault { DeviceLost, OutOfDeviceMemory };

class DeviceFaults {
public:
    // Arms `fault` once: the `skip` + 1-th call where it can show (a frame's queue submission;
    // a resource's memory allocation) fails with its VkResult (VK_ERROR_DEVICE_LOST,
    // VK_ERROR_OUT_OF_DEVICE_MEMORY) instead of reaching the driver.
    void inject(Fault fault, uint32_t skip = 0);
    // Reads ENGINE_INJECT_FAULT (see above); anything else in it is an eng::Error naming it.
    void inject_from_environment();
    // Where `fault` can show: VK_SUCCESS, or the injected result (which is then spent).
    VkResult take(Fault fault);

    bool lost() const { return lost_.load(); }
    void mark_lost() { lost_.store(true); }

private:
    struct Armed {
        bool armed = false;
        uint32_t skip = 0;
    };
    std::mutex mutex_;
    Armed armed_[2];
    std::atomic<bool> lost_{false};
};

// The error for a lost device seen at `call` (the message says what is lost and what to do).
[[noreturn]] void throw_device_lost(const std::string& where);

}  // namespace eng::vk
