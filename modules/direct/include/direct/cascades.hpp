#pragma once
// Cascaded shadow maps for a directional light: split distances (practical split scheme) and one
// orthographic light view per cascade, each fitted to a bounding sphere of its slice of the view
// frustum (so its size does not change as the camera turns) and snapped to whole shadow texels
// (so shadows do not shimmer as the camera moves).
#include <vector>

#include "engine/util/glm.hpp"

#include "engine/scene/camera.hpp"

namespace direct {

struct ShadowSettings {
    uint32_t cascades = 6;  // the paper: 6 cascades of 1024^2
    uint32_t resolution = 1024;
    float max_distance = 0.0f;   // view depth covered; 0: the scene's extent (capped by zfar)
    float split_lambda = 0.75f;  // 0: uniform splits, 1: logarithmic
    float pcf_radius = 1.0f;  // texels around the centre tap (each tap is a 2x2 bilinear compare)
    float normal_offset = 1.5f;  // texels along the normal, against acne
    float depth_bias_constant = 1.25f;
    float depth_bias_slope = 1.75f;
};

struct Cascade {
    glm::mat4 view_proj{1.0f};
    float near_depth = 0.0f;  // view depth range of the slice
    float far_depth = 0.0f;
    float texel_world = 0.0f;  // world size of one shadow texel
    glm::vec3 center{0.0f};    // of the bounding sphere, after snapping
    float radius = 0.0f;
};

// Throws eng::Error for settings that make no sense (0 or > 8 cascades, resolution 0 or above
// 8192).
void validate(const ShadowSettings& settings);

std::vector<Cascade> compute_cascades(const eng::scene::CameraMatrices& camera,
                                      glm::vec3 light_direction, const eng::scene::Bounds& scene,
                                      const ShadowSettings& settings);

}  // namespace direct
