#include "engine/scene/scene.hpp"

#include <limits>

namespace eng::scene {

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
