#pragma once
// What the device can do at best, measured with the render graph's own timestamps: a compute
// copy and a transfer copy of a large buffer (bandwidth), and independent FMA chains (arithmetic).
#include <cstddef>
#include <span>

#include "engine/vk/shaders.hpp"

namespace eng::vk {
class PipelineCache;
}  // namespace eng::vk

namespace bench {

// The benchmark's own SPIR-V (shaders/bench/), embedded in it; probe_device registers it.
std::span<const eng::vk::EmbeddedShader> embedded_shaders();

struct DeviceLimits {
    double compute_copy_gbps = 0;  // bytes read + written per second / 1e9
    double transfer_copy_gbps = 0;
    double alu_gflops = 0;
    size_t bytes = 0;  // buffer size used
};

DeviceLimits probe_device(eng::vk::Context& context, eng::vk::PipelineCache& pipelines,
                          size_t bytes, int repeats);

}  // namespace bench
