// The emitter mask (lpv_math.h): its closed-form resolve kernel, what propagation carries, and
// that a sunlit floor does not light itself; and the resolve's choice of cells.
#include <lpv/cpu_reference.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "lpv_test_util.hpp"

namespace {

namespace sh = lpv::shared;
using lpv::GvGrid;
using lpv::ShGrid;
using lpv::Vpl;

// Derivation of masked_irradiance's kernel. With u = -n and the mask's hemisphere H(<m0, w>),
// put u on the z axis and m0 = (sin b, 0, cos b). At polar angle t the mask keeps the azimuths
// |phi| < phi0(t), cos phi0 = -cot b cot t (clamped), so
//     A(b) = int_0^{pi/2} cos t sin t 2 phi0(t) dt = pi/2 (1 + cos b),
//     B(b) = int K w = 2/3 ((pi - b) u + sin b m0),
// which this test checks against brute-force integration of K itself for random vectors.
TEST(EmitterMask, ClosedFormKernelIsTheProjectionOfTheMaskedCosine) {
    std::mt19937 rng(3);
    for (int trial = 0; trial < 40; ++trial) {
        const glm::vec3 n = lpv::test::random_unit(rng);
        const glm::vec3 m0 = lpv::test::random_unit(rng);
        // A 2-band intensity with a large enough constant term that the integral is positive.
        const glm::vec3 dir = lpv::test::random_unit(rng);
        const glm::vec4 c = sh::vpl_coeffs(dir, 2.0f) + glm::vec4(0.8f, 0.0f, 0.0f, 0.0f);
        const glm::vec4 m(m0 * 3.0f, 3.0f);  // kappa = 1
        const double numeric = lpv::test::integrate_sphere([&](glm::dvec3 w) {
            const double intensity = glm::dot(glm::dvec4(c), glm::dvec4(sh::sh_dir(glm::vec3(w))));
            const double cosine = std::max(0.0, -glm::dot(glm::dvec3(n), w));
            return glm::dot(glm::dvec3(m0), w) > 0.0 ? intensity * cosine : 0.0;
        });
        EXPECT_NEAR(sh::masked_irradiance(c, n, m), std::max(0.0, numeric),
                    2e-3 * std::abs(numeric) + 1e-4)
            << "trial " << trial;
    }
}

TEST(EmitterMask, KernelIsThePlainCosineWithoutAMaskAndZeroForTheEmittersOwnSide) {
    const glm::vec4 c = sh::vpl_coeffs(glm::normalize(glm::vec3(0.2f, -1.0f, 0.3f)), 1.0f) +
                        glm::vec4(0.3f, 0.0f, 0.0f, 0.0f);
    const glm::vec3 n = glm::normalize(glm::vec3(0.1f, 1.0f, 0.0f));
    // No mask, or emitters whose normals cancel (kappa = 0): the plain resolve.
    EXPECT_FLOAT_EQ(sh::masked_irradiance(c, n, glm::vec4(0.0f)), sh::irradiance(c, n));
    EXPECT_NEAR(sh::masked_irradiance(c, n, glm::vec4(0.0f, 0.0f, 0.0f, 5.0f)),
                sh::irradiance(c, n), 1e-6f);
    // Emitters facing the receiver's way: their light travels into n's hemisphere and cannot
    // arrive against n.
    EXPECT_NEAR(sh::masked_irradiance(c, n, glm::vec4(n * 2.0f, 2.0f)), 0.0f, 1e-6f);
    // Emitters facing the receiver: nothing to leave out.
    EXPECT_NEAR(sh::masked_irradiance(c, n, glm::vec4(-n * 2.0f, 2.0f)), sh::irradiance(c, n),
                1e-5f);
}

TEST(EmitterMask, PropagationCarriesTheMeanEmitterNormalWithTheFlux) {
    const glm::vec3 normal = glm::normalize(glm::vec3(0.3f, 1.0f, -0.2f));
    const glm::vec3 flux(1.0f, 0.5f, 0.25f);
    ShGrid injected(8, 1.0f, glm::vec3(0.0f));
    const Vpl vpl{glm::vec3(4.5f) - 0.5f * normal, normal, flux};
    lpv::inject_vpls(injected, std::span<const Vpl>(&vpl, 1));
    const glm::vec4 m = injected.m[injected.index(glm::ivec3(4))];
    EXPECT_NEAR(m.w, sh::luminance_of(flux), 1e-6f);
    EXPECT_NEAR(glm::length(glm::vec3(m) / m.w - normal), 0.0f, 1e-6f);
    ShGrid step;
    lpv::propagate_step(injected, GvGrid(8, 1.0f, glm::vec3(0.0f)), step);
    int lit = 0;
    for (std::size_t i = 0; i < step.cell_count(); ++i) {
        const glm::vec4 mi = step.m[i];
        const float received = sh::luminance_of(glm::vec3(
            sh::cell_flux(step.r[i]), sh::cell_flux(step.g[i]), sh::cell_flux(step.b[i])));
        EXPECT_NEAR(mi.w, received, 1e-5f * (1.0f + received)) << i;
        if (mi.w > 0.0f) {
            ++lit;
            EXPECT_NEAR(glm::length(glm::vec3(mi) / mi.w - normal), 0.0f, 1e-5f) << i;
        }
    }
    EXPECT_EQ(lit, 5);  // the neighbours not behind the lobe
}

// A sunlit floor: VPLs of normal +Y over the whole of layer y = 2 of a 24^3 grid, with the floor
// in the GV below them, propagated 12 steps.
struct Floor {
    ShGrid accumulated;
    lpv::GvGrid gv;
    float y = 2.0f;
};

Floor sunlit_floor() {
    const int n = 24;
    Floor f;
    ShGrid injected(n, 1.0f, glm::vec3(0.0f));
    GvGrid gv(n, 1.0f, glm::vec3(0.0f));
    std::vector<Vpl> vpls;
    std::vector<lpv::Surfel> surfels;
    for (int z = 0; z < 4 * n; ++z) {
        for (int x = 0; x < 4 * n; ++x) {
            const glm::vec3 p((x + 0.5f) / 4.0f, f.y, (z + 0.5f) / 4.0f);
            vpls.push_back({p, glm::vec3(0, 1, 0), glm::vec3(1.0f / 16.0f)});
            surfels.push_back({p, glm::vec3(0, 1, 0), 1.0f / 16.0f});
        }
    }
    lpv::inject_vpls(injected, vpls);
    lpv::inject_geometry(gv, surfels);
    f.accumulated = lpv::propagate(injected, gv, 12, true);
    f.gv = gv;
    return f;
}

TEST(EmitterMask, ASunlitFloorDoesNotLightItselfButLightsACeilingAboveIt) {
    const Floor f = sunlit_floor();
    double floor_plain = 0, floor_masked = 0, ceiling_plain = 0, ceiling_masked = 0;
    for (int z = 6; z < 18; ++z) {
        for (int x = 6; x < 18; ++x) {
            const glm::vec3 on_floor(x + 0.5f, f.y, z + 0.5f);
            floor_plain += lpv::resolve(f.accumulated, f.gv, on_floor, glm::vec3(0, 1, 0), false).r;
            floor_masked += lpv::resolve(f.accumulated, f.gv, on_floor, glm::vec3(0, 1, 0), true).r;
            const glm::vec3 ceiling(x + 0.5f, f.y + 6.0f, z + 0.5f);
            ceiling_plain +=
                lpv::resolve(f.accumulated, f.gv, ceiling, glm::vec3(0, -1, 0), false).r;
            ceiling_masked +=
                lpv::resolve(f.accumulated, f.gv, ceiling, glm::vec3(0, -1, 0), true).r;
        }
    }
    std::printf("floor: %.4f without the mask, %.4f with it; ceiling: %.4f, %.4f\n", floor_plain,
                floor_masked, ceiling_plain, ceiling_masked);
    // Without the mask the floor's lateral light reaches the floor itself.
    EXPECT_GT(floor_plain, 0.2 * ceiling_plain);
    EXPECT_LT(floor_masked, 1e-3 * floor_plain);
    EXPECT_GT(ceiling_plain, 0.0);
    EXPECT_NEAR(ceiling_masked, ceiling_plain, 1e-3 * ceiling_plain);
}

TEST(Resolve, CellsBehindTheSurfaceGiveNoLight) {
    // Light only in the cells of x < 4 (a lit room behind a wall at x = 4.3, inside cell 4).
    ShGrid grid(8, 1.0f, glm::vec3(0.0f));
    for (int z = 0; z < 8; ++z)
        for (int y = 0; y < 8; ++y)
            for (int x = 0; x < 8; ++x) {
                const std::size_t i = grid.index(glm::ivec3(x, y, z));
                grid.r[i] = x < 5 ? sh::vpl_coeffs(glm::vec3(1, 0, 0), 1.0f) : glm::vec4(0.0f);
            }
    // The wall's far face (normal +X) at x = 4.4 reads cells 4 and 5 (cell 4's centre, 4.5, is
    // just in front of it); cell 4's light travels along +X, away from it: nothing arrives.
    EXPECT_EQ(lpv::resolve(grid, {}, glm::vec3(4.4f, 4.0f, 4.0f), glm::vec3(1, 0, 0), false).r,
              0.0f);
    // The near face (normal -X) at x = 4.2 faces the light: it reads cells 3 and 4, never 5.
    const float near =
        lpv::resolve(grid, {}, glm::vec3(4.2f, 4.0f, 4.0f), glm::vec3(-1, 0, 0), false).r;
    EXPECT_NEAR(near, sh::irradiance(sh::vpl_coeffs(glm::vec3(1, 0, 0), 1.0f), glm::vec3(-1, 0, 0)),
                1e-5f);
    // A face of the same wall seen from the unlit side (normal +X at x = 5.6) reads cells 5 and
    // 6 only: dark although cell 4 is 1.1 cells away.
    EXPECT_EQ(lpv::resolve(grid, {}, glm::vec3(5.6f, 4.0f, 4.0f), glm::vec3(1, 0, 0), false).r,
              0.0f);
}

TEST(Resolve, AUniformFieldResolvesToItsIrradianceWhateverTheCellSize) {
    ShGrid grid(6, 0.5f, glm::vec3(-1.0f));
    const glm::vec4 c = sh::vpl_coeffs(glm::normalize(glm::vec3(0.3f, -1.0f, 0.2f)), 2.0f);
    std::fill(grid.r.begin(), grid.r.end(), c);
    const glm::vec3 n(0, 1, 0);
    // The volume holds intensity per unit cross-section: its irradiance is the resolve's.
    const float expected = sh::irradiance(c, n);
    for (const glm::vec3 p : {glm::vec3(0.1f, 0.3f, 0.7f), glm::vec3(-0.8f, 1.7f, 0.2f)})
        EXPECT_NEAR(lpv::resolve(grid, {}, p, n, false).r, expected, 1e-5f * expected);
}

}  // namespace

namespace {

// Light only in the cells above a ceiling slab whose blockers lie at y = 4.8 (cells of 1 m: the
// GV's face at y = 5, 0.2 cells below it), and a wall facing +X below the ceiling.
struct Ceiling {
    ShGrid grid{8, 1.0f, glm::vec3(0.0f)};
    GvGrid gv{8, 1.0f, glm::vec3(0.0f)};
};

Ceiling lit_above_a_ceiling() {
    Ceiling c;
    for (int z = 0; z < 8; ++z)
        for (int y = 0; y < 8; ++y)
            for (int x = 0; x < 8; ++x) {
                const glm::ivec3 k(x, y, z);
                if (y >= 5) c.grid.r[c.grid.index(k)] = sh::vpl_coeffs(glm::vec3(-1, 0, 0), 1.0f);
            }
    std::vector<lpv::Surfel> slab;
    for (int i = 0; i < 32; ++i)
        for (int k = 0; k < 32; ++k)
            slab.push_back(
                {glm::vec3((i + 0.5f) / 4, 4.8f, (k + 0.5f) / 4), glm::vec3(0, -1, 0), 1.0f / 16});
    lpv::inject_geometry(c.gv, slab);
    return c;
}

}  // namespace

TEST(Resolve, TheVoxelizedBlockersPositionIsKeptPerFace) {
    const Ceiling c = lit_above_a_ceiling();
    const glm::vec4 face = c.gv.at(glm::ivec3(3, 5, 3)), at = c.gv.offset_at(glm::ivec3(3, 5, 3));
    EXPECT_FLOAT_EQ(face.y, 1.0f);
    EXPECT_NEAR(at.y, -0.2f, 1e-5f);                         // 4.8 is 0.2 cells below the face at 5
    EXPECT_EQ(c.gv.offset_at(glm::ivec3(3, 4, 3)).y, 0.0f);  // nothing covers that face
}

TEST(Resolve, CellsBeyondABlockerGiveNoLightButCellsBeforeItDo) {
    const Ceiling c = lit_above_a_ceiling();
    const glm::vec3 n(1, 0, 0);
    // A wall pixel at y = 4.75, just under the ceiling: its sample's block is cells 4 and 5
    // along Y, a quarter of the way up. Without the GV a quarter of cell 5's light (above the
    // ceiling) reaches it; with it, nothing: the blocker at 4.8 lies between it and cell 5.
    const glm::vec3 under(2.2f, 4.75f, 4.0f);
    const float open = lpv::resolve(c.grid, {}, under, n, false).r;
    EXPECT_GT(open, 0.2f * sh::irradiance(sh::vpl_coeffs(glm::vec3(-1, 0, 0), 1.0f), n));
    EXPECT_EQ(lpv::resolve(c.grid, c.gv, under, n, false).r, 0.0f);
    // A pixel at y = 4.9, above the blocker though in the same cell row: cell 5 is its own side,
    // and cell 4 (below the ceiling, dark) is what the blocker hides from it.
    const glm::vec3 above(2.2f, 4.9f, 4.0f);
    EXPECT_NEAR(lpv::resolve(c.grid, c.gv, above, n, false).r,
                sh::irradiance(sh::vpl_coeffs(glm::vec3(-1, 0, 0), 1.0f), n), 1e-5f);
    // A face half covered lets half of its share through.
    Ceiling half = c;
    for (glm::vec4& v : half.gv.coverage) v.y *= 0.5f;
    const float partial = lpv::resolve(half.grid, half.gv, under, n, false).r;
    EXPECT_GT(partial, 0.0f);
    EXPECT_LT(partial, open);
}

namespace {

// The bounce's cell-face kernel (lpv_math.h, cell_face_kernel, which bounce.comp and the bounce
// test's expectation both use) against brute-force integration of a cell's 2-band intensity over
// the solid angle of its own face in each axis direction: the directions w whose largest
// component is along d. Its two constants come from the closed forms (4 pi / 6, and the
// point-to-square form factor); this checks the kernel, the constants and the signs of the SH
// order at once.
TEST(Bounce, TheCellFaceKernelIsTheIntensityIntegratedOverTheFacesSolidAngle) {
    std::mt19937 rng(5);
    const glm::vec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (int trial = 0; trial < 4; ++trial) {
        const glm::vec4 c =
            sh::vpl_coeffs(lpv::test::random_unit(rng), 1.5f) + glm::vec4(0.3f, 0.0f, 0.0f, 0.0f);
        double sum = 0.0;
        for (const glm::vec3& d : axes) {
            const glm::dvec3 dd(d);
            const double numeric = lpv::test::integrate_sphere(
                [&](glm::dvec3 w) {
                    const double along = glm::dot(dd, w);
                    const bool on_face = along > 0.0 && along >= std::abs(w.x) - 1e-12 &&
                                         along >= std::abs(w.y) - 1e-12 &&
                                         along >= std::abs(w.z) - 1e-12;
                    return on_face ? glm::dot(glm::dvec4(c), glm::dvec4(sh::sh_dir(glm::vec3(w))))
                                   : 0.0;
                },
                1200, 2400);
            const double kernel = glm::dot(glm::dvec4(sh::cell_face_kernel(d)), glm::dvec4(c));
            EXPECT_NEAR(kernel, numeric, 2e-3 * std::abs(double(c.x))) << trial;
            sum += kernel;
        }
        // The six faces together: the cell's whole flux, 4 pi C0 c0 (the linear band cancels).
        EXPECT_NEAR(sum, 4.0 * std::numbers::pi * sh::LPV_SH_C0 * c.x, 1e-5 * std::abs(c.x));
    }
}

}  // namespace
