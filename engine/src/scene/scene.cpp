#include "engine/scene/scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace eng::scene {

std::optional<std::string> light_problem(const DirectionalLight& light, float max_irradiance) {
    const glm::vec3 d = light.direction;
    const float length = glm::length(d);
    if (!std::isfinite(length) || !(length > 0.0f)) {
        return fmt::format("the light's direction ({}, {}, {}) is not a finite non-zero vector",
                           d.x, d.y, d.z);
    }
    const glm::vec3 e = light.color * light.irradiance;
    if (!std::isfinite(e.r + e.g + e.b) || std::min({e.r, e.g, e.b}) < 0.0f) {
        return fmt::format("the light's colour x irradiance ({}, {}, {}) is not finite and >= 0",
                           e.r, e.g, e.b);
    }
    if (std::max({e.r, e.g, e.b}) > max_irradiance) {
        return fmt::format(
            "the light's colour x irradiance ({}, {}, {}) W/m^2 is above {} W/m^2, more than "
            "the 16-bit HDR targets hold",
            e.r, e.g, e.b, max_irradiance);
    }
    return std::nullopt;
}

Bounds Scene::bounds() const {
    if (vertices.empty()) return {};
    Bounds b{glm::vec3(std::numeric_limits<float>::max()),
             glm::vec3(std::numeric_limits<float>::lowest())};
    for (const Vertex& v : vertices) {
        b.min = glm::min(b.min, v.position);
        b.max = glm::max(b.max, v.position);
    }
    return b;
}

}  // namespace eng::scene
