// Placement of the LPV cascades and their RSM views (CPU side of the module).
#include <gtest/gtest.h>
#include <glm/gtc/matrix_access.hpp>

#include "engine/util/error.hpp"
#include "lpv/cascades.hpp"

namespace {

const eng::scene::Bounds kScene{{-50, -50, -50}, {50, 50, 50}};

TEST(CascadePlacement, EachCascadeDoublesTheCellAndIsCentredOnTheCamera) {
    const auto c = lpv::place_cascades(glm::vec3(1.3f, -2.1f, 0.4f), 0.5f, 4, 32, kScene);
    ASSERT_EQ(c.size(), 4u);
    for (size_t i = 0; i < c.size(); ++i) {
        EXPECT_FLOAT_EQ(c[i].cell_size, 0.5f * float(1 << i));
        const glm::vec3 offset = glm::vec3(1.3f, -2.1f, 0.4f) - c[i].centre();
        EXPECT_LE(glm::length(offset), std::sqrt(3.0f) * c[i].cell_size) << i;
        // Origins on whole cells of the cascade's own size.
        const glm::vec3 q = c[i].origin / c[i].cell_size;
        EXPECT_EQ(q, glm::round(q)) << i;
    }
}

TEST(CascadePlacement, SubCellMovesKeepTheGridWholeCellMovesShiftIt) {
    const glm::vec3 camera(0.1f, 0.1f, 0.1f);
    const auto a = lpv::place_cascades(camera, 0.5f, 4, 32, kScene);
    const auto b =
        lpv::place_cascades(camera + glm::vec3(0.35f, 0.0f, -0.05f), 0.5f, 4, 32, kScene);
    for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].origin, b[i].origin) << i;
    const auto s = lpv::place_cascades(camera + glm::vec3(1.0f, 0.0f, 0.0f), 0.5f, 4, 32, kScene);
    EXPECT_EQ(s[0].origin, a[0].origin + glm::vec3(1.0f, 0, 0));  // 2 cells of 0.5
    EXPECT_EQ(s[1].origin, a[1].origin + glm::vec3(1.0f, 0, 0));  // 1 cell of 1
    EXPECT_EQ(s[2].origin, a[2].origin);                          // half a cell of 2
}

TEST(CascadePlacement, ACameraOutsideTheSceneStillGetsCascadesOverIt) {
    const eng::scene::Bounds box{{-0.3f, 0, -0.6f}, {0.3f, 0.55f, 0}};
    const auto c = lpv::place_cascades(glm::vec3(0, 0.27f, 0.8f), 0.01f, 2, 32, box);
    // Cascade 0 (0.32 m) is pulled back into the box along Z, cascade 1 (0.64 m) centres on it.
    EXPECT_LE(c[0].origin.z + c[0].extent().z, box.max.z + c[0].cell_size);
    EXPECT_NEAR(c[1].centre().z, box.center().z, c[1].cell_size);
}

TEST(CascadePlacement, TheRsmViewCoversTheCube) {
    lpv::CascadeGrid g{glm::vec3(-4.0f), 0.25f, 32};
    const glm::vec3 sun = glm::normalize(glm::vec3(0.3f, -0.9f, 0.2f));
    const auto view = lpv::rsm_view(g, sun, 64, 1, kScene);
    for (int i = 0; i < 8; ++i) {
        const glm::vec3 corner =
            g.origin + g.extent() * glm::vec3(i & 1, (i >> 1) & 1, (i >> 2) & 1);
        const glm::vec4 clip = view.view_proj * glm::vec4(corner, 1.0f);
        EXPECT_LE(std::abs(clip.x), 1.0f);
        EXPECT_LE(std::abs(clip.y), 1.0f);
        EXPECT_GE(clip.z, 0.0f);
        EXPECT_LE(clip.z, 1.0f);
    }
    EXPECT_GT(view.texel_area, 0.0f);
}

TEST(CascadePlacement, TheRsmTexelAreaIsTheViewsWidthOverItsRenderedTexels) {
    // texel_area sets every rendered texel's flux (albedo x irradiance x area): it must be the
    // texel of the view the RSM is rendered with, rsm x supersample texels across, at any size.
    const glm::vec3 sun = glm::normalize(glm::vec3(0.3f, -0.9f, 0.2f));
    for (const uint32_t rsm : {32u, 64u, 256u}) {
        for (const uint32_t k : {1u, 4u}) {
            const lpv::CascadeGrid g{glm::vec3(-4.0f), 0.25f, 32};
            const lpv::RsmView v = lpv::rsm_view(g, sun, rsm, k, kScene);
            // Clip x spans 2 over the view's width: the length of view_proj's first row is
            // 2 / width.
            const float width = 2.0f / glm::length(glm::vec3(glm::row(v.view_proj, 0)));
            const float texel = width / float(rsm * k);
            EXPECT_NEAR(v.texel_area, texel * texel, 1e-4f * v.texel_area) << rsm << " " << k;
            // The cube's footprint (its diagonal across, 8 m x sqrt 3 at most) fits with a margin.
            EXPECT_GT(width, 8.0f) << rsm;
            EXPECT_LT(width, 8.0f * std::sqrt(3.0f) * 1.1f) << rsm;
        }
    }
}

TEST(CascadePlacement, TheRsmViewCoversOnlyTheSceneWhereTheSceneIsSmallerThanTheCube) {
    // A 1 m box in a 4 m cascade: the view covers the box's footprint, so its texels are about
    // 3x finer than the cube's would be, and its texels do not move while the cascade does
    // (both sides depend on the light's direction alone).
    const eng::scene::Bounds box{{-0.5f, 0.0f, -1.0f}, {0.5f, 1.0f, 0.0f}};
    const glm::vec3 sun = glm::normalize(glm::vec3(-0.1f, -0.94f, 0.32f));
    const lpv::CascadeGrid g{glm::vec3(-2.0f, -2.0f, -2.5f), 0.125f, 32};
    const lpv::RsmView v = lpv::rsm_view(g, sun, 64, 4, box);
    for (int i = 0; i < 8; ++i) {
        const glm::vec3 corner =
            glm::mix(box.min, box.max, glm::vec3(i & 1, (i >> 1) & 1, (i >> 2) & 1));
        const glm::vec4 clip = v.view_proj * glm::vec4(corner, 1.0f);
        EXPECT_LE(std::abs(clip.x), 1.0f) << i;
        EXPECT_LE(std::abs(clip.y), 1.0f) << i;
        EXPECT_GE(clip.z, 0.0f) << i;
        EXPECT_LE(clip.z, 1.0f) << i;
    }
    const float width = 2.0f / glm::length(glm::vec3(glm::row(v.view_proj, 0)));
    EXPECT_LT(width, 2.0f) << "the box's footprint is under 1.8 m across";
    EXPECT_GT(width, 1.0f);
    lpv::CascadeGrid moved = g;
    moved.origin += glm::vec3(0.125f, 0.25f, -0.375f);
    const lpv::RsmView w = lpv::rsm_view(moved, sun, 64, 4, box);
    // Its texels stay where they are; both cubes hold the box, so even its depth range (the
    // scene's) is the same: the whole view.
    EXPECT_EQ(w.view_proj, v.view_proj);
    EXPECT_EQ(w.texel_area, v.texel_area);
    // A scene larger than the cube: the cube's footprint, as before.
    const float cube =
        2.0f / glm::length(glm::vec3(glm::row(lpv::rsm_view(g, sun, 64, 4, kScene).view_proj, 0)));
    EXPECT_GT(cube, 4.0f);
    // A cube that overhangs the scene's edge: the view still covers what it holds of it.
    const eng::scene::Bounds field{{-3.0f, 0.0f, -3.0f}, {3.0f, 0.5f, 3.0f}};
    const lpv::CascadeGrid edge{glm::vec3(1.0f, -1.0f, 1.0f), 0.125f, 32};
    const lpv::RsmView e = lpv::rsm_view(edge, sun, 64, 4, field);
    const glm::vec3 lo = glm::max(field.min, edge.origin);
    const glm::vec3 hi = glm::min(field.max, edge.origin + edge.extent());
    for (int i = 0; i < 8; ++i) {
        const glm::vec3 corner = glm::mix(lo, hi, glm::vec3(i & 1, (i >> 1) & 1, (i >> 2) & 1));
        const glm::vec4 clip = e.view_proj * glm::vec4(corner, 1.0f);
        EXPECT_LE(std::abs(clip.x), 1.0f) << i;
        EXPECT_LE(std::abs(clip.y), 1.0f) << i;
        EXPECT_GE(clip.z, 0.0f) << i;
        EXPECT_LE(clip.z, 1.0f) << i;
    }
}

TEST(CascadePlacement, TheCascadesThatHoldTheWholeSceneShareOneRsmTile) {
    // Cascades whose cubes hold the whole scene have identical views (the scene's footprint and
    // depth range), so lpv.rsm renders their tile once; the others keep their own.
    const glm::vec3 sun = glm::normalize(glm::vec3(-0.3f, -0.9f, 0.2f));
    const auto tiles_of = [&](const eng::scene::Bounds& scene, float cell, bool share,
                              lpv::Uniforms& u, bool holds_scene) {
        const auto grids = lpv::place_cascades(0.5f * (scene.min + scene.max), cell, 4, 32, scene);
        for (size_t c = 0; c < grids.size(); ++c) {
            const lpv::RsmView v = lpv::rsm_view(grids[c], sun, 64, 4, scene);
            u.cascade[c].rsm_view_proj = v.view_proj;
            u.cascade[c].rsm.x = v.texel_area;
            // Nothing of the scene nearer the sun is clipped (it may shadow the cube); where
            // the cubes hold the scene, none of it at all.
            for (int i = 0; i < 8; ++i) {
                const glm::vec3 corner =
                    glm::mix(scene.min, scene.max, glm::vec3(i & 1, (i >> 1) & 1, (i >> 2) & 1));
                const float z = (v.view_proj * glm::vec4(corner, 1.0f)).z;
                EXPECT_GE(z, 0.0f) << c << " " << i;
                if (holds_scene) {
                    EXPECT_LE(z, 1.0f) << c << " " << i;
                }
            }
        }
        return lpv::assign_rsm_tiles(u, uint32_t(grids.size()), share);
    };
    // A 1 m box: the 4, 8, 16 and 32 m cascades all hold it.
    const eng::scene::Bounds box{{-0.5f, 0.0f, -1.0f}, {0.5f, 1.0f, 0.0f}};
    lpv::Uniforms u;
    ASSERT_EQ(tiles_of(box, 0.125f, true, u, true), 1u);
    for (int c = 0; c < 4; ++c) {
        EXPECT_EQ(u.cascade[c].rsm.y, 0.0f) << c;
        EXPECT_EQ(u.cascade[c].rsm.w, 1.0f) << c;
    }
    EXPECT_EQ(u.cascade[0].rsm.z, 0.0f);
    // Not sharing (rsm_supersample 1, whose tiles are the VPL images): a tile each.
    lpv::Uniforms own;
    ASSERT_EQ(tiles_of(box, 0.125f, false, own, true), 4u);
    for (int c = 0; c < 4; ++c) {
        EXPECT_EQ(own.cascade[c].rsm.y, float(c)) << c;
        EXPECT_EQ(own.cascade[c].rsm.z, float(c)) << c;
    }
    // A 40 m scene at 0.5 m cells: the 16 and 32 m cascades see parts of it, the 64 and 128 m
    // ones all of it, and share the 64 m one's tile.
    const eng::scene::Bounds yard{{-20.0f, 0.0f, -20.0f}, {20.0f, 10.0f, 20.0f}};
    lpv::Uniforms w;
    ASSERT_EQ(tiles_of(yard, 0.5f, true, w, false), 3u);
    for (int c = 0; c < 4; ++c) EXPECT_EQ(w.cascade[c].rsm.y, float(std::min(c, 2))) << c;
    for (int t = 0; t < 3; ++t) EXPECT_EQ(w.cascade[t].rsm.z, float(t)) << t;
}

TEST(CascadePlacement, TheCascadesThatHoldTheWholeSceneAreVoxelizedOnOneGridFixedInTheWorld) {
    // The voxelization draws the scene once per grid (voxel_grids): the cascades that hold the
    // whole scene share one at the finest of their cells, its corner on whole pixels in world
    // space, holding the scene; the others keep their cube at kVoxelSamples pixels per cell.
    const auto grids_of = [](const eng::scene::Bounds& scene, const glm::vec3& camera, float cell,
                             lpv::Uniforms& u) {
        const auto cascades = lpv::place_cascades(camera, cell, 4, 32, scene);
        const std::vector<glm::vec4> grids = lpv::voxel_grids(cascades, scene);
        EXPECT_EQ(grids.size(), cascades.size());
        for (size_t c = 0; c < grids.size(); ++c) u.cascade[c].voxel_grid = grids[c];
        return std::make_pair(cascades, lpv::assign_voxel_tiles(u, uint32_t(cascades.size())));
    };
    const auto holds = [](const glm::vec4& grid, const eng::scene::Bounds& scene) {
        const glm::vec3 corner(grid),
            far = corner + glm::vec3(grid.w * float(lpv::kVoxelSamples * 32));
        return glm::all(glm::greaterThanEqual(scene.min, corner)) &&
               glm::all(glm::lessThanEqual(scene.max, far));
    };
    // A 1 m box: every cascade holds it and reads one tile, on 1/16 m pixels.
    const eng::scene::Bounds box{{-0.53f, 0.01f, -1.02f}, {0.47f, 1.01f, -0.02f}};
    lpv::Uniforms u;
    const auto [cascades, tiles] = grids_of(box, box.center(), 0.125f, u);
    ASSERT_EQ(tiles, 1u);
    const glm::vec4 shared = u.cascade[0].voxel_grid;
    EXPECT_EQ(shared.w, 0.0625f);
    EXPECT_TRUE(holds(shared, box));
    EXPECT_EQ(glm::vec3(shared) / shared.w, glm::round(glm::vec3(shared) / shared.w));
    for (int c = 0; c < 4; ++c) {
        EXPECT_EQ(u.cascade[c].voxel_grid, shared) << c;
        EXPECT_EQ(u.cascade[c].voxel.x, 0) << c;
        EXPECT_EQ(u.cascade[c].voxel.z, 1) << c;
    }
    EXPECT_EQ(u.cascade[0].voxel.y, 0);
    // It does not move with the cascades: the same cascades moved by whole cells, still holding
    // the box, the same grid.
    std::vector<lpv::CascadeGrid> moved = cascades;
    for (size_t c = 0; c < moved.size(); ++c) {
        moved[c].origin += glm::vec3(1.0f, -1.0f, 0.0f) * moved[c].cell_size;
        ASSERT_TRUE(glm::all(glm::greaterThanEqual(box.min, moved[c].origin))) << c;
    }
    for (const glm::vec4& g : lpv::voxel_grids(moved, box)) EXPECT_EQ(g, shared);
    // A 40 m yard at 0.5 m cells: the 16 and 32 m cascades see parts of it and keep their own
    // cubes; the 64 and 128 m ones share a grid at the 64 m one's 2 m cells (1 m pixels).
    const eng::scene::Bounds yard{{-20.2f, 0.0f, -19.9f}, {20.1f, 10.0f, 20.3f}};
    lpv::Uniforms w;
    const auto [yard_cascades, yard_tiles] = grids_of(yard, yard.center(), 0.5f, w);
    ASSERT_EQ(yard_tiles, 3u);
    for (int c = 0; c < 2; ++c) {
        EXPECT_EQ(w.cascade[c].voxel_grid, glm::vec4(yard_cascades[size_t(c)].origin,
                                                     0.5f * yard_cascades[size_t(c)].cell_size))
            << c;
        EXPECT_EQ(w.cascade[c].voxel.x, c);
        EXPECT_EQ(w.cascade[c].voxel.y, c);
    }
    EXPECT_EQ(w.cascade[2].voxel_grid, w.cascade[3].voxel_grid);
    EXPECT_EQ(w.cascade[2].voxel_grid.w, 1.0f);
    EXPECT_TRUE(holds(w.cascade[2].voxel_grid, yard));
    EXPECT_EQ(w.cascade[3].voxel.x, 2);
    EXPECT_EQ(w.cascade[2].voxel.y, 2);
    // A host's cascades of 1/128 and 2 m cells, both holding a 0.2 m box: the coarse one is 256
    // times coarser (its share of a face per fragment would round to nothing in fixed point)
    // and keeps its own grid.
    const eng::scene::Bounds small{{0.01f, 0.01f, 0.01f}, {0.21f, 0.21f, 0.21f}};
    const std::vector<glm::vec4> far_apart =
        lpv::voxel_grids({lpv::CascadeGrid{glm::vec3(0.0f), 0.0078125f, 32},
                          lpv::CascadeGrid{glm::vec3(0.0f), 2.0f, 32}},
                         small);
    EXPECT_EQ(far_apart[0].w, 0.00390625f);
    EXPECT_EQ(far_apart[1], glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
    // A scene as wide as its cube, whose snapped grid would lose its far edge: the cube's own.
    const lpv::CascadeGrid exact{glm::vec3(0.25f, 0.0f, 0.0f), 1.0f, 32};
    const eng::scene::Bounds wide{{0.25f, 0.0f, 0.0f}, {32.25f, 1.0f, 1.0f}};
    EXPECT_EQ(lpv::voxel_grids({exact}, wide)[0], glm::vec4(exact.origin, 0.5f));
}

TEST(SkyLight, TheCascadesThatHoldTheWholeSceneShareOneViewOfItsSphere) {
    // The sky's depth views (lpv::sky_uniforms): the cascades that hold the whole scene share
    // one row of the atlas, the view of the scene's sphere and a margin of two finest cells'
    // diagonals (the propagation box's cells reach one beyond the scene); the others keep their
    // cube's sphere.
    const eng::scene::Bounds box{{-0.53f, 0.01f, -1.02f}, {0.47f, 1.01f, -0.02f}};
    const auto cascades = lpv::place_cascades(box.center(), 0.125f, 4, 32, box);
    const lpv::SkyUniforms u = lpv::sky_uniforms(cascades, box, 32);
    const glm::vec3 centre = box.center();
    const float radius = 0.5f * glm::length(box.max - box.min) + 2.0f * std::sqrt(3.0f) * 0.125f;
    for (int c = 0; c < 4; ++c) {
        EXPECT_EQ(u.reach[c].y, 0.0f) << c;
        EXPECT_EQ(u.reach[c].w, 1.0f) << c;
        EXPECT_NEAR(glm::distance(glm::vec3(u.cascade[c]), centre), 0.0f, 1e-6f) << c;
        EXPECT_NEAR(u.cascade[c].w, radius, 1e-5f) << c;
    }
    EXPECT_EQ(u.reach[0].z, 0.0f);
    // Every cell of the box's cascades within a finest cell of the scene lies inside the view.
    for (int i = 0; i < 8; ++i) {
        const glm::vec3 corner = glm::mix(box.min - 1.5f * 0.125f, box.max + 1.5f * 0.125f,
                                          glm::vec3(i & 1, (i >> 1) & 1, (i >> 2) & 1));
        EXPECT_LE(glm::distance(corner, glm::vec3(u.cascade[0])), u.cascade[0].w) << i;
    }
    // A 40 m yard at 0.5 m cells: the 16 and 32 m cascades keep their cubes' spheres, the 64 and
    // 128 m ones share the yard's.
    const eng::scene::Bounds yard{{-20.2f, 0.0f, -19.9f}, {20.1f, 10.0f, 20.3f}};
    const auto wide = lpv::place_cascades(yard.center(), 0.5f, 4, 32, yard);
    const lpv::SkyUniforms w = lpv::sky_uniforms(wide, yard, 32);
    EXPECT_EQ(w.reach[0].w, 3.0f);
    for (int c = 0; c < 2; ++c) {
        EXPECT_EQ(glm::vec3(w.cascade[c]), wide[size_t(c)].centre()) << c;
        EXPECT_EQ(w.reach[c].y, float(c)) << c;
    }
    EXPECT_EQ(w.cascade[2], w.cascade[3]);
    EXPECT_EQ(w.reach[2].y, 2.0f);
    EXPECT_EQ(w.reach[3].y, 2.0f);
    EXPECT_EQ(w.reach[2].z, 2.0f);
}

TEST(CascadePlacement, LightPropagatesWithinACellOfTheScenesBounds) {
    // A 32^3 grid of 1 m cells at the origin and a scene from (4.5, 0, 10.2) to (12, 3.99, 40):
    // the cells it touches, and one more on each side, clamped to the grid.
    const lpv::CascadeGrid g{glm::vec3(0.0f), 1.0f, 32};
    const eng::scene::Bounds scene{{4.5f, 0.0f, 10.2f}, {12.0f, 3.99f, 40.0f}};
    const lpv::PropagationBox box = lpv::propagation_box(g, scene);
    EXPECT_EQ(box.first, glm::ivec3(3, 0, 9));
    EXPECT_EQ(box.last, glm::ivec3(13, 4, 31));
    // A scene wider than the grid: the whole grid.
    const lpv::PropagationBox all = lpv::propagation_box(g, kScene);
    EXPECT_EQ(all.first, glm::ivec3(0));
    EXPECT_EQ(all.last, glm::ivec3(31));
    // A scene the grid misses: nothing (first beyond last on that axis).
    const eng::scene::Bounds far{{40.0f, 0.0f, 0.0f}, {50.0f, 1.0f, 1.0f}};
    const lpv::PropagationBox none = lpv::propagation_box(g, far);
    EXPECT_GT(none.first.x, none.last.x);
    // Every point of the scene, moved half a cell along any normal, has its trilinear cells
    // (those whose centres are within a cell of it) in the box: what the resolve reads.
    for (int i = 0; i < 8; ++i) {
        const glm::vec3 corner =
            glm::mix(scene.min, scene.max, glm::vec3(i & 1, (i >> 1) & 1, (i >> 2) & 1));
        for (const float out : {-0.5f, 0.5f}) {
            const glm::vec3 q = corner + glm::vec3(out) * g.cell_size;
            const glm::ivec3 lo(glm::floor((q - g.origin) / g.cell_size - 0.5f));
            for (int a = 0; a < 3; ++a) {
                if (lo[a] + 1 < 0 || lo[a] > 31) continue;  // beyond the grid: clamped reads
                EXPECT_GE(std::max(lo[a], 0), box.first[a]) << i << " " << a;
                EXPECT_LE(std::min(lo[a] + 1, 31), box.last[a]) << i << " " << a;
            }
        }
    }
}

TEST(CascadePlacement, TheRsmsVplGridStaysPutInLightSpaceAsTheCascadeMoves) {
    // A cascade that moves by whole cells must see the same VPL grid in light space, or every
    // move changes which VPL texels a sunlit area's edges fall in, and so its flux and where it
    // is injected. Until 2026-12-21 the centre snapped to side / rsm while the view's texels
    // were (side + 2 texel) / rsm: the grid slid by up to a fifth of a VPL per move.
    const glm::vec3 sun = glm::normalize(glm::vec3(0.3f, -0.9f, 0.2f));
    const glm::vec3 point(0.37f, 1.21f, -0.83f);  // any fixed world point
    for (const uint32_t rsm : {32u, 48u, 64u}) {
        const lpv::CascadeGrid g{glm::vec3(-4.0f), 0.25f, 32};
        const lpv::RsmView a = lpv::rsm_view(g, sun, rsm, 4, kScene);
        const auto vpl_coordinate = [&](const lpv::RsmView& v) {
            const glm::vec4 clip = v.view_proj * glm::vec4(point, 1.0f);
            return (glm::vec2(clip) * 0.5f + 0.5f) * float(rsm);
        };
        float worst = 0.0f;
        for (int move = 1; move <= 7; ++move) {
            for (int axis = 0; axis < 3; ++axis) {
                lpv::CascadeGrid moved = g;
                moved.origin[axis] += float(move) * g.cell_size;
                const glm::vec2 d =
                    vpl_coordinate(lpv::rsm_view(moved, sun, rsm, 4, kScene)) - vpl_coordinate(a);
                const glm::vec2 off = glm::abs(d - glm::round(d));
                worst = std::max({worst, off.x, off.y});
                ASSERT_TRUE(std::isfinite(d.x) && std::isfinite(d.y)) << rsm;
            }
        }
        EXPECT_LT(worst, 2e-3f) << "RSM " << rsm << ": the VPL grid slid by " << worst
                                << " of a VPL";
    }
}

TEST(CascadePlacement, TheRsmIsRenderedAtLeast256TexelsWideUnlessToldOtherwise) {
    lpv::Settings s;  // 64^2 VPLs
    EXPECT_EQ(lpv::rsm_supersample(s), 4u);
    EXPECT_EQ(lpv::rsm_render_size(s), 256u);
    EXPECT_EQ(lpv::rsm_vpl_slots(s), 8u);
    s.rsm_size = 48;  // not a divisor of 256: the next multiple above
    EXPECT_EQ(lpv::rsm_render_size(s), 288u);
    s.rsm_size = 512;
    EXPECT_EQ(lpv::rsm_supersample(s), 1u);
    EXPECT_EQ(lpv::rsm_vpl_slots(s), 1u) << "the rendered RSM is the VPLs";
    s.rsm_size = 2048;
    s.cascades = 4;  // 8192 wide already: no room to supersample, and none needed
    EXPECT_EQ(lpv::rsm_supersample(s), 1u);
    s = {};
    s.rsm_supersample = 2;
    EXPECT_EQ(lpv::rsm_render_size(s), 128u);
    EXPECT_EQ(lpv::rsm_vpl_slots(s), 4u);
    s.rsm_supersample = 16;
    EXPECT_EQ(lpv::rsm_vpl_slots(s), 16u) << "at most LPV_VPL_MAX_SLOTS";
    for (const auto& [size, k] : {std::pair{64u, 17u}, std::pair{1024u, 4u}}) {
        s = {};
        s.rsm_size = size;
        s.rsm_supersample = k;
        try {
            lpv::validate(s);
            FAIL() << "accepted " << size << " at " << k << "x";
        } catch (const eng::Error& e) {
            EXPECT_NE(std::string(e.what()).find("supersampling"), std::string::npos) << e.what();
        }
    }
}

TEST(CascadePlacement, AbsurdSettingsAreRefusedByName) {
    lpv::Settings s;
    s.grid = 1000;
    EXPECT_THROW(lpv::validate(s), eng::Error);
    s = {};
    try {
        lpv::apply_variant(s, "magic");
        FAIL();
    } catch (const eng::Error& e) {
        EXPECT_NE(std::string(e.what()).find("compute-gather"), std::string::npos);
    }
    s = {};
    s.cell_size = -1.0f;
    EXPECT_THROW(lpv::validate(s), eng::Error);
    s = {};
    s.propagation = lpv::Propagation(3);
    try {
        lpv::validate(s);
        FAIL() << "accepted propagation 3";
    } catch (const eng::Error& e) {
        EXPECT_NE(std::string(e.what()).find("DirectionPreserving"), std::string::npos) << e.what();
    }
    for (uint32_t bounces : {0u, 5u}) {
        s = {};
        s.bounces = bounces;
        try {
            lpv::validate(s);
            FAIL() << "accepted " << bounces << " bounces";
        } catch (const eng::Error& e) {
            EXPECT_NE(std::string(e.what()).find("bounces"), std::string::npos) << e.what();
        }
    }
    EXPECT_THROW(lpv::place_cascades(glm::vec3(0), 0.0f, 4, 32, kScene), eng::Error);
}

TEST(CascadePlacement, OnlyWhatShapesTheVolumesRebuildsThem) {
    lpv::Settings a, b;
    b.intensity = 3.0f;
    b.damping = true;
    b.resolve = lpv::Resolve::Full;
    EXPECT_TRUE(lpv::same_volumes(a, b)) << "resolve-only settings";
    a.fog = 0.01f;
    b.fog = 0.05f;
    EXPECT_TRUE(lpv::same_volumes(a, b)) << "the fog's density is the fog node's";
    b.fog = 0.0f;
    EXPECT_FALSE(lpv::same_volumes(a, b)) << "fog on or off: the sun's volume or none";
    b.fog = a.fog;
    b.sky_light = true;
    EXPECT_FALSE(lpv::same_volumes(a, b)) << "the sky light's volume";
    b.sky_light = false;
    // The extensions that shape or keep volumes rebuild them.
    for (auto change : {+[](lpv::Settings& s) { s.glossy = true; },
                        +[](lpv::Settings& s) { s.translucency = true; },
                        +[](lpv::Settings& s) { s.bounces = 2; }}) {
        lpv::Settings c = b;
        change(c);
        EXPECT_FALSE(lpv::same_volumes(b, c));
    }
    b.propagations = 8;
    EXPECT_FALSE(lpv::same_volumes(a, b));
}

}  // namespace

namespace {

// The 24 corners (4 per face, as a mesh has them) of an axis-aligned box.
void add_box(eng::scene::Scene& s, glm::vec3 lo, glm::vec3 hi) {
    for (int face = 0; face < 6; ++face) {
        for (int k = 0; k < 8; ++k) {
            const glm::ivec3 corner(k & 1, (k >> 1) & 1, (k >> 2) & 1);
            if (corner[face / 2] != face % 2) continue;
            s.vertices.push_back({glm::mix(lo, hi, glm::vec3(corner))});
        }
    }
}

}  // namespace

TEST(CascadePlacement, TheAutomaticCellComesFromAStreetsBuildingsNotItsFarTowers) {
    // A street of 16 buildings 8-24 m high on 800 m of ground, and 6 towers 40-70 m high
    // 150-350 m away (the truth kit's town): its full bounds are 71 m high, but its towers, 13 %
    // of its vertices, should not set the finest cell; the coarser cascades serve them.
    eng::scene::Scene town;
    add_box(town, {-400, -1, -400}, {400, 0, 400});
    const float heights[] = {12, 18, 9, 24, 15, 8, 20, 14};
    for (int i = 0; i < 8; ++i) {
        const float z0 = -8.0f - 14.0f * float(i);
        add_box(town, {-34, 0, z0 - 12}, {-10, heights[i], z0});
        add_box(town, {10, 0, z0 - 12}, {34, heights[(i + 3) % 8], z0});
    }
    const glm::vec3 towers[] = {{-60, -180, 50},  {20, -220, 70}, {90, -160, 40},
                                {-120, -300, 60}, {60, -340, 65}, {150, -260, 45}};
    for (const glm::vec3& t : towers)
        add_box(town, {t.x - 15, 0, t.y - 15}, {t.x + 15, t.z, t.y + 15});
    const float cell = lpv::auto_cell_size(town.bounds(), lpv::robust_bounds(town));
    EXPECT_NEAR(cell, 1.4f * 24.0f / 8.0f, 1e-3f);  // the tallest street building's height
    // A room keeps an eighth of its height: its robust bounds are its bounds.
    eng::scene::Scene room;
    add_box(room, {0, 0, 0}, {6, 3, 4});
    EXPECT_NEAR(lpv::auto_cell_size(room.bounds(), lpv::robust_bounds(room)), 3.0f / 8.0f, 1e-5f);
}

TEST(SkyLight, ItsDirectionsCoverTheUpperHemisphereInEqualSolidAngles) {
    // kSkyDirections unit directions above the horizon, each 2 pi / N of the hemisphere: the
    // cosine-weighted sum of their solid angles is the hemisphere's pi (the midpoint rule in
    // cos(zenith) is exact for it), and the golden-angle spread leaves no side favoured.
    const std::vector<glm::vec3> d = lpv::sky_directions();
    ASSERT_EQ(d.size(), size_t(lpv::kSkyDirections));
    const double solid_angle = 2.0 * 3.14159265358979 / double(d.size());
    double cosine = 0.0;
    glm::dvec3 mean(0.0);
    for (const glm::vec3& v : d) {
        EXPECT_NEAR(glm::length(v), 1.0f, 1e-5f);
        EXPECT_GT(v.y, 0.0f);
        cosine += double(v.y) * solid_angle;
        mean += glm::dvec3(v) / double(d.size());
    }
    EXPECT_NEAR(cosine, 3.14159265358979, 1e-4);
    EXPECT_LT(std::abs(mean.x), 0.05);
    EXPECT_LT(std::abs(mean.z), 0.05);
    EXPECT_NEAR(mean.y, 0.5, 1e-4);  // the hemisphere's mean cosine
    // The sky light's uniforms carry them with their solid angles, and refuse more cascades
    // than they hold.
    const std::vector<lpv::CascadeGrid> one{{glm::vec3(0.0f), 1.0f, 32}};
    const lpv::SkyUniforms u = lpv::sky_uniforms(one, {glm::vec3(0.0f), glm::vec3(32.0f)}, 32);
    double total = 0.0;
    for (int k = 0; k < lpv::kSkyDirections; ++k) {
        EXPECT_EQ(glm::vec3(u.direction[k]), d[size_t(k)]);
        total += u.direction[k].w;
    }
    EXPECT_NEAR(total, 2.0 * 3.14159265358979, 1e-4);
    EXPECT_EQ(u.dims, glm::uvec4(lpv::kSkyDirections, 1, 64, 32));
    try {
        (void)lpv::sky_uniforms(std::vector<lpv::CascadeGrid>(lpv::kMaxCascades + 1), {}, 32);
        ADD_FAILURE() << "accepted more cascades than the uniforms hold";
    } catch (const eng::Error& e) {
        EXPECT_NE(std::string(e.what()).find("at most 8"), std::string::npos) << e.what();
    }
}
