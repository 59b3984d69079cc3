#include "geometry_pass.hpp"

#include "engine/util/error.hpp"

namespace lpv {

ModuleGeometryPass::ModuleGeometryPass(eng::rg::NodeContext& ctx, std::string name,
                                       eng::vk::GraphicsPipelineDesc desc,
                                       eng::rg::Binding uniforms, uint32_t instances, bool surface)
    : ctx_(ctx)
    , name_(std::move(name))
    , desc_(std::move(desc))
    , uniforms_(uniforms)
    , instances_(instances)
    , surface_(surface) {}

void ModuleGeometryPass::set_white(eng::rg::ImageHandle white, VkSampler sampler) {
    white_ = white;
    white_sampler_ = sampler;
}

void ModuleGeometryPass::draw(const eng::frame::MeshDraw& d) {
    eng::frame::check_mesh_draw(d, name_.c_str());
    const eng::frame::MeshBuffers& m = d.mesh;
    if (m.index_count == 0) return;
    const bool textured = surface_ && d.base_color_texture != VK_NULL_HANDLE;

    // One binding, the mesh's stride; a mesh without uvs reads its positions' xy as uvs (not
    // sampled: the white texture is bound). Consecutive draws of one layout (the usual case)
    // keep the bound pipeline without a lookup in the pipeline cache.
    const Layout layout{m.stride, m.position_offset, surface_ ? m.normal_offset : 0u,
                        surface_ ? m.uv_offset.value_or(m.position_offset) : 0u};
    if (!bound_ || !(layout == layout_)) {
        eng::vk::VertexInput in;
        in.bindings.push_back({0, m.stride, VK_VERTEX_INPUT_RATE_VERTEX});
        in.attributes.push_back({0, 0, VK_FORMAT_R32G32B32_SFLOAT, m.position_offset});
        if (surface_) {
            in.attributes.push_back({1, 0, VK_FORMAT_R32G32B32_SFLOAT, layout.normal});
            in.attributes.push_back({2, 0, VK_FORMAT_R32G32_SFLOAT, layout.uv});
        }
        eng::vk::GraphicsPipelineDesc desc = desc_;
        desc.vertex_input = std::move(in);
        pipeline_ = &ctx_.graphics_pipeline(std::move(desc));
        layout_ = layout;
    }
    const eng::vk::Pipeline& pipeline = *pipeline_;
    const eng::rg::Binding texture =
        textured ? eng::rg::Binding::texture(1, d.base_color_texture, d.sampler)
                 : eng::rg::Binding{1, white_, white_sampler_};
    if (&pipeline != bound_) {
        if (surface_) {
            ctx_.bind(pipeline, {uniforms_, texture});
        } else if (storage_.valid()) {
            ctx_.bind(pipeline, {uniforms_, {1, storage_}});
        } else {
            ctx_.bind(pipeline, {uniforms_});
        }
        bound_ = &pipeline;
    } else if (surface_) {
        ctx_.push_bindings({texture});
    }
    const VkBuffer vb = m.vertex_buffer;
    const VkDeviceSize offset = m.vertex_offset;
    vkCmdBindVertexBuffers(ctx_.cmd(), 0, 1, &vb, &offset);
    vkCmdBindIndexBuffer(ctx_.cmd(), m.index_buffer, m.index_offset, m.index_type);
    // Every shader drawn through this pass declares the whole block (rsm.*, voxelize.*,
    // sky_depth.vert).
    struct Push {
        glm::mat4 model;
        // The base colour, or in the position-only pass x: 0, yzw: the draw's diffuse albedo
        // without its texture (the voxelization's albedo for Settings::bounces).
        glm::vec4 value;
        glm::vec4 transmitted;  // rgb: the diffuse transmittance (the RSM's translucency build)
    } push{
        d.model,
        surface_ ? d.base_color : glm::vec4(0.0f, d.base_color.r, d.base_color.g, d.base_color.b),
        glm::vec4(d.transmitted, 0.0f)};
    ctx_.push(push);
    ctx_.draw_indexed(m.index_count, instances_, m.first_index, m.vertex_base);
    ++draws_;
}

}  // namespace lpv
