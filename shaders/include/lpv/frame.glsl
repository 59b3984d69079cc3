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
// 2u: unused (damping is a build of the resolve shader, resolve.comp)
#define LPV_FLAG_PENCIL 4u                // lpv_math.h: LPV_PROPAGATION_*
#define LPV_FLAG_EMITTER_MASK 8u          // lpv_math.h: masked_irradiance
#define LPV_FLAG_REVERSED_DEPTH 16u       // the G-buffer depth is reversed-Z (resolve)
#define LPV_FLAG_DIRECTION_PRESERVING 32u // lpv_math.h: LPV_PROPAGATION_*
#define LPV_FLAG_FLOOR_VOLUMES 64u        // the floors' volumes' injection (inject_point.glsl)

struct LpvCascade {
    vec4 origin_cell;        // xyz: world min corner, w: cell size
    mat4 rsm_view_proj;
    mat4 rsm_inv_view_proj;
    vec4 rsm;                // x: rendered RSM texel area (m^2 perpendicular to the light),
                             // y: the RSM tile the cascade reads, z (element t): the cascade
                             // whose view tile t renders, w: the tile count (assign_rsm_tiles)
    ivec4 box_min;           // xyz: the first and last cells light propagates in, per axis
    ivec4 box_max;           // (lpv::propagation_box)
    vec4 voxel_grid;         // the pixel grid its GV is voxelized on: xyz min corner, w pixel
                             // (lpv::voxel_grids; LPV_VOXEL_SAMPLES * N pixels a side)
    ivec4 voxel;             // x: the voxelization tile it reads, y (element t): the cascade
                             // whose grid tile t renders, z: the tile count (assign_voxel_tiles)
};

layout(std140, binding = 0) uniform LpvFrame {
    LpvCascade cascade[LPV_MAX_CASCADES];
    uvec4 dims;                 // x: N, y: cascades, z: VPLs per axis per cascade, w: flags
    vec4 sun_direction;         // xyz: direction of travel (unit)
    vec4 sun_irradiance;        // rgb: colour * irradiance / volume scale (peak channel 1)
    vec4 params;                // x: GI intensity * volume scale (W/m^2), y: camera GV stride,
                                // z: pixel angular size (2 tan(fov/2) / height), w: fixed-point scale
    mat4 camera_inv_view_proj;
    vec4 camera_position;
    uvec4 resolution;           // xy: G-buffer size
    vec4 sky;                   // rgb: the sky's radiance / volume scale (Settings::sky_light)
    vec4 fog;                   // x: extinction (1/m, Settings::fog), y: volume scale
    vec4 emission;              // x: emitter points over every cascade (a whole number),
                                // y: 1 / volume scale
    uvec4 emitters[LPV_MAX_CASCADES / 2]; // cascade c: .xy (c even) or .zw (odd) of [c / 2],
                                // the offset of its emitter points and their count
} lpv;

int lpv_n() { return int(lpv.dims.x); }
// The propagation mode of lpv_math.h (LPV_PROPAGATION_*).
// (0 standard, 1 pencil, 2 direction-preserving: this file comes before lpv_math.h, which names
// them.)
int lpv_propagation_mode() {
    if ((lpv.dims.w & LPV_FLAG_DIRECTION_PRESERVING) != 0u) return 2;
    return (lpv.dims.w & LPV_FLAG_PENCIL) != 0u ? 1 : 0;
}
int lpv_cascades() { return int(lpv.dims.y); }
// The tile of lpv.rsm's images that cascade c reads, and how many tiles they hold
// (lpv::assign_rsm_tiles: cascades with one view share one).
int lpv_rsm_tile(int c) { return int(lpv.cascade[c].rsm.y); }
int lpv_rsm_tiles() { return int(lpv.cascade[0].rsm.w); }
bool lpv_inside(ivec3 cell) { return all(greaterThanEqual(cell, ivec3(0))) && all(lessThan(cell, ivec3(lpv_n()))); }
// Whether cell `cell` lies in the box of cells first..last (inclusive).
bool lpv_box_holds(ivec3 first, ivec3 last, ivec3 cell) {
    return all(greaterThanEqual(cell, first)) && all(lessThanEqual(cell, last));
}
// Whether light propagates in cell `cell` of cascade c: inside the cascade and within a cell of
// the scene's bounds (lpv::propagation_box; light that leaves the scene's box never comes back).
// A loop over a cell's neighbours reads the box once instead (llvmpipe gathers a uniform indexed
// by c lane by lane, each time: 0.96x of the gather's time read once).
bool lpv_propagates(int c, ivec3 cell) {
    return lpv_box_holds(lpv.cascade[c].box_min.xyz, lpv.cascade[c].box_max.xyz, cell);
}
ivec3 lpv_texel(int c, ivec3 cell) { return ivec3(c * lpv_n() + cell.x, cell.y, cell.z); }
int lpv_index(int c, ivec3 cell) {
    int n = lpv_n();
    return c * n * n * n + cell.x + n * (cell.y + n * cell.z);
}
// Floats per cell in the compute paths' buffers: R, G, B coefficients and the emitter mask.
#define LPV_CELL_FLOATS 16
// The voxelization's coverage buffer: LPV_GV_FLOATS floats per cell, the summed coverage of the
// cell's three lower faces (floats 0-2, voxelize.frag) and the sums of coverage times position
// from the face (4-6, lpv_math.h, face_offset). Fixed point for the integer-atomics path:
// coverage sums stay far below 2^31 / LPV_COVERAGE_SCALE.
// With LPV_ALBEDO (Settings::bounces) 12: then floats 8-10 sum the covering surfaces' albedo
// times their coverage and 11 the coverage, on every face of the cell.
#ifdef LPV_ALBEDO
#define LPV_GV_FLOATS 12
#else
#define LPV_GV_FLOATS 8
#endif
#define LPV_COVERAGE_SCALE 65536.0
// Voxelization pixels per cell along each axis, at the finest cascade of a shared grid
// (lpv::kVoxelSamples).
#define LPV_VOXEL_SAMPLES 2
int lpv_voxel_tiles() { return lpv.cascade[0].voxel.z; }
// The grid voxelization tile t renders (lpv::assign_voxel_tiles).
vec4 lpv_voxel_grid(int t) { return lpv.cascade[lpv.cascade[t].voxel.y].voxel_grid; }
// How far world point p is inside cascade c, in cells from its nearest face (negative: outside).
float lpv_inside_cells(int c, vec3 p) {
    vec3 q = (p - lpv.cascade[c].origin_cell.xyz) / lpv.cascade[c].origin_cell.w;
    vec3 d = min(q, vec3(float(lpv_n())) - q);
    return min(d.x, min(d.y, d.z));
}
// The normalised texture coordinate of continuous cell coordinate q of cascade c (cell k's centre
// at k + 0.5 along each axis), for sampling a volume.
vec3 lpv_volume_uvw(int c, vec3 q) {
    float n = float(lpv_n());
    return vec3((float(c) * n + q.x) / (n * float(lpv_cascades())), q.y / n, q.z / n);
}
// Texel of the whole volume -> (cascade, cell).
int lpv_cascade_of(ivec3 texel) { return texel.x / lpv_n(); }
ivec3 lpv_cell_of(ivec3 texel) { return ivec3(texel.x % lpv_n(), texel.y, texel.z); }

#ifndef LPV_FORMAT
#define LPV_FORMAT rgba16f
#endif

#endif
