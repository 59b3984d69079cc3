#include "engine/frame/gbuffer.hpp"

#include <string>

#include "engine/graph/compiler.hpp"
#include "engine/graph/render_graph.hpp"
#include "engine/util/error.hpp"

namespace eng::frame {
namespace {

std::string describe(VkFormat f) {
    const std::string name = rg::format_name(f);
    return name == "format?" ? fmt::format("VkFormat {}", int(f)) : name;
}

}  // namespace

void check_gbuffer_image(const rg::RenderGraph& graph, std::string_view name, VkFormat format,
                         VkExtent2D extent, std::string_view consumer) {
    if (!graph.blackboard().has(name)) {
        fail(
            "{} reads '{}' from the blackboard, but nothing put it there: run the G-buffer pass "
            "first, or import the host's image and put it under that name "
            "(engine/frame/gbuffer.hpp)",
            consumer, name);
    }
    const rg::ImageInfo& info = graph.resource(graph.blackboard().image(name).index).image;
    if (info.format != format) {
        fail("{}: '{}' is {}, but the frame contract (engine/frame/gbuffer.hpp) needs {}", consumer,
             name, describe(info.format), describe(format));
    }
    if (info.type != VK_IMAGE_TYPE_2D || info.extent.width != extent.width ||
        info.extent.height != extent.height) {
        fail(
            "{}: '{}' is {}x{}, but the frame's resolution is {}x{}; give the G-buffer's size as "
            "the resolution",
            consumer, name, info.extent.width, info.extent.height, extent.width, extent.height);
    }
}

}  // namespace eng::frame
