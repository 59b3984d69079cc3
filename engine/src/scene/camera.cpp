#include "engine/scene/camera.hpp"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

namespace eng::scene {

CameraMatrices camera_matrices(const Camera& camera, float aspect) {
    CameraMatrices m;
    m.position = camera.position;
    m.forward = glm::normalize(camera.forward);
    m.aspect = camera.aspect > 0.0f ? camera.aspect : aspect;
    m.vertical_fov = camera.vertical_fov;
    m.znear = camera.znear;
    m.zfar = camera.zfar;
    m.view = glm::lookAt(camera.position, camera.position + m.forward, camera.up);
    m.proj = glm::perspectiveRH_ZO(camera.vertical_fov, m.aspect, camera.znear, camera.zfar);
    m.proj[1][1] *= -1.0f;  // Vulkan clip space has y down
    m.view_proj = m.proj * m.view;
    m.inv_view_proj = glm::inverse(m.view_proj);
    return m;
}

Camera default_camera(const Bounds& bounds) {
    Camera c;
    c.name = "default";
    const glm::vec3 size = bounds.size();
    const float radius = std::max(glm::length(size) * 0.5f, 0.01f);
    c.vertical_fov = glm::radians(45.0f);
    c.position = bounds.center() + glm::vec3(0.0f, 0.0f, radius / std::tan(c.vertical_fov * 0.5f));
    c.forward = glm::vec3(0.0f, 0.0f, -1.0f);
    c.up = glm::vec3(0.0f, 1.0f, 0.0f);
    c.znear = radius * 0.01f;
    c.zfar = radius * 10.0f;
    return c;
}

FlyCamera FlyCamera::from(const Camera& camera) {
    FlyCamera f;
    f.position = camera.position;
    const glm::vec3 d = glm::normalize(camera.forward);
    f.pitch = std::asin(std::clamp(d.y, -1.0f, 1.0f));
    f.yaw = std::atan2(d.x, -d.z);
    return f;
}

glm::vec3 FlyCamera::forward() const {
    return {std::sin(yaw) * std::cos(pitch), std::sin(pitch), -std::cos(yaw) * std::cos(pitch)};
}

void FlyCamera::apply_to(Camera& camera) const {
    camera.position = position;
    camera.forward = forward();
    const glm::vec3 right = glm::normalize(glm::cross(camera.forward, glm::vec3(0, 1, 0)));
    camera.up = glm::normalize(glm::cross(right, camera.forward));
}

void FlyCamera::move(glm::vec3 local, float dt) {
    const glm::vec3 f = forward();
    const glm::vec3 right = glm::normalize(glm::cross(f, glm::vec3(0, 1, 0)));
    position += (right * local.x + glm::vec3(0, 1, 0) * local.y + f * local.z) * speed * dt;
}

void FlyCamera::look(glm::vec2 delta, float radians_per_pixel) {
    yaw += delta.x * radians_per_pixel;
    pitch = std::clamp(pitch - delta.y * radians_per_pixel, -1.5f, 1.5f);
}

glm::vec3 sun_direction(float elevation, float azimuth) {
    // Travels downwards; azimuth 0 travels towards -Z.
    return glm::normalize(glm::vec3(std::sin(azimuth) * std::cos(elevation), -std::sin(elevation),
                                    -std::cos(azimuth) * std::cos(elevation)));
}

}  // namespace eng::scene
