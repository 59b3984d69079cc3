// Injection of VPLs and surfels, grid conventions, resolve helpers, input validation.
#include <lpv/cpu_reference.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "engine/util/error.hpp"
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

// What inject_vpls puts into `grid` from texels, front sides and (translucency) far sides.
ShGrid injected(const ShGrid& like, const std::vector<lpv::RsmTexel>& texels) {
    ShGrid grid(like.n, like.cell_size, like.origin);
    for (const lpv::RsmTexel& t : texels) {
        const Vpl far{t.vpl.position, -t.vpl.normal, t.transmitted};
        lpv::inject_vpls(grid, std::span<const Vpl>(&t.vpl, 1));
        lpv::inject_vpls(grid, std::span<const Vpl>(&far, 1));
    }
    return grid;
}

// Towards a sun that grazes none of these tests' floors and walls (45 degrees to both), so
// that the merge weighs every texel 1 (lpv_math.h, rsm_grazing_weight).
const glm::vec3 kHighSun = glm::normalize(glm::vec3(-1.0f, 1.0f, 0.0f));

TEST(Injection, MergingAnRsmBlockCellByCellInjectsWhatItsTexelsDo) {
    // lpv.rsm.vpls's merge (merge_rsm_block): texels bound for the same cell become one VPL of
    // their summed flux and luminance-weighted mean normal. The injection of the merged VPLs
    // must be the texels' own in every cell: the DC terms (flux) and the mask exactly, the
    // band-1 terms exactly where the texels share a colour, and nearly where they do not.
    std::mt19937 rng(7);
    const ShGrid grid(8, 0.25f, glm::vec3(-1.0f));
    for (const bool grey : {true, false}) {
        std::vector<lpv::RsmTexel> block;
        // A 4 x 4 block on a floor and the foot of a wall, across a few cells: 16 texels.
        for (int j = 0; j < 4; ++j) {
            for (int i = 0; i < 4; ++i) {
                const bool wall = i == 3;
                const glm::vec3 p(-0.3f + 0.06f * float(i), wall ? 0.03f * float(j) : 0.0f,
                                  0.1f + 0.06f * float(j));
                const glm::vec3 n = wall ? glm::vec3(-1, 0, 0) : glm::vec3(0, 1, 0);
                const float a = uniform(rng, 0.2f, 1.0f);
                const glm::vec3 flux =
                    grey ? glm::vec3(a) : glm::vec3(a, 0.3f * a, uniform(rng, 0.0f, 1.0f));
                block.push_back({{p, n, flux}});
            }
        }
        block.push_back({{glm::vec3(0.0f), glm::vec3(0, 1, 0), glm::vec3(0.0f)}});  // unlit
        const auto merged =
            lpv::merge_rsm_block(block, grid.origin, grid.cell_size, grid.n, 16, kHighSun);
        EXPECT_LT(merged.size(), 8u) << "16 texels over a few cells";
        EXPECT_GT(merged.size(), 1u);
        const ShGrid a = injected(grid, block), b = injected(grid, merged);
        double dc = 0, band1 = 0, mask = 0, largest = 0;
        for (size_t c = 0; c < a.cell_count(); ++c) {
            for (int ch = 0; ch < 3; ++ch) {
                const glm::vec4 x = (*a.channels()[size_t(ch)])[c],
                                y = (*b.channels()[size_t(ch)])[c];
                dc = std::max(dc, double(std::abs(x.x - y.x)));
                band1 = std::max(band1,
                                 double(glm::length(glm::vec3(x.y - y.y, x.z - y.z, x.w - y.w))));
                largest = std::max(largest, double(std::abs(x.x)));
            }
            mask = std::max(mask, double(glm::length(a.m[c] - b.m[c])));
        }
        ASSERT_GT(largest, 0.0);
        EXPECT_LT(dc, 1e-5 * largest) << grey;
        EXPECT_LT(mask, 1e-5 * largest) << grey;
        if (grey) {
            EXPECT_LT(band1, 1e-5 * largest);
        } else {
            EXPECT_LT(band1, 0.2 * largest);
        }
        for (const lpv::RsmTexel& t : merged) EXPECT_LE(glm::length(t.vpl.normal), 1.0f + 1e-5f);
        // What translucent sheets pass goes with the front's cell (its far side into the cell
        // half a cell behind the merged VPL): the flux is kept, not where each texel's would go.
        for (lpv::RsmTexel& t : block) t.transmitted = 0.25f * t.vpl.flux;
        glm::vec3 passed(0.0f);
        for (const auto& t :
             lpv::merge_rsm_block(block, grid.origin, grid.cell_size, grid.n, 16, kHighSun)) {
            passed += t.transmitted;
        }
        glm::vec3 expected(0.0f);
        for (const auto& t : block) expected += t.transmitted;
        EXPECT_NEAR(passed.x, expected.x, 1e-5f * expected.x);
        EXPECT_NEAR(passed.z, expected.z, 1e-5f * expected.z);
    }
}

TEST(Injection, AMergedBlockOfMoreCellsThanSlotsPutsTheRestIntoTheLast) {
    // 6 texels in 6 cells along X, given out of order, 2 slots: the cells in increasing order
    // (x here), the first keeps its own, the last takes the other five; every watt is still there.
    const ShGrid grid(8, 0.25f, glm::vec3(0.0f));
    std::vector<lpv::RsmTexel> block;
    for (const int i : {3, 0, 5, 1, 4, 2}) {
        block.push_back({{glm::vec3(0.125f + 0.25f * float(i), 0.0f, 0.125f), glm::vec3(0, 1, 0),
                          glm::vec3(1.0f + float(i))}});
    }
    // A texel of nothing (a black surface) in a cell of its own, before all: it takes no slot.
    block.push_back({{glm::vec3(0.125f, 0.0f, -0.125f), glm::vec3(0, 1, 0), glm::vec3(0.0f)}});
    const auto merged =
        lpv::merge_rsm_block(block, grid.origin, grid.cell_size, grid.n, 2, kHighSun);
    ASSERT_EQ(merged.size(), 2u);
    EXPECT_FLOAT_EQ(merged[0].vpl.flux.x, 1.0f);
    EXPECT_FLOAT_EQ(merged[1].vpl.flux.x, 2.0f + 3.0f + 4.0f + 5.0f + 6.0f);
    // The last one lies in its first cell (x 1), where the injection puts it.
    const glm::vec3 q = sh::vpl_target(merged[1].vpl.position, merged[1].vpl.normal, 0.25f);
    EXPECT_EQ(int(std::floor(q.x / 0.25f)), 1);
    EXPECT_THROW(
        (void)lpv::merge_rsm_block(block, grid.origin, grid.cell_size, grid.n, 0, kHighSun),
        eng::Error);
}

TEST(Injection, AFaceTheSunGrazesGivesItsTexelsLightToTheRestOfItsBlock) {
    // 15 floor texels and one of a wall the sun grazes (its cosine 0.02: weight 0.2), in a cell
    // of its own. The wall keeps 0.2 of its texel's share, the floor takes the rest: the block's
    // flux stays, per channel.
    const ShGrid grid(8, 0.25f, glm::vec3(0.0f));
    const glm::vec3 to_sun = glm::normalize(glm::vec3(0.02f, 1.0f, 0.0f));
    const glm::vec3 wall_n(1, 0, 0);
    ASSERT_NEAR(sh::rsm_grazing_weight(wall_n, to_sun), 0.2f, 1e-3f);
    std::vector<lpv::RsmTexel> block;
    for (int i = 0; i < 15; ++i) {
        block.push_back({{glm::vec3(0.3f + 0.01f * float(i), 0.0f, 0.3f), glm::vec3(0, 1, 0),
                          glm::vec3(1.0f, 0.5f, 0.25f)}});
    }
    block.push_back({{glm::vec3(1.1f, 0.6f, 0.3f), wall_n, glm::vec3(1.0f, 0.5f, 0.25f)}});
    const auto merged =
        lpv::merge_rsm_block(block, grid.origin, grid.cell_size, grid.n, 16, to_sun);
    ASSERT_EQ(merged.size(), 2u);
    const float g = sh::rsm_grazing_weight(wall_n, to_sun);
    const float rescale = 16.0f / (15.0f + g);
    glm::vec3 sum(0.0f);
    for (const auto& t : merged) {
        const bool wall = t.vpl.normal.x > 0.5f;
        EXPECT_NEAR(t.vpl.flux.x, wall ? g * rescale : 15.0f * rescale, 1e-5f);
        sum += t.vpl.flux;
    }
    EXPECT_NEAR(sum.x, 16.0f, 1e-4f);
    EXPECT_NEAR(sum.y, 8.0f, 1e-4f);
    EXPECT_NEAR(sum.z, 4.0f, 1e-4f);
    // A block of grazing texels alone keeps their light; one edge-on (cosine 0) stays finite.
    std::vector<lpv::RsmTexel> grazing(block.end() - 1, block.end());
    grazing.push_back({{glm::vec3(1.1f, 0.65f, 0.3f), glm::vec3(0, 0, 1), glm::vec3(2.0f)}});
    const auto kept =
        lpv::merge_rsm_block(grazing, grid.origin, grid.cell_size, grid.n, 16, to_sun);
    ASSERT_EQ(kept.size(), 1u);
    EXPECT_NEAR(kept[0].vpl.flux.x, 3.0f, 1e-5f);
    EXPECT_NEAR(kept[0].vpl.flux.z, 2.25f, 1e-5f);
    EXPECT_TRUE(std::isfinite(kept[0].vpl.normal.x));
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
