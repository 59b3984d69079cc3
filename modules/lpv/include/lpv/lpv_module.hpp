#pragma once
// The Light Propagation Volumes module. Its nodes and their contract (blackboard names):
//
//   lpv.rsm              (graphics, instanced per cascade)     -> rsm.flux, rsm.normal, rsm.depth
//   lpv.voxelize         (transfer, graphics instanced per cascade and axis, compute)
//                        the scene's geometry                 -> lpv.gv
//   lpv.inject.compute   (compute, 3 passes: clear, RSM, pack)
//   lpv.inject.graphics  (graphics, points with additive blending)
//                        rsm.*                                -> lpv.injected.r/g/b/m
//   lpv.propagate.compute-gather | compute-scatter | graphics-gather | graphics-scatter
//                        lpv.injected.*, lpv.gv               -> lpv.accum.r/g/b/m
//   lpv.resolve          (compute) gbuffer.*, lpv.accum.*     -> lighting.indirect
//
// Volumes: the cascades side by side along X (N * cascades x N x N); one RGBA image per colour
// channel holds the 4 SH coefficients, a fourth the emitter mask (see
// shaders/include/lpv/frame.glsl and lpv_math.h).
// Stage "gi" has one variant per propagation form; the compute variants inject with compute,
// the graphics ones with the graphics pipeline, as in the paper.
#include <optional>
#include <string_view>
#include <vector>

#include "engine/module/registry.hpp"
#include "engine/scene/camera.hpp"
#include "engine/scene/gpu_scene.hpp"
#include "engine/vk/resources.hpp"
#include "engine/vk/shaders.hpp"
#include "lpv/cascades.hpp"
#include "lpv/settings.hpp"
#include "lpv/uniforms.hpp"

namespace lpv {

namespace names {
inline constexpr const char* kRsmFlux = "rsm.flux";
inline constexpr const char* kRsmNormal = "rsm.normal";
inline constexpr const char* kRsmDepth = "rsm.depth";
// The four volumes of a light volume: R, G, B coefficients and the emitter mask (lpv_math.h).
inline constexpr const char* kInjected[4] = {"lpv.injected.r", "lpv.injected.g", "lpv.injected.b",
                                             "lpv.injected.m"};
inline constexpr const char* kGv = "lpv.gv";
inline constexpr const char* kAccum[4] = {"lpv.accum.r", "lpv.accum.g", "lpv.accum.b",
                                          "lpv.accum.m"};
}  // namespace names

struct FrameInputs {
    const eng::scene::GpuScene* scene = nullptr;
    eng::scene::CameraMatrices camera;
    eng::scene::DirectionalLight sun;
    VkExtent2D resolution{0, 0};
    // Cascade placement; empty: centred on the camera (tests place them explicitly).
    std::vector<CascadeGrid> cascades;
};

// The module's SPIR-V (shaders/lpv/), embedded in it; the module's constructor registers it.
std::span<const eng::vk::EmbeddedShader> embedded_shaders();

// What the module's nodes need from the device (also LpvModule::requirements()).
eng::vk::DeviceRequirements device_requirements();

class LpvModule final : public eng::mod::Module {
public:
    explicit LpvModule(eng::vk::Context& context);

    std::string_view name() const override { return "lpv"; }
    eng::vk::DeviceRequirements requirements() const override;
    void register_nodes(eng::mod::Registry& registry) override;

    // Before building each frame's graph; validates the settings.
    void set_frame(const FrameInputs& inputs);

    Settings settings;

    const std::vector<CascadeGrid>& cascades() const { return cascades_; }
    const Uniforms& uniforms() const { return uniforms_; }
    VkFormat volume_format() const;
    // Float atomics are used by compute injection and scatter unless absent or switched off.
    bool float_atomics() const;
    // The fixed-point scale of the integer-atomics path for this frame.
    float fixed_point_scale() const { return uniforms_.params.w; }
    // The RSM flux and the volumes are stored relative to the sun's largest colour channel of
    // colour x irradiance (W/m^2), so that their 16-bit floats hold the same numbers for 1 W/m^2
    // and 1e5 W/m^2; the resolve multiplies it back. Multiply a read-back volume or RSM flux by
    // this for watts. 1 when the sun is black.
    float volume_scale() const { return volume_scale_; }

private:
    void add_rsm(eng::rg::RenderGraph& graph);
    void add_voxelize(eng::rg::RenderGraph& graph);
    void add_inject_compute(eng::rg::RenderGraph& graph);
    void add_inject_graphics(eng::rg::RenderGraph& graph);
    void add_propagate_compute_gather(eng::rg::RenderGraph& graph);
    void add_propagate_compute_scatter(eng::rg::RenderGraph& graph);
    void add_propagate_graphics_gather(eng::rg::RenderGraph& graph);
    void add_propagate_graphics_scatter(eng::rg::RenderGraph& graph);
    void add_resolve(eng::rg::RenderGraph& graph);

    eng::rg::ImageInfo volume_info() const;
    const char* format_suffix() const;

    eng::vk::Context& context_;
    FrameInputs frame_;
    // auto_cell_size of the scene it was computed for (a pass over its vertices).
    const eng::scene::GpuScene* auto_cell_scene_ = nullptr;
    float auto_cell_size_ = 1.0f;
    std::vector<CascadeGrid> cascades_;
    Uniforms uniforms_;
    float volume_scale_ = 1.0f;
    eng::vk::Sampler point_;
    eng::vk::Sampler linear_;
};

}  // namespace lpv
