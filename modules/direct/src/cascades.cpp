#include "direct/cascades.hpp"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

#include "engine/util/error.hpp"

namespace direct {

void validate(const ShadowSettings& s) {
    if (s.cascades == 0 || s.cascades > 8) {
        eng::fail("shadow cascades = {}: choose 1 to 8", s.cascades);
    }
    if (s.resolution < 16 || s.resolution > 8192) {
        eng::fail("shadow resolution = {}: choose 16 to 8192 texels", s.resolution);
    }
    if (!(s.split_lambda >= 0.0f && s.split_lambda <= 1.0f)) {
        eng::fail("shadow split lambda = {}: choose 0 to 1", s.split_lambda);
    }
}

std::vector<Cascade> compute_cascades(const eng::scene::CameraMatrices& camera,
                                      glm::vec3 light_direction, const eng::scene::Bounds& scene,
                                      const ShadowSettings& settings) {
    validate(settings);
    const glm::vec3 l = glm::normalize(light_direction);
    const float scene_radius = std::max(glm::length(scene.size()) * 0.5f, 1e-3f);
    const float near = camera.znear;
    float far =
        settings.max_distance > 0.0f ? settings.max_distance : glm::length(scene.size()) * 1.2f;
    far = std::clamp(far, near * 2.0f, camera.zfar);

    const float tan_y = std::tan(camera.vertical_fov * 0.5f);
    const float tan_x = tan_y * camera.aspect;
    // A light basis that does not depend on the camera.
    const glm::vec3 up = std::abs(l.y) > 0.99f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    const glm::mat4 light_view = glm::lookAt(glm::vec3(0.0f), l, up);

    std::vector<Cascade> out;
    float split_near = near;
    for (uint32_t i = 0; i < settings.cascades; ++i) {
        const float t = float(i + 1) / float(settings.cascades);
        const float log_split = near * std::pow(far / near, t);
        const float uniform_split = near + (far - near) * t;
        const float split_far =
            settings.split_lambda * log_split + (1.0f - settings.split_lambda) * uniform_split;

        // Bounding sphere of the slice, centred on the view axis: its radius depends only on the
        // projection and the split depths, never on where the camera looks.
        const float a = split_near, b = split_far;
        const float k2 = tan_x * tan_x + tan_y * tan_y;
        // Centre at depth z minimising the larger of the distances to the near and far corners.
        float z = 0.5f * (a + b) * (1.0f + k2);
        z = std::min(z, b);
        const float r_near = std::sqrt((z - a) * (z - a) + a * a * k2);
        const float r_far = std::sqrt((b - z) * (b - z) + b * b * k2);
        float radius = std::max(r_near, r_far);
        radius = std::ceil(radius * 16.0f) / 16.0f;  // quantised: no size jitter from float noise

        const glm::vec3 centre_world = camera.position + camera.forward * z;
        // Snap the centre to the shadow texel grid, in light space.
        const float texel = 2.0f * radius / float(settings.resolution);
        glm::vec3 c = glm::vec3(light_view * glm::vec4(centre_world, 1.0f));
        c.x = std::floor(c.x / texel) * texel;
        c.y = std::floor(c.y / texel) * texel;
        // Depth range: everything of the scene that can cast into the sphere, along the light.
        const glm::vec3 scene_c = glm::vec3(light_view * glm::vec4(scene.center(), 1.0f));
        const float z_max = std::max(c.z + radius, scene_c.z + scene_radius);
        const float z_min = std::min(c.z - radius, scene_c.z - scene_radius);
        // Light space looks down -Z: visible depths are -z.
        glm::mat4 proj =
            glm::orthoRH_ZO(c.x - radius, c.x + radius, c.y - radius, c.y + radius, -z_max, -z_min);
        Cascade cascade;
        cascade.view_proj = proj * light_view;
        cascade.near_depth = split_near;
        cascade.far_depth = split_far;
        cascade.texel_world = texel;
        cascade.center = glm::vec3(glm::inverse(light_view) * glm::vec4(c, 1.0f));
        cascade.radius = radius;
        out.push_back(cascade);
        split_near = split_far;
    }
    return out;
}

}  // namespace direct
