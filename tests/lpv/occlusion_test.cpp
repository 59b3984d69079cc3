// Occlusion by the geometry volume: a wall between a light and a receiver region, and a doorway
// (scene in occlusion_scene.hpp).
#include <lpv/cpu_reference.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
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

namespace {

// A closed box of 8 cells (the extent that the default cell size gives a room's smallest
// dimension, auto_cell_size): the faces around cells [2, 10)^3 of a 12^3 grid covered, sunlit
// VPLs on a patch of its floor (normal +Y).
struct ClosedBox {
    ShGrid injected;
    GvGrid gv;
};

ClosedBox closed_box() {
    const int n = 12, lo = 2, hi = 10;
    ClosedBox b{ShGrid(n, 1.0f, glm::vec3(0.0f)), GvGrid(n, 1.0f, glm::vec3(0.0f))};
    std::vector<Surfel> walls;
    for (int u = lo; u < hi; ++u) {
        for (int v = lo; v < hi; ++v) {
            const float cu = u + 0.5f, cv = v + 0.5f;
            for (const float side : {float(lo), float(hi)}) {
                walls.push_back({{side, cu, cv}, glm::vec3(1, 0, 0), 1.0f});
                walls.push_back({{cu, side, cv}, glm::vec3(0, 1, 0), 1.0f});
                walls.push_back({{cu, cv, side}, glm::vec3(0, 0, 1), 1.0f});
            }
        }
    }
    lpv::inject_geometry(b.gv, walls);
    std::vector<Vpl> patch;
    for (int z = 0; z < 8; ++z)
        for (int x = 0; x < 8; ++x)
            patch.push_back({{4.5f + x * 0.25f, float(lo) + 0.01f, 3.5f + z * 0.25f},
                             glm::vec3(0, 1, 0),
                             glm::vec3(1.0f / 64.0f)});
    lpv::inject_vpls(b.injected, patch);
    return b;
}

TEST(Occlusion, AClosedBoxsAccumulatedLightConvergesAsPropagationsGrow) {
    // Its walls absorb everything that reaches them (covered faces), and compensated steps
    // conserve flux in between, so once the light has crossed the box and back (16 steps for 8
    // cells) the accumulation stops growing; with the uncompensated 2-band clamp and walls that
    // passed a quarter of the light it grew 1.44x from 16 to 32 propagations. (A box of 16
    // cells needs 32: measured 1.29x from 16 to 32, 1.04x from 32 to 64.)
    // The direction-preserving step's bundles are absorbed by the walls alike.
    const ClosedBox box = closed_box();
    for (auto mode : {lpv::PropagationMode::pencil, lpv::PropagationMode::direction_preserving}) {
        std::map<int, double> total;
        for (int iterations : {8, 16, 32, 64}) {
            total[iterations] =
                lpv::total_flux(lpv::propagate(box.injected, box.gv, iterations, true,
                                               lpv::PropagationForm::gather, mode))
                    .r;
            std::printf("closed box, mode %d, %2d propagations: accumulated flux %.4f\n", int(mode),
                        iterations, total[iterations]);
        }
        EXPECT_NEAR(total[32] / total[16], 1.0, 0.10) << int(mode);
        EXPECT_NEAR(total[64] / total[32], 1.0, 0.02) << int(mode);
    }
    // Nothing leaves: no light outside the box.
    const ShGrid acc = lpv::propagate(box.injected, box.gv, 32, true);
    double outside = 0;
    for (int k = 0; k < acc.n; ++k)
        for (int j = 0; j < acc.n; ++j)
            for (int i = 0; i < acc.n; ++i) {
                const bool in = i >= 2 && i < 10 && j >= 2 && j < 10 && k >= 2 && k < 10;
                if (!in) outside += std::abs(acc.r[acc.index(glm::ivec3(i, j, k))].x);
            }
    EXPECT_EQ(outside, 0.0);
}

}  // namespace
