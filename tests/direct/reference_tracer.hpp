#pragma once
// An independent CPU reference for direct sunlight: per pixel centre, a ray through the same
// camera model as the renderer, the nearest triangle by brute force, a shadow ray towards the sun,
// and radiance = albedo / pi * irradiance * max(0, n.l) * visibility (Lambert; the test scenes'
// materials are fully rough). Slow and simple on purpose: it is the oracle for the rasterizer.
#include "engine/image/image.hpp"
#include "engine/scene/camera.hpp"
#include "engine/scene/scene.hpp"

namespace eng::test {

struct TraceHit {
    bool hit = false;
    float t = 0;
    glm::vec3 position{0.0f};
    glm::vec3 normal{0.0f};  // facing the ray origin
    uint32_t material = 0;
};

class ReferenceTracer {
public:
    explicit ReferenceTracer(const scene::Scene& scene);
    TraceHit trace(glm::vec3 origin, glm::vec3 direction, float t_max = 1e30f) const;
    bool visible_to_sun(glm::vec3 point, glm::vec3 normal, glm::vec3 to_sun) const;
    // Direct radiance image as the renderer's camera sees it (black background).
    img::Image direct(const scene::Camera& camera, const scene::DirectionalLight& sun,
                      uint32_t width, uint32_t height) const;
    // The world ray through a pixel centre.
    void pixel_ray(const scene::CameraMatrices& m, uint32_t x, uint32_t y, uint32_t width,
                   uint32_t height, glm::vec3& origin, glm::vec3& direction) const;

private:
    struct Triangle {
        glm::vec3 a, e1, e2, normal;
        uint32_t material;
    };
    const scene::Scene& scene_;
    std::vector<Triangle> triangles_;
    float epsilon_;
};

}  // namespace eng::test
