#include "reference_tracer.hpp"

#include <cmath>

namespace eng::test {

ReferenceTracer::ReferenceTracer(const scene::Scene& scene) : scene_(scene) {
    for (const scene::Draw& d : scene.draws) {
        for (uint32_t i = 0; i + 2 < d.index_count; i += 3) {
            const auto& v0 = scene.vertices[scene.indices[d.first_index + i]];
            const auto& v1 = scene.vertices[scene.indices[d.first_index + i + 1]];
            const auto& v2 = scene.vertices[scene.indices[d.first_index + i + 2]];
            Triangle t;
            t.a = v0.position;
            t.e1 = v1.position - v0.position;
            t.e2 = v2.position - v0.position;
            const glm::vec3 n = glm::cross(t.e1, t.e2);
            if (glm::length(n) < 1e-12f) continue;
            // The shading normal of flat geometry: the vertex normals' average.
            t.normal = glm::normalize(v0.normal + v1.normal + v2.normal);
            t.material = d.material;
            triangles_.push_back(t);
        }
    }
    epsilon_ = std::max(glm::length(scene.bounds().size()), 1e-3f) * 1e-5f;
}

TraceHit ReferenceTracer::trace(glm::vec3 o, glm::vec3 d, float t_max) const {
    TraceHit best;
    best.t = t_max;
    for (const Triangle& tri : triangles_) {
        // Moller-Trumbore, two-sided.
        const glm::vec3 p = glm::cross(d, tri.e2);
        const float det = glm::dot(tri.e1, p);
        if (std::abs(det) < 1e-14f) continue;
        const float inv = 1.0f / det;
        const glm::vec3 s = o - tri.a;
        const float u = glm::dot(s, p) * inv;
        if (u < 0.0f || u > 1.0f) continue;
        const glm::vec3 q = glm::cross(s, tri.e1);
        const float v = glm::dot(d, q) * inv;
        if (v < 0.0f || u + v > 1.0f) continue;
        const float t = glm::dot(tri.e2, q) * inv;
        if (t > epsilon_ && t < best.t) {
            best.hit = true;
            best.t = t;
            best.material = tri.material;
            best.normal = glm::dot(tri.normal, d) > 0.0f ? -tri.normal : tri.normal;
        }
    }
    if (best.hit) best.position = o + d * best.t;
    return best;
}

bool ReferenceTracer::visible_to_sun(glm::vec3 point, glm::vec3 normal, glm::vec3 to_sun) const {
    return !trace(point + normal * epsilon_ * 10.0f, to_sun).hit;
}

void ReferenceTracer::pixel_ray(const scene::CameraMatrices& m, uint32_t x, uint32_t y,
                                uint32_t width, uint32_t height, glm::vec3& origin,
                                glm::vec3& direction) const {
    const glm::vec2 ndc((float(x) + 0.5f) / float(width) * 2.0f - 1.0f,
                        (float(y) + 0.5f) / float(height) * 2.0f - 1.0f);
    const glm::vec4 far = m.inv_view_proj * glm::vec4(ndc, 1.0f, 1.0f);
    origin = m.position;
    direction = glm::normalize(glm::vec3(far) / far.w - origin);
}

img::Image ReferenceTracer::direct(const scene::Camera& camera, const scene::DirectionalLight& sun,
                                   uint32_t width, uint32_t height) const {
    const scene::CameraMatrices m = scene::camera_matrices(camera, float(width) / float(height));
    const glm::vec3 to_sun = -glm::normalize(sun.direction);
    img::Image out(width, height);
    for (uint32_t y = 0; y < height; ++y) {
        for (uint32_t x = 0; x < width; ++x) {
            glm::vec3 o, d;
            pixel_ray(m, x, y, width, height, o, d);
            float* px = out.at(x, y);
            px[3] = 1.0f;
            const TraceHit hit = trace(o, d);
            if (!hit.hit) continue;
            const float n_dot_l = glm::dot(hit.normal, to_sun);
            if (n_dot_l <= 0.0f || !visible_to_sun(hit.position, hit.normal, to_sun)) continue;
            const glm::vec3 albedo = glm::vec3(scene_.materials[hit.material].base_color);
            const glm::vec3 l = albedo / 3.14159265f * sun.color * sun.irradiance * n_dot_l;
            px[0] = l.r;
            px[1] = l.g;
            px[2] = l.b;
        }
    }
    return out;
}

}  // namespace eng::test
