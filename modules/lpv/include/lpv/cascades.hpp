#pragma once
// Placement of the LPV cascades (CLPV): nested grids of the same resolution, each twice the cell
// size of the previous, centred on the camera and snapped to whole cells of their own size so
// that the light does not swim as the camera moves; and, per cascade, the light's orthographic
// view for its reflective shadow map, fitted to what the cascade's cube holds of the scene and
// snapped to whole VPLs.
#include <vector>

#include "engine/util/glm.hpp"

#include "engine/scene/scene.hpp"
#include "lpv/settings.hpp"
#include "lpv/uniforms.hpp"

namespace lpv {

struct CascadeGrid {
    glm::vec3 origin{0.0f};  // world position of the grid's min corner
    float cell_size = 1.0f;
    uint32_t n = 32;
    glm::vec3 extent() const { return glm::vec3(cell_size * float(n)); }
    glm::vec3 centre() const { return origin + extent() * 0.5f; }
};

// The finest cell size for a scene when Settings::cell_size is 0: an eighth of the scene's
// smallest dimension (a room's height, a box's width, a street's buildings), or of 1.4 times
// the smallest dimension of its robust bounds where those are smaller: a few tall or far things
// (towers at the end of a street) do not make the cells coarse for everything else, and the
// coarser cascades serve them. Light moves one cell per propagation, so the default 16
// propagations carry it across that extent and back in the finest cascade; finer cells give
// sharper but shorter-reaching indirect light. Measured on the truth kit (tests/truth/README.md):
// its town (8-24 m buildings, 40-70 m towers) got 8.9 m cells from its full bounds, 7.0 m from
// bounds trimmed by 10 % (its towers are 13 % of its vertices; 1.39x the truth's indirect light
// once the resolve stopped reading cells beyond blockers, which had darkened the feet of its
// walls) and 4.2 m from this rule (1.19x; over cells 0.8-1.25x of it, median 1.10x); the kit's
// rooms, courtyard and plaza keep the cells of their full bounds. The results move by up to
// 30 % when the cell size changes by 10 %, as walls fall on or between cell boundaries: a
// property of the method that `lpv_score --cell-sweep` reports.
float auto_cell_size(const eng::scene::Bounds& scene, const eng::scene::Bounds& robust);

// The box between the 15th and the 85th percentile of the scene's vertex coordinates, per axis:
// its extent without the few tall or far things that stand out of it.
eng::scene::Bounds robust_bounds(const eng::scene::Scene& scene);

// Each cascade is centred on the camera, its centre clamped so that the cascade does not reach
// past the scene's bounds where it can help it (a camera outside or at the edge of the scene
// still gets its finest cells over the scene), then snapped to whole cells of its own size.
std::vector<CascadeGrid> place_cascades(glm::vec3 camera, float finest_cell, uint32_t count,
                                        uint32_t grid, const eng::scene::Bounds& scene);

struct RsmView {
    glm::mat4 view_proj{1.0f};
    glm::mat4 inv_view_proj{1.0f};
    float texel_area = 0.0f;  // m^2 perpendicular to the light covered by one rendered texel
};

// `light_direction`: direction of travel. The view covers what the cascade's cube holds of the
// scene (the cube's footprint in the light's view, or the scene's where that is smaller) and, in
// depth along the light, the scene from its nearest point to the sun (casters outside the cube
// still shadow it) to the cube's or the scene's far end, whichever is nearer, `rsm_size`
// VPLs across, each `supersample` rendered texels wide (Settings::rsm_supersample). Its size
// depends on the light's direction alone, and its VPL grid is fixed in light space: the view
// moves by whole VPLs as the cascade moves.
RsmView rsm_view(const CascadeGrid& cascade, glm::vec3 light_direction, uint32_t rsm_size,
                 uint32_t supersample, const eng::scene::Bounds& scene);

// The cells of `cascade` that light propagates in: those within a cell of the scene's bounds,
// the first and the last of each axis (empty, first > last, where the cascade misses the
// scene). Light that leaves the scene's box never lights it again: a ray leaving a convex box
// never re-enters it. What the 2-band lobes would carry back from beyond it is their spread,
// not light, and beyond the box there is nothing to resolve: a surface point's trilinear read,
// half a cell in front of it, reaches the cells within a cell of the bounds and no farther.
// In a scene smaller than its cascades (a room, a courtyard) most cells lie beyond it.
struct PropagationBox {
    glm::ivec3 first{0}, last{-1};
};
PropagationBox propagation_box(const CascadeGrid& cascade, const eng::scene::Bounds& scene);

// The RSM's rendered tiles for a frame's first `cascades` cascades, from their views in `u`
// (rsm_view): a cascade whose view is an earlier one's, as every cascade that holds the whole
// scene's footprint has, reads that cascade's tile instead of rendering one of its own (the
// atrium's four cascades render one tile). Sets every cascade's rsm.y (the tile it reads) and
// rsm.w (the tile count), and for each tile t, cascade[t].rsm.z (the cascade whose view tile t
// renders); returns the tile count. Tiles sit side by side along X in lpv.rsm's images, each
// rsm_render_size texels wide. `share` false, for Settings::rsm_supersample 1, where the
// rendered tiles are the injection's VPL images, one per cascade: a tile per cascade.
uint32_t assign_rsm_tiles(Uniforms& u, uint32_t cascades, bool share);

// Voxelization pixels per cell along each axis (lpv.voxelize: a face is sampled at 2 x 2 points).
inline constexpr uint32_t kVoxelSamples = 2;
// The coarsest cell, relative to the finest, that shares a voxelization grid (voxel_grids): a
// fragment then adds (1 / (2 x 128))^2 = 2^-16 of a face, one step of the fixed-point
// voxelization (LPV_COVERAGE_SCALE), which would round a coarser cascade's share to nothing.
// The default cascades (each twice the last's cell) reach 128 only at the eighth.
inline constexpr float kMaxSharedVoxelCellRatio = 128.0f;

// The pixel grids the cascades' geometry volumes are voxelized on (CascadeUniform::voxel_grid):
// xyz the min corner, w the pixel, kVoxelSamples * N pixels along each axis. A cascade's own is
// its cube at kVoxelSamples pixels per cell. The cascades that hold the whole scene share one at
// the finest of their cells instead, its corner snapped to whole pixels in world space (so that
// it stays where it is while they move): the scene is drawn once for all of them, and the
// coarser ones get more samples per face (the atrium's four cascades: one draw of the scene per
// axis instead of four). Where the snapped grid would not hold the scene, the finest such
// cascade's own; a cascade over kMaxSharedVoxelCellRatio times coarser keeps its own.
std::vector<glm::vec4> voxel_grids(const std::vector<CascadeGrid>& cascades,
                                   const eng::scene::Bounds& scene);

// The voxelization's tiles for a frame's first `cascades` cascades, from their voxel_grid in
// `u`, as assign_rsm_tiles does for the RSM: cascades with the same grid read one tile. Sets
// every cascade's voxel.x (its tile) and voxel.z (the tile count), and for each tile t,
// cascade[t].voxel.y (the cascade whose grid tile t renders); returns the tile count.
uint32_t assign_voxel_tiles(Uniforms& u, uint32_t cascades);

// The directions towards the sky that the sky light looks along: kSkyDirections of equal solid
// angle (2 pi / kSkyDirections) over the upper hemisphere (+Y), spread by the golden angle in
// azimuth over equal steps of cos(zenith).
std::vector<glm::vec3> sky_directions();

// The sky light's views of every cascade (shaders/include/lpv/sky.glsl): each cascade's bounding
// sphere, reaching towards the sky as far as the scene goes; for the cascades that hold the
// whole scene one view of the scene's sphere (and the cells within a finest cell of it), which
// they share (assign_sky_tiles: the atrium's four cascades render 32 views instead of 128).
SkyUniforms sky_uniforms(const std::vector<CascadeGrid>& cascades, const eng::scene::Bounds& scene,
                         uint32_t grid);

// The sky atlas's rows of tiles for a frame's first `cascades` cascades, as assign_rsm_tiles
// does for the RSM: cascades with the same view read one row. Sets every cascade's reach.y (its
// row) and reach.w (the row count), and for each row t, reach[t].z (the cascade whose view row
// t renders); returns the row count.
uint32_t assign_sky_tiles(SkyUniforms& u, uint32_t cascades);

}  // namespace lpv
