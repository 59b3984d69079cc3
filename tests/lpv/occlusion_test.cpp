// Occlusion by the geometry volume: a wall between a light and a receiver region, and a doorway
// (scene in occlusion_scene.hpp).
#include <lpv/cpu_reference.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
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

TEST(Occlusion, AFullyCoveredFaceBlocksAllLightThroughItAndNoneAlongIt) {
    // A wall's face of area s^2 covers it: nothing passes, from either side; the same surfel
    // lying along the face's normal (a floor seen by a wall's face) covers nothing of it.
    GvGrid gv(4, 1.0f, glm::vec3(0.0f));
    const std::vector<lpv::Surfel> wall_surfels = {
        {glm::vec3(2.0f, 1.5f, 1.5f), glm::vec3(-1, 0, 0), 1.0f},
        {glm::vec3(1.5f, 2.0f, 1.5f), glm::vec3(1, 0, 0), 1.0f}};
    lpv::inject_geometry(gv, wall_surfels);
    EXPECT_EQ(lpv::face_visibility(gv, glm::ivec3(2, 1, 1), 0), 0.0f);  // from cell 1 to 2
    EXPECT_EQ(lpv::face_visibility(gv, glm::ivec3(1, 1, 1), 1), 0.0f);  // from cell 2 to 1
    EXPECT_EQ(lpv::face_visibility(gv, glm::ivec3(1, 2, 1), 2), 1.0f);  // along it
}

TEST(Occlusion, ACoveredWallRemovesAllTheLightBehindIt) {
    const ShGrid open = lit_scene(wall(), false);
    const ShGrid blocked = lit_scene(wall(), true);
    const double without = region_flux(open, wall_x);
    const double with = region_flux(blocked, wall_x);
    RecordProperty("behind_wall_ratio", std::to_string(with / without));
    ASSERT_GT(without, 0.1);
    // Every path into x >= 8 crosses a face of the plane x = 8, which the wall covers.
    EXPECT_EQ(with, 0.0);
}

TEST(Occlusion, DoorwayLetsLightThroughTheWall) {
    const Hole hole{11, 14};  // the faces of cells 11..14 (on both in-plane axes) are open
    const ShGrid solid = lit_scene(wall(), true);
    const ShGrid door = lit_scene(wall(hole), true);
    const ShGrid open = lit_scene(wall(), false);
    const double behind_solid = region_flux(solid, wall_x);
    const double behind_door = region_flux(door, wall_x);
    std::printf("behind the wall: solid %.4f, doorway %.4f, no wall %.4f\n", behind_solid,
                behind_door, region_flux(open, wall_x));
    EXPECT_EQ(behind_solid, 0.0);
    EXPECT_GT(behind_door, 0.1 * region_flux(open, wall_x));
    EXPECT_LT(behind_door, region_flux(open, wall_x));
    // Straight behind the opening the light passes almost as if there were no wall.
    const double through_door = region_flux(door, wall_x, 11, 14);
    EXPECT_GT(through_door, 0.8 * region_flux(open, wall_x, 11, 14));
}

}  // namespace
