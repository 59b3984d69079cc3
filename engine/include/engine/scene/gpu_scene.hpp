#pragma once
// A scene uploaded to the device: one vertex buffer, one index buffer, one sRGB texture per
// scene texture (and a white one for untextured materials). These are static: uploaded once, never
// written by the render graph, so nodes bind them directly (Binding::texture) without declaring
// them.
#include <functional>
#include <memory>
#include <vector>

#include "engine/frame/geometry.hpp"
#include "engine/scene/scene.hpp"
#include "engine/vk/pipeline.hpp"
#include "engine/vk/resources.hpp"

namespace eng::vk {
class UploadBatch;
}

namespace eng::rg {
class NodeContext;
}

namespace eng::scene {

class GpuScene {
public:
    // Uploads at once (Context::immediate) without a batch; with one, the uploads wait in it
    // for the host to record them into its own command buffer (vk::UploadBatch): draw nothing
    // of the scene before that command buffer.
    GpuScene(vk::Context& context, const Scene& scene, vk::UploadBatch* uploads = nullptr);

    const Scene& scene() const { return scene_; }
    VkBuffer vertex_buffer() const { return vertices_.handle(); }
    VkBuffer index_buffer() const { return indices_.handle(); }
    // location 0: position, 1: normal, 2: uv (scene::Vertex).
    static vk::VertexInput vertex_input();
    // Only location 0, position (depth-only passes).
    static vk::VertexInput position_input();
    VkImageView texture(int32_t index) const;
    VkSampler sampler() const { return sampler_.handle(); }

    // Binds the vertex and index buffers, then for every draw calls `per_draw` (push the
    // material's constants and texture) and records it.
    // `instances`: each draw is recorded with that many instances (gl_InstanceIndex).
    void draw(rg::NodeContext& ctx,
              const std::function<void(const Draw&, const Material&)>& per_draw,
              uint32_t instances = 1) const;

    // The scene as frame geometry (engine/frame/geometry.hpp): one mesh draw per scene draw, in
    // world space, with its material's colour and texture. The bounds are the scene's.
    frame::Geometry geometry() const;

private:
    const Scene& scene_;
    vk::Buffer vertices_;
    vk::Buffer indices_;
    std::vector<vk::Image> textures_;
    vk::Image white_;
    vk::Sampler sampler_;
};

}  // namespace eng::scene
