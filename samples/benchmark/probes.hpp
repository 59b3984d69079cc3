#pragma once
// What the device can do at best, measured with the render graph's own timestamps: a compute
// copy and a transfer copy of a large buffer (bandwidth), and independent FMA chains (arithmetic).
#include <cstddef>

namespace eng::vk {
class Context;
class PipelineCache;
}  // namespace eng::vk

namespace bench {

struct DeviceLimits {
    double compute_copy_gbps = 0;  // bytes read + written per second / 1e9
    double transfer_copy_gbps = 0;
    double alu_gflops = 0;
    size_t bytes = 0;  // buffer size used
};

DeviceLimits probe_device(eng::vk::Context& context, eng::vk::PipelineCache& pipelines,
                          size_t bytes, int repeats);

}  // namespace bench
