// Injection of VPLs and surfels, grid conventions, resolve helpers, input validation.
#include <lpv/cpu_reference.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "lpv_test_util.hpp"

namespace {

namespace sh = lpv::shared;
using lpv::GvGrid;
using lpv::ShGrid;
using lpv::Surfel;
using lpv::Vpl;
using lpv::test::uniform;

TEST(Injection, ConservesFluxOfRandomVpls) {
    std::mt19937 rng(2);
    ShGrid grid(16, 0.5f, glm::vec3(-4.0f, 0.0f, 1.0f));
    const float extent = grid.n * grid.cell_size;
    std::vector<Vpl> vpls;
    glm::dvec3 expected(0.0);
    for (int v = 0; v < 2000; ++v) {
        // Half a cell of margin so that the normal shift never leaves the grid.
        const float m = 0.5f * grid.cell_size;
        const glm::vec3 p =
            grid.origin + glm::vec3(uniform(rng, m, extent - m), uniform(rng, m, extent - m),
                                    uniform(rng, m, extent - m));
        const glm::vec3 flux(uniform(rng, 0.0f, 2.0f), uniform(rng, 0.0f, 1.0f),
                             uniform(rng, 0.0f, 0.1f));
        vpls.push_back({p, lpv::test::random_unit(rng), flux});
        expected += glm::dvec3(flux);
    }
    lpv::inject_vpls(grid, vpls);
    const glm::vec3 total = lpv::total_flux(grid);
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(total[ch], expected[ch], 1e-5 * expected[ch]);
}

TEST(Injection, TotalFluxDoesNotDependOnRsmResolution) {
    // A lit floor patch seen by RSMs of different resolutions: each texel's flux is the
    // irradiance times the texel's area, so the injected total stays the same.
    const float irradiance = 3.0f, albedo = 0.5f, side = 4.0f;
    glm::vec3 totals[2];
    const int resolutions[2] = {16, 64};
    for (int r = 0; r < 2; ++r) {
        ShGrid grid(8, 1.0f, glm::vec3(0.0f));
        const int res = resolutions[r];
        const float texel = side / res;
        std::vector<Vpl> vpls;
        for (int y = 0; y < res; ++y)
            for (int x = 0; x < res; ++x)
                vpls.push_back(
                    {glm::vec3(2.0f + (x + 0.5f) * texel, 2.0f + (y + 0.5f) * texel, 1.2f),
                     glm::vec3(0, 0, 1), glm::vec3(albedo * irradiance * texel * texel)});
        lpv::inject_vpls(grid, vpls);
        totals[r] = lpv::total_flux(grid);
    }
    const float expected = albedo * irradiance * side * side;
    EXPECT_NEAR(totals[0].r, expected, 1e-5f * expected);
    EXPECT_NEAR(totals[1].r, totals[0].r, 1e-5f * expected);
}

TEST(Injection, VplLandsInCellHalfACellAlongItsNormal) {
    ShGrid grid(4, 2.0f, glm::vec3(10.0f, 0.0f, 0.0f));
    // x = 13.5 is in cell 1 ([12, 14)); shifted by +1 along +X it lands in cell 2.
    const Vpl vpl{glm::vec3(13.5f, 1.0f, 1.0f), glm::vec3(1, 0, 0), glm::vec3(1.0f, 2.0f, 3.0f)};
    lpv::inject_vpls(grid, std::span<const Vpl>(&vpl, 1));
    const std::size_t c = grid.index(glm::ivec3(2, 0, 0));
    // Per unit of the cell's cross-section: s^2 = 4.
    const glm::vec4 expected = sh::sh_cos(vpl.normal) / (std::numbers::pi_v<float> * 4.0f);
    for (int k = 0; k < 4; ++k) {
        EXPECT_FLOAT_EQ(grid.r[c][k], expected[k]);
        EXPECT_FLOAT_EQ(grid.g[c][k], 2.0f * expected[k]);
        EXPECT_FLOAT_EQ(grid.b[c][k], 3.0f * expected[k]);
    }
    EXPECT_NEAR(lpv::total_flux(grid).g, 2.0f, 1e-6f);
    // The mask: luminance flux per s^2 and the normal.
    const float luminance = sh::luminance_of(vpl.flux) / 4.0f;
    EXPECT_FLOAT_EQ(grid.m[c].w, luminance);
    EXPECT_FLOAT_EQ(grid.m[c].x, luminance);
}

TEST(Injection, DropsVplsOutsideTheGridAndNonFiniteOnes) {
    ShGrid grid(4, 1.0f, glm::vec3(0.0f));
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const std::vector<Vpl> vpls = {
        {glm::vec3(-0.1f, 1.0f, 1.0f), glm::vec3(0, 1, 0), glm::vec3(1.0f)},
        {glm::vec3(3.8f, 1.0f, 1.0f), glm::vec3(1, 0, 0), glm::vec3(1.0f)},  // shift: 4.3
        {glm::vec3(1.0f, 1.0f, 1e30f), glm::vec3(0, 0, 1), glm::vec3(1.0f)},
        {glm::vec3(nan, 1.0f, 1.0f), glm::vec3(0, 0, 1), glm::vec3(1.0f)}};
    lpv::inject_vpls(grid, vpls);
    EXPECT_EQ(lpv::total_flux(grid), glm::vec3(0.0f));
}

TEST(Injection, ASurfelCoversTheFaceOfEachAxisBetweenTheCellCentresAroundIt) {
    GvGrid gv(4, 1.0f, glm::vec3(0.0f));
    // At (1.3, 2.6, 0.2): along X it lies between the centres of cells 0 and 1 (0.5 and 1.5), so
    // it is on the face at x = 1 of cell (1, 2, 0); along Y between cells 2 and 3: the face at
    // y = 3 of cell (1, 3, 0); it is parallel to Z's faces.
    const glm::vec3 n = glm::normalize(glm::vec3(0.6f, 0.8f, 0.0f));
    const Surfel s{glm::vec3(1.3f, 2.6f, 0.2f), n, 0.5f};
    lpv::inject_geometry(gv, std::span<const Surfel>(&s, 1));
    EXPECT_FLOAT_EQ(gv.coverage[gv.index(glm::ivec3(1, 2, 0))].x, 0.5f * n.x);
    EXPECT_FLOAT_EQ(gv.coverage[gv.index(glm::ivec3(1, 3, 0))].y, 0.5f * n.y);
    float total = 0.0f;
    for (const glm::vec4& c : gv.coverage) total += c.x + c.y + c.z + c.w;
    EXPECT_FLOAT_EQ(total, 0.5f * (n.x + n.y));
    EXPECT_EQ(gv.at(glm::ivec3(-1, 0, 0)), glm::vec4(0.0f));
    EXPECT_EQ(gv.at(glm::ivec3(4, 0, 0)), glm::vec4(0.0f));
}

TEST(Injection, OneSourcesSurfelsAddUpAndAnotherSourceKeepsTheLarger) {
    GvGrid gv(4, 2.0f, glm::vec3(0.0f));
    // Two quarter-face surfels of one source on the face at x = 2 of cell (1, 1, 1): half covered.
    const std::vector<Surfel> rsm = {{glm::vec3(2.1f, 2.5f, 2.5f), glm::vec3(1, 0, 0), 1.0f},
                                     {glm::vec3(1.9f, 3.5f, 3.5f), glm::vec3(-1, 0, 0), 1.0f}};
    lpv::inject_geometry(gv, rsm);
    EXPECT_FLOAT_EQ(gv.coverage[gv.index(glm::ivec3(1, 1, 1))].x, 0.5f);
    // A second source seeing the same surface: not counted twice.
    const std::vector<Surfel> camera = {{glm::vec3(2.0f, 2.5f, 3.5f), glm::vec3(-1, 0, 0), 1.5f}};
    lpv::inject_geometry(gv, camera);
    EXPECT_FLOAT_EQ(gv.coverage[gv.index(glm::ivec3(1, 1, 1))].x, 0.5f);
    // More than the face: covered, and no more.
    const std::vector<Surfel> big = {{glm::vec3(2.0f, 2.5f, 3.5f), glm::vec3(1, 0, 0), 100.0f}};
    lpv::inject_geometry(gv, big);
    EXPECT_FLOAT_EQ(gv.coverage[gv.index(glm::ivec3(1, 1, 1))].x, 1.0f);
    // Non-finite surfels are dropped.
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const std::vector<Surfel> bad = {{glm::vec3(nan, 1.0f, 1.0f), glm::vec3(1, 0, 0), 1.0f},
                                     {glm::vec3(1.0f, 1e30f, 1.0f), glm::vec3(0, 1, 0), 1.0f}};
    const std::vector<glm::vec4> before = gv.coverage;
    lpv::inject_geometry(gv, bad);
    EXPECT_EQ(gv.coverage, before);
}

TEST(Injection, FaceVisibilityReadsTheFaceBetweenACellAndItsSource) {
    GvGrid gv(4, 1.0f, glm::vec3(0.0f));
    const glm::ivec3 dst(1, 2, 1);
    gv.coverage[gv.index(dst)] = glm::vec4(0.1f, 0.2f, 0.3f, 0.0f);  // its lower faces
    gv.coverage[gv.index(dst + glm::ivec3(1, 0, 0))].x = 0.4f;       // its upper faces
    gv.coverage[gv.index(dst + glm::ivec3(0, 1, 0))].y = 0.5f;
    gv.coverage[gv.index(dst + glm::ivec3(0, 0, 1))].z = 0.6f;
    // Neighbour i's source is at dst - neighbour_dir(i): +X's source is below, on the lower face.
    const float expected[6] = {0.9f, 0.6f, 0.8f, 0.5f, 0.7f, 0.4f};
    for (int nb = 0; nb < 6; ++nb)
        EXPECT_FLOAT_EQ(lpv::face_visibility(gv, dst, nb), expected[nb]) << nb;
}

TEST(LpvGrid, CellCentresAndLinearIndexFollowTheConvention) {
    const ShGrid grid(5, 0.5f, glm::vec3(1.0f, 2.0f, 3.0f));
    EXPECT_EQ(grid.cell_centre(glm::ivec3(0)), glm::vec3(1.25f, 2.25f, 3.25f));
    EXPECT_EQ(grid.cell_centre(glm::ivec3(4, 0, 2)), glm::vec3(3.25f, 2.25f, 4.25f));
    EXPECT_EQ(grid.index(glm::ivec3(1, 2, 3)), 1u + 5u * (2u + 5u * 3u));
    EXPECT_EQ(grid.r.size(), 125u);
    const GvGrid gv(5, 0.5f, glm::vec3(1.0f, 2.0f, 3.0f));
    EXPECT_EQ(gv.cell_centre(glm::ivec3(2, 0, 1)), glm::vec3(2.0f, 2.0f, 3.5f));
}

TEST(LpvGrid, RejectsAbsurdSizesAndCellSizes) {
    const glm::vec3 o(0.0f);
    EXPECT_THROW(ShGrid(0, 1.0f, o), eng::Error);
    EXPECT_THROW(ShGrid(-3, 1.0f, o), eng::Error);
    EXPECT_THROW(ShGrid(513, 1.0f, o), eng::Error);
    EXPECT_THROW(ShGrid(8, 0.0f, o), eng::Error);
    EXPECT_THROW(ShGrid(8, -1.0f, o), eng::Error);
    EXPECT_THROW(ShGrid(8, std::numeric_limits<float>::quiet_NaN(), o), eng::Error);
    EXPECT_THROW(ShGrid(8, std::numeric_limits<float>::infinity(), o), eng::Error);
    EXPECT_THROW(GvGrid(0, 1.0f, o), eng::Error);
    EXPECT_THROW(GvGrid(8, 0.0f, o), eng::Error);
    EXPECT_NO_THROW(ShGrid(1, 1e-3f, o));
}

TEST(LpvResolve, TrilinearSampleIsExactAtCentresAndClampsAtEdges) {
    ShGrid grid(3, 2.0f, glm::vec3(0.0f));
    for (std::size_t c = 0; c < grid.cell_count(); ++c) {
        grid.r[c] = glm::vec4(float(c));
        grid.g[c] = glm::vec4(2.0f * float(c));
        grid.b[c] = glm::vec4(-float(c));
    }
    const glm::ivec3 cell(1, 2, 0);
    const std::size_t idx = grid.index(cell);
    const lpv::LpvCell at = lpv::sample_trilinear(grid, grid.cell_centre(cell));
    EXPECT_FLOAT_EQ(at.r.x, float(idx));
    EXPECT_FLOAT_EQ(at.g.y, 2.0f * float(idx));
    EXPECT_FLOAT_EQ(at.b.w, -float(idx));
    // Midway between cells (0,0,0) and (1,0,0) along x.
    const lpv::LpvCell mid = lpv::sample_trilinear(grid, glm::vec3(2.0f, 1.0f, 1.0f));
    EXPECT_FLOAT_EQ(mid.r.x, 0.5f * (0.0f + 1.0f));
    // Outside the grid: clamped to the outermost centre.
    const lpv::LpvCell out = lpv::sample_trilinear(grid, glm::vec3(-50.0f, 5.0f, 1.0f));
    EXPECT_FLOAT_EQ(out.r.x, float(grid.index(glm::ivec3(0, 2, 0))));
}

TEST(LpvResolve, SurfaceFacingTheLightReceivesItAndBackFacingOneDoesNot) {
    // Light travelling along +X (a VPL lobe around +X) reaches a surface whose normal is -X.
    const glm::vec4 c = sh::vpl_coeffs(glm::vec3(1, 0, 0), 1.0f);
    const float facing = lpv::irradiance(c, glm::vec3(-1, 0, 0));
    // <sh_cos(x), sh_cos(x)> / pi = (pi / 4 + pi / 3) / pi = 7 / 12.
    EXPECT_NEAR(facing, 7.0f / 12.0f, 1e-6f);
    EXPECT_EQ(lpv::irradiance(c, glm::vec3(1, 0, 0)), 0.0f);
    lpv::LpvCell rgb{c, 2.0f * c, glm::vec4(0.0f), glm::vec4(0.0f)};
    const glm::vec3 e = lpv::irradiance(rgb, glm::vec3(-1, 0, 0));
    EXPECT_NEAR(e.g, 2.0f * facing, 1e-6f);
    EXPECT_EQ(e.b, 0.0f);
}

}  // namespace
