#pragma once
// C++ side of shaders/include/direct/frame.glsl (std140: only vec4/mat4 members, so GLM's packing
// matches). Change both together.
#include "engine/util/glm.hpp"

namespace direct {

inline constexpr int kMaxCascades = 8;

struct FrameUniforms {
    glm::mat4 view_proj{1.0f};
    glm::mat4 inv_view_proj{1.0f};
    glm::vec4 camera_position{0.0f};
    glm::vec4 camera_forward{0.0f};
    glm::vec4 to_sun{0.0f};
    glm::vec4 sun_irradiance{0.0f};
    glm::vec4 shadow_params{0.0f};
    glm::vec4 cascade_far[2]{};
    glm::vec4 cascade_texel[2]{};
    glm::mat4 cascade_view_proj[kMaxCascades]{};
    glm::uvec4 resolution{0u};
    glm::vec4 tonemap{1.0f, 2.0f, 0.0f, 0.0f};
};
static_assert(sizeof(FrameUniforms) == 64 * 2 + 16 * 9 + 64 * kMaxCascades + 16 * 2);

}  // namespace direct
