#include "lpv/lpv_module.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/frame/gbuffer.hpp"
#include "engine/util/error.hpp"
#include "engine/vk/context.hpp"

namespace lpv {

using eng::rg::RenderGraph;
namespace dn = eng::frame;

namespace {

eng::vk::SamplerDesc clamp_sampler(VkFilter filter, const char* name) {
    eng::vk::SamplerDesc d;
    d.filter = filter;
    d.mipmap = VK_SAMPLER_MIPMAP_MODE_NEAREST;
    d.address = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    d.name = name;
    return d;
}

}  // namespace

LpvModule::LpvModule(eng::vk::Context& context)
    : context_(context)
    , point_(context, clamp_sampler(VK_FILTER_NEAREST, "lpv point"))
    , linear_(context, clamp_sampler(VK_FILTER_LINEAR, "lpv linear")) {
    eng::vk::register_embedded_shaders(embedded_shaders());
}

eng::vk::DeviceRequirements LpvModule::requirements() const {
    return device_requirements();
}

eng::vk::DeviceRequirements device_requirements() {
    eng::vk::DeviceRequirements r;
    r.require(eng::vk::Feature::GeometryShader)       // layered rendering of the graphics variants
        .require(eng::vk::Feature::IndependentBlend)  // additive SH targets beside a MAX GV target
        .require(eng::vk::Feature::ShaderClipDistance)  // instanced RSM tiles
        .require(eng::vk::Feature::FragmentStoresAndAtomics);
    // Float atomics make compute injection and scatter exact adds; without them they fall back
    // to fixed point with integer atomics.
    r.want(eng::vk::Feature::ShaderBufferFloat32AtomicAdd);
    return r;
}

bool LpvModule::float_atomics() const {
    return !settings.integer_atomics &&
           context_.has(eng::vk::Feature::ShaderBufferFloat32AtomicAdd);
}

VkFormat LpvModule::volume_format() const {
    return settings.format == VolumeFormat::Float32 ? VK_FORMAT_R32G32B32A32_SFLOAT
                                                    : VK_FORMAT_R16G16B16A16_SFLOAT;
}

const char* LpvModule::format_suffix() const {
    return settings.format == VolumeFormat::Float32 ? "f32" : "f16";
}

eng::rg::ImageInfo LpvModule::volume_info() const {
    const uint32_t n = settings.grid;
    // Layered: the graphics variants render into the slices.
    return eng::rg::ImageInfo::image_3d(volume_format(), n * settings.cascades, n, n, true);
}

void LpvModule::register_nodes(eng::mod::Registry& registry) {
    using names::kAccum, names::kGv, names::kInjected, names::kRsmDepth, names::kRsmFlux,
        names::kRsmNormal;
    const std::vector<std::string> volumes{kInjected[0], kInjected[1], kInjected[2], kInjected[3]};
    std::vector<std::string> injected = volumes;
    injected.push_back(kGv);
    const std::vector<std::string> accum{kAccum[0], kAccum[1], kAccum[2], kAccum[3]};
    registry.add_node({"lpv.rsm",
                       {},
                       {kRsmFlux, kRsmNormal, kRsmDepth},
                       [this](RenderGraph& g) { add_rsm(g); },
                       "reflective shadow maps of every cascade, instanced into tiles"});
    registry.add_node({"lpv.voxelize",
                       {},
                       {kGv},
                       [this](RenderGraph& g) { add_voxelize(g); },
                       "the scene's geometry into the geometry volume's face coverage"});
    registry.add_node({"lpv.inject.compute",
                       {kRsmFlux, kRsmNormal, kRsmDepth},
                       volumes,
                       [this](RenderGraph& g) { add_inject_compute(g); },
                       "VPLs into the volumes with compute atomics"});
    registry.add_node(
        {"lpv.resolve",
         {dn::kAlbedo, dn::kNormal, dn::kDepth, kAccum[0], kAccum[1], kAccum[2], kAccum[3]},
         {dn::kIndirect},
         [this](RenderGraph& g) { add_resolve(g); },
         "indirect diffuse light at every pixel"});
    registry.add_node({"lpv.propagate.compute-gather", injected, accum,
                       [this](RenderGraph& g) { add_propagate_compute_gather(g); },
                       "compute: every cell gathers from its 6 neighbours"});
    registry.add_node({"lpv.propagate.compute-scatter", injected, accum,
                       [this](RenderGraph& g) { add_propagate_compute_scatter(g); },
                       "compute: every cell adds into its 6 neighbours with atomics"});
    registry.add_node({"lpv.inject.graphics",
                       {kRsmFlux, kRsmNormal, kRsmDepth},
                       volumes,
                       [this](RenderGraph& g) { add_inject_graphics(g); },
                       "VPLs into the volumes as points with additive blending"});
    registry.add_node({"lpv.propagate.graphics-gather", injected, accum,
                       [this](RenderGraph& g) { add_propagate_graphics_gather(g); },
                       "graphics: a layered full-screen pass per iteration, every cell gathers"});
    registry.add_node({"lpv.propagate.graphics-scatter", injected, accum,
                       [this](RenderGraph& g) { add_propagate_graphics_scatter(g); },
                       "graphics: a point per cell per iteration, scattered with blending"});
    registry.add_variant({"gi",
                          "compute-gather",
                          {"lpv.rsm", "lpv.voxelize", "lpv.inject.compute",
                           "lpv.propagate.compute-gather", "lpv.resolve"},
                          "LPV, compute injection and gather propagation"});
    registry.add_variant({"gi",
                          "compute-scatter",
                          {"lpv.rsm", "lpv.voxelize", "lpv.inject.compute",
                           "lpv.propagate.compute-scatter", "lpv.resolve"},
                          "LPV, compute injection and atomic scatter propagation"});
    registry.add_variant({"gi",
                          "graphics-gather",
                          {"lpv.rsm", "lpv.voxelize", "lpv.inject.graphics",
                           "lpv.propagate.graphics-gather", "lpv.resolve"},
                          "LPV, graphics injection and layered gather propagation"});
    registry.add_variant({"gi",
                          "graphics-scatter",
                          {"lpv.rsm", "lpv.voxelize", "lpv.inject.graphics",
                           "lpv.propagate.graphics-scatter", "lpv.resolve"},
                          "LPV, graphics injection and point scatter propagation"});
}

void LpvModule::set_frame(const FrameInputs& inputs) {
    validate(settings);
    if (!inputs.scene && inputs.cascades.empty()) {
        eng::fail("LPV: set_frame() needs a scene (or explicit cascades)");
    }
    frame_ = inputs;
    if (inputs.scene && inputs.scene != auto_cell_scene_) {
        const eng::scene::Scene& scene = inputs.scene->scene();
        auto_cell_size_ = auto_cell_size(scene.bounds(), robust_bounds(scene));
        auto_cell_scene_ = inputs.scene;
    }
    const eng::scene::Bounds bounds =
        inputs.scene ? inputs.scene->scene().bounds() : eng::scene::Bounds{};
    if (!inputs.cascades.empty()) {
        cascades_ = inputs.cascades;
        if (cascades_.size() != settings.cascades) {
            eng::fail("LPV: {} cascades given, settings ask for {}", cascades_.size(),
                      settings.cascades);
        }
    } else {
        const float cell = settings.cell_size > 0.0f ? settings.cell_size : auto_cell_size_;
        cascades_ =
            place_cascades(inputs.camera.position, cell, settings.cascades, settings.grid, bounds);
    }

    const eng::scene::DirectionalLight& sun = inputs.sun;
    // Any finite sun: the volumes are relative to it (volume_scale), so no upper limit here.
    if (const auto problem =
            eng::scene::light_problem(sun, std::numeric_limits<float>::infinity())) {
        eng::fail("LPV: {}", *problem);
    }
    const glm::vec3 e = sun.color * sun.irradiance;
    const float peak = std::max({e.r, e.g, e.b});
    volume_scale_ = peak > 0.0f ? peak : 1.0f;

    Uniforms u;
    const glm::vec3 travel = glm::normalize(sun.direction);
    float max_area = 0.0f;
    for (size_t c = 0; c < cascades_.size(); ++c) {
        const CascadeGrid& g = cascades_[c];
        CascadeUniform& cu = u.cascade[c];
        cu.origin_cell = glm::vec4(g.origin, g.cell_size);
        if (inputs.scene) {
            const RsmView view = rsm_view(g, travel, settings.rsm_size, bounds);
            cu.rsm_view_proj = view.view_proj;
            cu.rsm_inv_view_proj = view.inv_view_proj;
            cu.rsm.x = view.texel_area;
            // Per unit of the cell's cross-section, as the volumes store it.
            max_area =
                std::max(max_area, view.texel_area * float(settings.rsm_size * settings.rsm_size) /
                                       (g.cell_size * g.cell_size));
        }
    }
    uint32_t flags = 0;
    if (settings.occlusion) flags |= kFlagOcclusion;
    if (settings.damping) flags |= kFlagDamping;
    if (settings.propagation == Propagation::DirectionPreserving) flags |= kFlagDirectionPreserving;
    if (settings.emitter_mask) flags |= kFlagEmitterMask;
    u.dims = glm::uvec4(settings.grid, settings.cascades, settings.rsm_size, flags);
    u.sun_direction = glm::vec4(travel, 0.0f);
    u.sun_irradiance = glm::vec4(e / volume_scale_, 0.0f);
    const uint32_t height = std::max(inputs.resolution.height, 1u);
    // About 256 G-buffer rows feed the geometry volume, whatever the resolution.
    const uint32_t stride = std::max(1u, height / 256u);
    u.params = glm::vec4(settings.intensity * volume_scale_, float(stride),
                         2.0f * std::tan(inputs.camera.vertical_fov * 0.5f) / float(height), 1.0f);
    // Fixed point: the most flux a cascade can hold is everything its RSM sees reflected,
    // E * area (albedo <= 1); coefficients stay below a third of it, the emitter mask's W is at
    // most all of it (luminance <= the largest channel), and a compensated step changes the
    // total by at most kStepGrowth (tests/lpv/propagation_test.cpp). Keep 2x headroom below 2^31.
    const float max_flux =
        settings.max_flux > 0.0f
            ? settings.max_flux
            : std::max(
                  std::max({u.sun_irradiance.r, u.sun_irradiance.g, u.sun_irradiance.b}) * max_area,
                  1e-12f);
    const float growth = std::pow(kStepGrowth, float(settings.propagations));
    u.params.w = std::exp2(std::floor(std::log2(0.5f * 2147483647.0f / (max_flux * growth))));
    u.camera_inv_view_proj = inputs.camera.inv_view_proj;
    u.camera_position = glm::vec4(inputs.camera.position, 1.0f);
    u.resolution = glm::uvec4(inputs.resolution.width, inputs.resolution.height, 0, 0);
    uniforms_ = u;
}

}  // namespace lpv
