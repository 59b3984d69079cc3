// Occlusion by the geometry volume: a wall between a light and a receiver region, and a doorway.
//
// Scene (cell size 1, 24^3 cells): a VPL with normal +X in cell (5, 12, 12); a wall of surfels of
// area s^2 facing the VPL (normal -X) on the GV plane x = 8, i.e. on the faces between LPV cells
// x = 7 and x = 8, covering the whole grid cross-section; the receiver region is every cell with
// x >= 8, behind the wall. 8 iterations with occlusion.
#include <lpv/cpu_reference.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace {

namespace sh = lpv::shared;
using lpv::GvGrid;
using lpv::ShGrid;
using lpv::Surfel;
using lpv::Vpl;

constexpr int grid_n = 24;
constexpr int wall_x = 8;
constexpr int iterations = 8;
const glm::ivec3 source_cell(5, 12, 12);

struct Hole {
    int lo = 0, hi = -1;  // GV indices [lo, hi] left open on both in-plane axes
};

GvGrid wall(Hole hole = {}) {
    GvGrid gv(grid_n, 1.0f, glm::vec3(0.0f));
    std::vector<Surfel> surfels;
    for (int k = 0; k < grid_n; ++k) {
        for (int j = 0; j < grid_n; ++j) {
            const bool open = j >= hole.lo && j <= hole.hi && k >= hole.lo && k <= hole.hi;
            if (open) continue;
            surfels.push_back(
                {gv.cell_centre(glm::ivec3(wall_x, j, k)), glm::vec3(-1, 0, 0), 1.0f});
        }
    }
    lpv::inject_geometry(gv, surfels);
    return gv;
}

ShGrid lit_scene(const GvGrid& gv, bool occlusion) {
    ShGrid injected(grid_n, 1.0f, glm::vec3(0.0f));
    const glm::vec3 n(1, 0, 0);
    const Vpl vpl{injected.cell_centre(source_cell) - 0.25f * n, n, glm::vec3(1.0f)};
    lpv::inject_vpls(injected, std::span<const Vpl>(&vpl, 1));
    return lpv::propagate(injected, gv, iterations, occlusion);
}

// Flux (red channel) in the cells with x >= x_min and both other indices in [lo, hi].
double region_flux(const ShGrid& g, int x_min, int lo = 0, int hi = grid_n - 1) {
    double sum = 0.0;
    for (int k = lo; k <= hi; ++k)
        for (int j = lo; j <= hi; ++j)
            for (int i = x_min; i < g.n; ++i)
                sum += sh::cell_flux(g.r[g.index(glm::ivec3(i, j, k))]);
    return sum;
}

TEST(Occlusion, FullBlockerFacingTheLightPassesOnlyTheTwoBandRemainder) {
    // A surfel of area s^2 facing the light stores sh_cos(-d); its 2-band blocking potential in
    // the light's direction is <sh_cos(-d), sh_dir(-d)> = 1/4 + 1/2 = 3/4, not 1: even a solid
    // wall lets a quarter of the head-on light through per crossing (the clamped cosine lobe is
    // too blurred in 2 bands to reach 1). Side faces, 26.6 degrees off axis, keep 0.30
    // (3/4 - 1/sqrt(5)).
    const glm::vec4 gv = sh::blocking_coeffs(glm::vec3(-1, 0, 0), 1.0f, 1.0f);
    EXPECT_NEAR(sh::gv_visibility(gv, sh::face_dir(0, 0)), 0.25f, 1e-6f);
    EXPECT_NEAR(sh::gv_visibility(gv, sh::face_dir(0, 1)), 0.75f - sh::LPV_INV_SQRT5, 1e-6f);
    // Light going the other way (towards the surfel's front) is not blocked at all.
    EXPECT_NEAR(sh::gv_visibility(gv, sh::face_dir(1, 0)), 1.0f, 1e-6f);
}

TEST(Occlusion, WallRemovesMostOfTheLightBehindIt) {
    const ShGrid open = lit_scene(wall(), false);
    const ShGrid blocked = lit_scene(wall(), true);
    const double without = region_flux(open, wall_x);
    const double with = region_flux(blocked, wall_x);
    RecordProperty("behind_wall_ratio", std::to_string(with / without));
    ASSERT_GT(without, 0.1);
    // Measured 0.226. A 2-band wall passes at best 1/4 of head-on light and 0.30 of the light
    // crossing it through side faces (see above), a little less overall because the wall's GV
    // also dims light running along its back. 0.35 keeps margin over that floor and still fails
    // when occlusion is ignored (1.0) or the wall only half counts, as when the GV is sampled
    // half a cell off its plane (measured 0.57).
    EXPECT_LT(with / without, 0.35);
    EXPECT_GT(with, 0.0);
}

TEST(Occlusion, DoorwayLetsLightThroughTheWall) {
    const Hole hole{11, 14};  // GV corners 11..14: the faces of cells 11..13 are fully open
    const ShGrid solid = lit_scene(wall(), true);
    const ShGrid door = lit_scene(wall(hole), true);
    const ShGrid open = lit_scene(wall(), false);
    // Behind the wall as a whole (measured: solid 0.139, doorway 0.537, no wall 0.618).
    const double behind_solid = region_flux(solid, wall_x);
    const double behind_door = region_flux(door, wall_x);
    EXPECT_GT(behind_door, 2.5 * behind_solid);
    EXPECT_LT(behind_door, region_flux(open, wall_x));
    // Straight behind the opening (cells 11..13 on both axes), the light passes almost as if
    // there were no wall (measured 0.358 vs 0.363; 0.085 behind the solid wall).
    const double through_door = region_flux(door, wall_x, 11, 13);
    EXPECT_GT(through_door, 0.9 * region_flux(open, wall_x, 11, 13));
    EXPECT_GT(through_door, 3.0 * region_flux(solid, wall_x, 11, 13));
}

}  // namespace
