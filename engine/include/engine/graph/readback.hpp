#pragma once
// Copies of graph images into host memory, as graph nodes: the copy is ordered and synchronized
// like any other access, and the host reads the buffer once the frame is done.
#include <memory>
#include <string>

#include "engine/graph/render_graph.hpp"
#include "engine/image/image.hpp"
#include "engine/vk/resources.hpp"

namespace eng::rg {

// A host-visible buffer sized for an image's mip 0 (all layers), reusable across frames.
class ImageReadback {
public:
    ImageReadback(vk::Context& context, const ImageInfo& info, std::string name);
    // Adds a transfer node "readback <name>" copying `image` into the buffer.
    void add_to(RenderGraph& graph, ImageHandle image);
    // After the frame has finished: the texels as linear float RGBA (2D, layer 0).
    img::Image image() const;
    const void* data() const { return buffer_.mapped(); }
    VkDeviceSize size() const { return buffer_.size(); }
    const ImageInfo& info() const { return info_; }

private:
    ImageInfo info_;
    std::string name_;
    vk::Buffer buffer_;
};

}  // namespace eng::rg
