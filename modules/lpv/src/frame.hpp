#pragma once
// Internal to the LPV module: what one frame's nodes read at record time, captured by value when
// they are set up (LpvModule::add / set_frame), so that a later frame's inputs never reach an
// earlier frame's graph.
#include <algorithm>

#include "engine/vk/resources.hpp"
#include "lpv/emitters.hpp"
#include "lpv/lpv_module.hpp"

namespace lpv {

// The emitters' points of a frame (lpv/emitters.hpp), one set per cascade sampled at half its
// cell, and their storage buffer: the sets one after another, three vec4 per point (position,
// normal, flux in W; lpv/inject_point.glsl). Written once when sampled and never by the GPU;
// frames with the same emitters and cells share it.
struct EmitterBuffer {
    std::vector<EmitterPoints> cascades;
    std::vector<uint32_t> offsets;  // of each cascade's first point in the buffer
    glm::vec3 peak_radiance{0.0f};
    eng::vk::Buffer buffer;
    // The most flux (W, largest channel) any cascade's points carry per unit of its cells'
    // cross-section (the fixed-point range).
    float max_flux_per_area = 0.0f;
};

struct Frame {
    Settings settings;
    Names names;
    Bindings bindings;
    std::optional<eng::frame::Geometry> geometry;  // what the RSM and the voxelization draw
    VkExtent2D resolution{0, 0};
    std::vector<CascadeGrid> cascades;
    Uniforms uniforms;
    SkyUniforms sky;  // Settings::sky_light
    float volume_scale = 1.0f;
    bool float_atomics = false;
    // The emitters' points, each cascade's set injected into it; null where there are none.
    std::shared_ptr<const EmitterBuffer> emitters;

    VkFormat volume_format() const {
        return settings.format == VolumeFormat::Float32 ? VK_FORMAT_R32G32B32A32_SFLOAT
                                                        : VK_FORMAT_R16G16B16A16_SFLOAT;
    }
    const char* format_suffix() const {
        return settings.format == VolumeFormat::Float32 ? "f32" : "f16";
    }
    // "dp." for the direction-preserving step's builds of the propagation shaders, else "".
    const char* propagation_prefix() const {
        return settings.propagation == Propagation::DirectionPreserving ? "dp." : "";
    }
    // "float." or "int.": the atomics of compute injection, voxelization and scatter.
    const char* atomics_kind() const { return float_atomics ? "float." : "int."; }
    // The tiles lpv.rsm renders (assign_rsm_tiles), each rsm_render_size texels wide.
    uint32_t rsm_tiles() const { return std::max(1u, uint32_t(uniforms.cascade[0].rsm.w)); }
    // The injection's points: one per VPL texel (two with translucency), then the emitters'
    // points of every cascade (lpv/inject_point.glsl, lpv_inject_points).
    uint32_t inject_points() const {
        const uint32_t rsm = settings.rsm_size;
        return rsm * rsm * rsm_vpl_slots(settings) * settings.cascades *
                   (settings.translucency ? 2u : 1u) +
               uint32_t(uniforms.emission.x);
    }
    // The volumes a frame keeps for reuse: the accumulation's four (and the floors', where they
    // are on), the geometry volume and its
    // blockers' positions (the resolve's interpolation and the glossy march read them), the sky
    // light's and the fog's march source (the sun's visibility with the light's DC), and the
    // later bounces' four, where they are on.
    std::vector<std::string> kept_volumes() const {
        std::vector<std::string> v(names.accum.begin(), names.accum.end());
        if (settings.floor_volumes) v.insert(v.end(), names.floor.begin(), names.floor.end());
        v.push_back(names.gv);
        v.push_back(names.gv_offset);
        if (settings.sky_light) v.push_back(names.sky);
        if (settings.fog > 0.0f) v.push_back(names.fog_source);
        if (settings.bounces > 1) v.insert(v.end(), names.bounces.begin(), names.bounces.end());
        return v;
    }
    eng::rg::ImageInfo volume_info() const {
        const uint32_t n = settings.grid;
        // Layered: the graphics variants render into the slices.
        return eng::rg::ImageInfo::image_3d(volume_format(), n * settings.cascades, n, n, true);
    }
};

}  // namespace lpv
