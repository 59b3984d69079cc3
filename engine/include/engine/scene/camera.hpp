#pragma once
// Camera matrices for Vulkan (clip y down, depth 0..1) and a fly camera for interactive mode.
#include "engine/util/glm.hpp"

#include "engine/scene/scene.hpp"

namespace eng::scene {

struct CameraMatrices {
    glm::mat4 view{1.0f};
    glm::mat4 proj{1.0f};
    glm::mat4 view_proj{1.0f};
    glm::mat4 inv_view_proj{1.0f};
    glm::vec3 position{0.0f};
    glm::vec3 forward{0.0f, 0.0f, -1.0f};
    float vertical_fov = 0.8f;
    float aspect = 1.0f;
    float znear = 0.05f;
    float zfar = 100.0f;
};

// `aspect` is used when the camera's own is 0.
CameraMatrices camera_matrices(const Camera& camera, float aspect);

// A camera the scene does not provide: outside the bounds' -Z side looking at their centre.
Camera default_camera(const Bounds& bounds);

// WASD + mouse-look camera state (yaw around +Y, pitch).
struct FlyCamera {
    glm::vec3 position{0.0f};
    float yaw = 0.0f;    // radians, 0 looks along -Z
    float pitch = 0.0f;  // radians
    float speed = 2.0f;  // metres per second

    static FlyCamera from(const Camera& camera);
    void apply_to(Camera& camera) const;
    glm::vec3 forward() const;
    // Moves by the given local axes (x right, y up, z forward), scaled by speed * dt.
    void move(glm::vec3 local, float dt);
    void look(glm::vec2 delta_pixels, float radians_per_pixel = 0.003f);
};

// Direction of travel of a sun given elevation above the horizon and azimuth around +Y (radians).
glm::vec3 sun_direction(float elevation, float azimuth);

}  // namespace eng::scene
