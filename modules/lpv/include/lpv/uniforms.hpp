#pragma once
// C++ side of shaders/include/lpv/frame.glsl (std140; only vec4/mat4 members). Change both
// together.
#include "engine/util/glm.hpp"

namespace lpv {

inline constexpr int kMaxCascades = 8;
inline constexpr uint32_t kFlagOcclusion = 1u;
// 2u: unused (damping is a build of the resolve shader)
inline constexpr uint32_t kFlagPencil = 4u;
inline constexpr uint32_t kFlagEmitterMask = 8u;
inline constexpr uint32_t kFlagReversedDepth = 16u;        // the G-buffer depth is reversed-Z
inline constexpr uint32_t kFlagDirectionPreserving = 32u;  // lpv_math.h: LPV_PROPAGATION_*
// The injection of the floors' volumes (Settings::floor_volumes): emitters facing up left out.
inline constexpr uint32_t kFlagFloorVolumes = 64u;

struct CascadeUniform {
    glm::vec4 origin_cell{0.0f};  // xyz: min corner, w: cell size
    glm::mat4 rsm_view_proj{1.0f};
    glm::mat4 rsm_inv_view_proj{1.0f};
    // x: rendered RSM texel area (m^2); y: the RSM tile this cascade reads; z (element t, for
    // t < tiles): the cascade whose view tile t renders; w: the tile count (assign_rsm_tiles)
    glm::vec4 rsm{0.0f};
    // The cells light propagates in, xyz: the first and the last (inclusive) of each axis
    // (propagation_box): those within a cell of the scene's bounds.
    glm::ivec4 box_min{0};
    glm::ivec4 box_max{0};
    // The pixel grid its geometry volume is voxelized on (voxel_grids): xyz its min corner, w
    // its pixel, kVoxelSamples * N pixels a side. The cascades that hold the whole scene share
    // one, at the finest of their cells.
    glm::vec4 voxel_grid{0.0f};
    // x: the voxelization tile this cascade reads; y (element t, for t < tiles): the cascade
    // whose voxel_grid tile t renders; z: the tile count (assign_voxel_tiles)
    glm::ivec4 voxel{0};
};

struct Uniforms {
    CascadeUniform cascade[kMaxCascades]{};
    glm::uvec4 dims{0u};  // N, cascades, VPLs per axis per cascade (Settings::rsm_size), flags
    glm::vec4 sun_direction{0.0f};
    glm::vec4 sun_irradiance{0.0f};  // colour x irradiance / LpvModule::volume_scale()
    // GI intensity x volume scale, camera GV stride, pixel angle, fixed-point scale
    glm::vec4 params{1.0f, 1.0f, 0.0f, 1.0f};
    glm::mat4 camera_inv_view_proj{1.0f};
    glm::vec4 camera_position{0.0f};
    glm::uvec4 resolution{0u};
    glm::vec4 sky{0.0f};  // rgb: the sky's radiance (W/(m^2 sr)) / volume scale; 0: no sky light
    glm::vec4 fog{0.0f};  // x: extinction (1/m, Settings::fog), y: volume scale
    // x: the emitters' points over every cascade (lpv/emitters.hpp; a whole number),
    // y: 1 / volume scale
    glm::vec4 emission{0.0f};
    // Per cascade c, in .xy (c even) or .zw (c odd) of element c / 2: the offset of its emitter
    // points in the emitters' buffer and their count.
    glm::uvec4 emitters[kMaxCascades / 2]{};
};
// Cascade c's emitter points (Uniforms::emitters): their offset in the buffer and their count.
inline glm::uvec2 emitter_range(const Uniforms& u, uint32_t c) {
    const glm::uvec4& v = u.emitters[c / 2];
    return c % 2 == 0 ? glm::uvec2(v.x, v.y) : glm::uvec2(v.z, v.w);
}
inline void set_emitter_range(Uniforms& u, uint32_t c, glm::uvec2 range) {
    glm::uvec4& v = u.emitters[c / 2];
    if (c % 2 == 0) {
        v.x = range.x;
        v.y = range.y;
    } else {
        v.z = range.x;
        v.w = range.y;
    }
}
static_assert(sizeof(CascadeUniform) == 224);
static_assert(sizeof(Uniforms) == 224 * kMaxCascades + 16 * 4 + 64 + 16 * 5 + 8 * kMaxCascades);

// The sky light's views and constants (shaders/include/lpv/sky.glsl, std140).
inline constexpr int kSkyDirections = 32;
struct SkyUniforms {
    glm::vec4 cascade[kMaxCascades]{};  // xyz: centre of the cascade's cube, w: radius
    // x: how far the view reaches towards the sky; y: the atlas row the cascade reads, z
    // (element t): the cascade whose view row t renders, w: the row count (assign_sky_tiles)
    glm::vec4 reach[kMaxCascades]{};
    glm::vec4 direction[kSkyDirections]{};  // xyz: unit direction towards the sky, w: solid angle
    glm::uvec4 dims{0u};                    // directions, cascades, tile size, N
};
static_assert(sizeof(SkyUniforms) == 16 * (2 * kMaxCascades + kSkyDirections + 1));

}  // namespace lpv
