// Occlusion by the geometry volume: a wall between a light and a receiver region, and a doorway
// (scene in occlusion_scene.hpp).
#include <lpv/cpu_reference.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "occlusion_scene.hpp"

namespace {

namespace sh = lpv::shared;
using lpv::GvGrid;
using lpv::ShGrid;
using lpv::Surfel;
using lpv::Vpl;

using lpv::test::Hole;
using lpv::test::kWallX;
using lpv::test::region_flux;
constexpr int wall_x = kWallX;

GvGrid wall(Hole hole = {}) {
    return lpv::test::occlusion_wall(hole);
}

ShGrid lit_scene(const GvGrid& gv, bool occlusion) {
    return lpv::propagate(lpv::test::occlusion_source(), gv, lpv::test::kOcclusionIterations,
                          occlusion);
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
