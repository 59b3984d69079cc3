#include "engine/scene/gpu_scene.hpp"

#include <cstddef>

#include "engine/graph/node_context.hpp"
#include "engine/util/error.hpp"
#include "engine/vk/transfer.hpp"

namespace eng::scene {
namespace {

vk::Image make_texture(vk::Context& context, vk::UploadBatch& uploads, uint32_t w, uint32_t h,
                       bool srgb, std::span<const std::byte> rgba, const std::string& name) {
    vk::ImageDesc desc;
    desc.format = srgb ? VK_FORMAT_R8G8B8A8_SRGB : VK_FORMAT_R8G8B8A8_UNORM;
    desc.extent = {w, h, 1};
    desc.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    desc.name = name;
    vk::Image image(context, desc);
    uploads.image(image, rgba, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    return image;
}

}  // namespace

GpuScene::GpuScene(vk::Context& context, const Scene& scene, vk::UploadBatch* host_uploads)
    : scene_(scene) {
    if (scene.vertices.empty() || scene.indices.empty()) {
        fail("scene '{}' has no triangles to render", scene.name);
    }
    vk::UploadBatch own(context);
    vk::UploadBatch& uploads = host_uploads ? *host_uploads : own;
    vertices_ = vk::Buffer(context,
                           {scene.vertices.size() * sizeof(Vertex),
                            VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT |
                                VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                            vk::MemoryUsage::GpuOnly, scene.name + " vertices"});
    uploads.buffer(vertices_, vk::as_bytes(scene.vertices));
    indices_ =
        vk::Buffer(context, {scene.indices.size() * sizeof(uint32_t),
                             VK_BUFFER_USAGE_INDEX_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT |
                                 VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                             vk::MemoryUsage::GpuOnly, scene.name + " indices"});
    uploads.buffer(indices_, vk::as_bytes(scene.indices));
    for (const Texture& t : scene.textures) {
        if (t.rgba8.size() != size_t(t.width) * t.height * 4 || t.width == 0) {
            fail("scene '{}': texture '{}' has {} bytes for {}x{} texels", scene.name, t.name,
                 t.rgba8.size(), t.width, t.height);
        }
        textures_.push_back(make_texture(context, uploads, t.width, t.height, t.srgb,
                                         std::as_bytes(std::span(t.rgba8)), "texture " + t.name));
    }
    const uint8_t white[4] = {255, 255, 255, 255};
    white_ = make_texture(context, uploads, 1, 1, true, std::as_bytes(std::span(white)),
                          "texture white");
    vk::SamplerDesc s;
    s.address = VK_SAMPLER_ADDRESS_MODE_REPEAT;
    s.max_anisotropy = 8.0f;
    s.name = "scene sampler";
    sampler_ = vk::Sampler(context, s);
    if (!host_uploads) own.submit_and_wait();
}

vk::VertexInput GpuScene::vertex_input() {
    vk::VertexInput in;
    in.bindings.push_back({0, sizeof(Vertex), VK_VERTEX_INPUT_RATE_VERTEX});
    in.attributes.push_back({0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, position)});
    in.attributes.push_back({1, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, normal)});
    in.attributes.push_back({2, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(Vertex, uv)});
    return in;
}

vk::VertexInput GpuScene::position_input() {
    vk::VertexInput in = vertex_input();
    in.attributes.resize(1);
    return in;
}

VkImageView GpuScene::texture(int32_t index) const {
    if (index < 0 || index >= static_cast<int32_t>(textures_.size())) return white_.view();
    return textures_[static_cast<size_t>(index)].view();
}

void GpuScene::draw(rg::NodeContext& ctx,
                    const std::function<void(const Draw&, const Material&)>& per_draw,
                    uint32_t instances) const {
    const VkDeviceSize offset = 0;
    VkBuffer vb = vertices_.handle();
    vkCmdBindVertexBuffers(ctx.cmd(), 0, 1, &vb, &offset);
    vkCmdBindIndexBuffer(ctx.cmd(), indices_.handle(), 0, VK_INDEX_TYPE_UINT32);
    static const Material fallback{};
    for (const Draw& d : scene_.draws) {
        const Material& m =
            d.material < scene_.materials.size() ? scene_.materials[d.material] : fallback;
        per_draw(d, m);
        ctx.draw_indexed(d.index_count, instances, d.first_index);
    }
}

frame::Geometry GpuScene::geometry() const {
    frame::MeshBuffers mesh;
    mesh.vertex_buffer = vertices_.handle();
    mesh.stride = sizeof(Vertex);
    mesh.position_offset = offsetof(Vertex, position);
    mesh.normal_offset = offsetof(Vertex, normal);
    mesh.uv_offset = offsetof(Vertex, uv);
    mesh.index_buffer = indices_.handle();
    frame::Geometry g;
    g.bounds = scene_.bounds();
    g.draw = [this, mesh](frame::GeometryPass& pass) {
        static const Material fallback{};
        for (const Draw& d : scene_.draws) {
            const Material& m =
                d.material < scene_.materials.size() ? scene_.materials[d.material] : fallback;
            frame::MeshDraw draw;
            draw.mesh = mesh;
            draw.mesh.first_index = d.first_index;
            draw.mesh.index_count = d.index_count;
            // What the surface reflects diffusely: a metal nothing (its light is specular), a
            // translucent sheet what it does not pass.
            draw.base_color =
                glm::vec4(glm::vec3(m.base_color) * (1.0f - m.metallic) * (1.0f - m.transmission),
                          m.base_color.a);
            draw.transmitted = m.transmission * m.transmission_color;
            draw.base_color_texture = texture(m.base_color_texture);
            draw.sampler = sampler_.handle();
            pass.draw(draw);
        }
    };
    return g;
}

}  // namespace eng::scene
