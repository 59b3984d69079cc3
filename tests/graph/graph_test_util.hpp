#pragma once
// Helpers for render-graph tests on the null backend.
#include <string>
#include <vector>

#include "engine/graph/compiler.hpp"
#include "engine/graph/null_backend.hpp"
#include "engine/graph/render_graph.hpp"
#include "engine/util/error.hpp"

namespace eng::test {

inline rg::ImageInfo small_image(VkFormat format = VK_FORMAT_R16G16B16A16_SFLOAT) {
    return rg::ImageInfo::image_2d(format, 64, 64);
}

struct Empty {};

// Names of the kept nodes in execution order.
inline std::vector<std::string> order_names(const rg::CompiledGraph& c) {
    std::vector<std::string> names;
    for (uint32_t n : c.order) names.push_back(c.graph->node(n).name);
    return names;
}

inline rg::ExecuteFn noop() {
    return [](rg::NodeContext&) {};
}

}  // namespace eng::test
