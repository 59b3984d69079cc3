// Per-frame constants of the LPV nodes (std140). Mirrors lpv::Uniforms in
// modules/lpv/include/lpv/uniforms.hpp: change both together.
//
// Volume layout (every LPV and GV texture, and the compute paths' buffers): the cascades sit side
// by side along X, so cell (x, y, z) of cascade c is texel (c * N + x, y, z) of a
// (N * cascades) x N x N volume, and element (c * N^3 + x + N * (y + N * z)) of a buffer.
#ifndef LPV_FRAME_GLSL
#define LPV_FRAME_GLSL

#define LPV_MAX_CASCADES 8
#define LPV_FLAG_OCCLUSION 1u
#define LPV_FLAG_DAMPING 2u

struct LpvCascade {
    vec4 origin_cell;        // xyz: world min corner, w: cell size
    mat4 rsm_view_proj;
    mat4 rsm_inv_view_proj;
    vec4 rsm;                // x: RSM texel area (m^2 perpendicular to the light)
};

layout(std140, binding = 0) uniform LpvFrame {
    LpvCascade cascade[LPV_MAX_CASCADES];
    uvec4 dims;                 // x: N, y: cascades, z: RSM size per cascade, w: flags
    vec4 sun_direction;         // xyz: direction of travel (unit)
    vec4 sun_irradiance;        // rgb: colour * irradiance (W/m^2)
    vec4 params;                // x: GI intensity, y: camera GV stride (pixels),
                                // z: pixel angular size (2 tan(fov/2) / height), w: fixed-point scale
    mat4 camera_inv_view_proj;
    vec4 camera_position;
    uvec4 resolution;           // xy: G-buffer size
} lpv;

int lpv_n() { return int(lpv.dims.x); }
int lpv_cascades() { return int(lpv.dims.y); }
bool lpv_inside(ivec3 cell) { return all(greaterThanEqual(cell, ivec3(0))) && all(lessThan(cell, ivec3(lpv_n()))); }
ivec3 lpv_texel(int c, ivec3 cell) { return ivec3(c * lpv_n() + cell.x, cell.y, cell.z); }
int lpv_index(int c, ivec3 cell) {
    int n = lpv_n();
    return c * n * n * n + cell.x + n * (cell.y + n * cell.z);
}
// Texel of the whole volume -> (cascade, cell).
int lpv_cascade_of(ivec3 texel) { return texel.x / lpv_n(); }
ivec3 lpv_cell_of(ivec3 texel) { return ivec3(texel.x % lpv_n(), texel.y, texel.z); }

// Floats <-> uints whose unsigned order is the float order (for atomicMax on signed values).
uint lpv_ordered(float f) {
    uint u = floatBitsToUint(f);
    return (u & 0x80000000u) != 0u ? ~u : (u | 0x80000000u);
}
float lpv_unordered(uint u) {
    return uintBitsToFloat((u & 0x80000000u) != 0u ? (u & 0x7fffffffu) : ~u);
}

// Empty geometry-volume cells: 0 in the compute path; the graphics path clears to this value (the
// identity of MAX blending) and readers treat anything at or below half of it as empty.
#define LPV_GV_EMPTY (-32768.0)
vec4 lpv_gv_value(vec4 stored) { return stored.x <= 0.5 * LPV_GV_EMPTY ? vec4(0.0) : stored; }

#ifndef LPV_FORMAT
#define LPV_FORMAT rgba16f
#endif

#endif
