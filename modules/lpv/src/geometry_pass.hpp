#pragma once
// Internal to the LPV module: the GeometryPass (engine/frame/geometry.hpp) that lpv.rsm and
// lpv.voxelize hand to the frame's geometry. Each draw gets the pass's pipeline for its vertex
// layout (cached by the pipeline cache), its buffers bound, its model matrix (and colour and
// texture for the RSM) pushed, and is recorded with the pass's instance count.
#include <string>

#include "engine/frame/geometry.hpp"
#include "engine/graph/node_context.hpp"

namespace lpv {

class ModuleGeometryPass final : public eng::frame::GeometryPass {
public:
    // `desc`: the pass's pipeline without its vertex input. `uniforms`: binding 0 of every
    // pipeline. Surface passes (the RSM) bind the draw's texture at binding 1, `white` (a graph
    // image) where it has none, and push {model, base colour}; position-only passes push
    // {model, (0, the diffuse albedo)}.
    ModuleGeometryPass(eng::rg::NodeContext& ctx, std::string name,
                       eng::vk::GraphicsPipelineDesc desc, eng::rg::Binding uniforms,
                       uint32_t instances, bool surface);
    void set_white(eng::rg::ImageHandle white, VkSampler sampler);
    // Position-only passes: a storage buffer at binding 1 (none: the uniforms alone).
    void set_storage(eng::rg::BufferHandle buffer) { storage_ = buffer; }

    void draw(const eng::frame::MeshDraw& draw) override;
    bool reads_surface() const override { return surface_; }
    const char* name() const override { return name_.c_str(); }
    uint32_t draws() const { return draws_; }

private:
    eng::rg::NodeContext& ctx_;
    std::string name_;
    eng::vk::GraphicsPipelineDesc desc_;
    eng::rg::Binding uniforms_;
    uint32_t instances_;
    bool surface_;
    eng::rg::ImageHandle white_;
    VkSampler white_sampler_ = VK_NULL_HANDLE;
    eng::rg::BufferHandle storage_;
    // The vertex layout of the last draw and its pipeline; the pipeline bound last.
    struct Layout {
        uint32_t stride = 0, position = 0, normal = 0, uv = 0;
        bool operator==(const Layout&) const = default;
    } layout_;
    const eng::vk::Pipeline* pipeline_ = nullptr;
    const eng::vk::Pipeline* bound_ = nullptr;
    uint32_t draws_ = 0;
};

}  // namespace lpv
