#pragma once
// CPU reference of LPV injection, propagation and resolve: plain loops over the maths shared with
// the shaders (lpv_math.h), the ground truth that GPU variants are compared against. Grid
// conventions are in grid.hpp.
#include "lpv/grid.hpp"
#include "lpv/lpv_math.hpp"

#include <glm/glm.hpp>

#include <span>

namespace lpv {

using ShRgb = shared::ShRgb;

// A virtual point light: an RSM texel. flux is the reflected flux per channel (W), normal unit.
struct Vpl {
    glm::vec3 position{0.0f};
    glm::vec3 normal{0.0f, 0.0f, 1.0f};
    glm::vec3 flux{0.0f};
};

// A blocker sample for the geometry volume (an RSM or G-buffer texel): area in world units^2.
struct Surfel {
    glm::vec3 position{0.0f};
    glm::vec3 normal{0.0f, 0.0f, 1.0f};
    float area = 0.0f;
};

// Adds each VPL's coefficients sh_cos(n) * flux / pi into the cell containing p + 0.5 s n (half a
// cell along the normal, against self-illumination). VPLs whose shifted position falls outside
// the grid (or is not finite) are dropped.
void inject_vpls(ShGrid& grid, std::span<const Vpl> vpls);

// Writes each surfel's blocking potential sh_cos(n) * clamp(area / s^2, 0, 1) into the GV cell
// whose centre is nearest, floor((p - origin) / s + 0.5); outside surfels are dropped. Several
// surfels in one cell keep the per-coefficient maximum: what the graphics path's MAX blending and
// a compute path's order-preserving float atomicMax (floats mapped to ordered uints) produce, and
// independent of the order surfels arrive in. The maximum starts from "empty" (a cell's first
// surfel is stored as is); a cell that is exactly zero counts as empty.
void inject_geometry(GvGrid& gv, std::span<const Surfel> surfels);

// The GV at the centre of the face shared by destination cell dst and its source
// dst - neighbour_dir(i): the average of the 4 GV cells at that face's corners (what trilinear
// sampling at shared::gv_face_texcoord gives), zero-bordered.
[[nodiscard]] glm::vec4 gv_at_face(const GvGrid& gv, glm::ivec3 dst, int neighbour);

// One propagation iteration, gather form: dst is reset to src's shape and cleared, then every cell
// sums shared::propagate_neighbour over its (up to) 6 in-grid sources, each occluded by the GV at
// the shared face. gv must have src's shape (pass an all-zero GV for no occlusion); dst must be
// another grid than src.
void propagate_step(const ShGrid& src, const GvGrid& gv, ShGrid& dst);

// The same iteration in scatter form (every source adds into its in-grid neighbours): the order of
// the GPU's atomics / additive blending. Equal to propagate_step up to float rounding.
void propagate_step_scatter(const ShGrid& src, const GvGrid& gv, ShGrid& dst);

enum class PropagationForm { gather, scatter };

// The accumulated light after `iterations` steps: injected + step_1 + ... + step_N, where step_1
// reads `injected` and step_k reads step_{k-1} (ping-pong; each step's output starts cleared).
// With occlusion off the GV is ignored (visibility 1) and may be empty.
[[nodiscard]] ShGrid propagate(const ShGrid& injected, const GvGrid& gv, int iterations,
                               bool occlusion, PropagationForm form = PropagationForm::gather);

// Total flux per channel (r, g, b): sum over cells of the integral of I(w) = <c, sh_dir(w)> over
// the sphere, i.e. 2 sqrt(pi) * (sum of DC coefficients). Summed in double.
[[nodiscard]] glm::vec3 total_flux(const ShGrid& grid);

// Trilinear sample of all three channels at a world position, cell-centred (exact at cell
// centres), clamped to the outermost cell centres like a clamp-to-edge sampler.
[[nodiscard]] ShRgb sample_trilinear(const ShGrid& grid, glm::vec3 world_pos);

// Resolve: max(0, <c, sh_cos(-n)>), the light arriving at a surface of unit normal n.
[[nodiscard]] float irradiance(const glm::vec4& c, const glm::vec3& n);
[[nodiscard]] glm::vec3 irradiance(const ShRgb& c, const glm::vec3& n);

}  // namespace lpv
