#pragma once
// CPU reference of LPV injection, propagation and resolve: plain loops over the maths shared with
// the shaders (lpv_math.h), the ground truth that GPU variants are compared against. Grid
// conventions are in grid.hpp.
#include "lpv/grid.hpp"
#include "lpv/lpv_math.hpp"

#include "engine/util/glm.hpp"

#include <span>
#include <vector>

namespace lpv {

// The light of one cell: R, G, B coefficients and the emitter mask (lpv_math.h).
using LpvCell = shared::LpvCell;

// Propagation modes (Settings::propagation), as lpv_math.h numbers them.
enum class PropagationMode : int {
    standard = shared::LPV_PROPAGATION_STANDARD,
    pencil = shared::LPV_PROPAGATION_PENCIL,
    direction_preserving = shared::LPV_PROPAGATION_DIRECTION_PRESERVING,
};

// A virtual point light: an RSM texel. flux is the reflected flux per channel (W), normal unit.
struct Vpl {
    glm::vec3 position{0.0f};
    glm::vec3 normal{0.0f, 0.0f, 1.0f};
    glm::vec3 flux{0.0f};
};

// A rendered RSM texel (or a merged VPL) as lpv.rsm.vpls sees it: its VPL and the flux its
// translucent sheet passes to its other side (Settings::translucency; zero without).
struct RsmTexel {
    Vpl vpl;
    glm::vec3 transmitted{0.0f};
};

// lpv.rsm.vpls's merge of one block of rendered texels (shaders/lpv/rsm_vpls.comp): the texels
// whose VPLs go into the same cell (inject_vpls: the cell containing p + s/2 n) of a grid of n
// cells per axis, cell size s and min corner `origin` become one, of their summed flux and
// transmitted flux, their luminance-weighted mean normal (not unit), at
// shared::merged_vpl_position; the cells in increasing shared::vpl_cell_key order, at most
// `slots` of them, the last taking the texels of every cell after it too. Texels with no flux
// and no transmitted flux add nothing, and a cell of only those takes no slot. Each texel's flux
// is first weighed by shared::rsm_grazing_weight of its normal and `to_sun` (the unit direction
// towards the sun) and the block's rescaled to its sum per channel (lpv_math.h).
[[nodiscard]] std::vector<RsmTexel> merge_rsm_block(std::span<const RsmTexel> texels,
                                                    glm::vec3 origin, float s, int n, int slots,
                                                    glm::vec3 to_sun);

// A blocker sample for the geometry volume (an RSM or G-buffer texel): area in world units^2.
struct Surfel {
    glm::vec3 position{0.0f};
    glm::vec3 normal{0.0f, 0.0f, 1.0f};
    float area = 0.0f;
};

// Adds each VPL's coefficients sh_cos(n) * flux / (pi s^2) and its emitter mask (n L, L), L the
// luminance of flux / s^2 (the volumes hold intensity per unit of the cell's cross-section, see
// lpv_math.h), into the cell containing p + 0.5 s n (half a cell along the normal,
// against self-illumination). VPLs whose shifted position falls outside the grid (or is not
// finite) are dropped.
void inject_vpls(ShGrid& grid, std::span<const Vpl> vpls);

// Adds one source's surfels (an RSM's texels, or a camera's G-buffer pixels) to the GV: each
// covers area * |n_a| / s^2 of the face of each axis a it lies on (lpv_math.h, face_texel),
// summed over the call's surfels; the GV then keeps, per face, the larger of what it held and
// this call's sum, at most 1: what the GPU's injection does with the RSM's and the camera's
// shares, so that a surface both see is not counted twice. Surfels outside the grid (or not
// finite) are dropped.
void inject_geometry(GvGrid& gv, std::span<const Surfel> surfels);

// The visibility (1 - coverage) through the face shared by destination cell dst and its source
// dst - neighbour_dir(i).
[[nodiscard]] float face_visibility(const GvGrid& gv, glm::ivec3 dst, int neighbour);

// One propagation iteration, gather form: dst is reset to src's shape and cleared, then every cell
// sums shared::propagate_neighbour over its (up to) 6 in-grid sources, each occluded by the GV at
// the shared face. gv must have src's shape (pass an all-zero GV for no occlusion); dst must be
// another grid than src.
void propagate_step(const ShGrid& src, const GvGrid& gv, ShGrid& dst,
                    PropagationMode mode = PropagationMode::pencil);

// The same iteration in scatter form (every source adds into its in-grid neighbours): the order of
// the GPU's atomics / additive blending. Equal to propagate_step up to float rounding.
void propagate_step_scatter(const ShGrid& src, const GvGrid& gv, ShGrid& dst,
                            PropagationMode mode = PropagationMode::pencil);

enum class PropagationForm { gather, scatter };

// The accumulated light after `iterations` steps: injected + step_1 + ... + step_N, where step_1
// reads `injected` and step_k reads step_{k-1} (ping-pong; each step's output starts cleared).
// With occlusion off the GV is ignored (visibility 1) and may be empty.
[[nodiscard]] ShGrid propagate(const ShGrid& injected, const GvGrid& gv, int iterations,
                               bool occlusion, PropagationForm form = PropagationForm::gather,
                               PropagationMode mode = PropagationMode::pencil);

// Total flux per channel (r, g, b, in W): sum over cells of the integral of I(w) = <c, sh_dir(w)>
// over the sphere times the cell's cross-section, i.e. 2 sqrt(pi) s^2 (sum of DC coefficients).
// Summed in double.
[[nodiscard]] glm::vec3 total_flux(const ShGrid& grid);

// Trilinear sample of a cell's light at a world position, cell-centred (exact at cell centres),
// clamped to the outermost cell centres like a clamp-to-edge sampler.
[[nodiscard]] LpvCell sample_trilinear(const ShGrid& grid, glm::vec3 world_pos);

// max(0, <c, sh_cos(-n)>), the light arriving at a surface of unit normal n.
[[nodiscard]] float irradiance(const glm::vec4& c, const glm::vec3& n);
[[nodiscard]] glm::vec3 irradiance(const LpvCell& c, const glm::vec3& n);

// The resolve of shaders/lpv/resolve.comp for one cascade: the irradiance (W/m^2 per channel) at
// surface point p of unit normal n, read half a cell in front of p with trilinear weights that
// leave out the cells behind p's plane and those beyond the faces the GV covers
// (shared::resolve_block, resolve_block_coordinate), with or without the emitter mask. An empty
// GV (GvGrid{}) is no occlusion, as the GPU's with Settings::occlusion off; else it must have the
// grid's shape.
[[nodiscard]] glm::vec3 resolve(const ShGrid& accumulated, const GvGrid& gv, glm::vec3 p,
                                glm::vec3 n, bool mask);

}  // namespace lpv
