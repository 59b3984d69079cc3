// Propagation: flux through one step in an open volume, the iteration scheme, gather = scatter.
//
// ---- The flux bound of one open-volume step (derivation) -----------------------------------
// A VPL of flux F and unit normal n has coefficients c = F / pi * sh_cos(n), so its 2-band
// intensity is
//     I(w) = <c, sh_dir(w)> = F / pi * (Y00 * sqrt(pi)/2 + |Y1| * sqrt(pi/3) * cos t)
//          = F / pi * (1/4 + 1/2 cos t),          cos t = <n, w>,
// whose integral over the sphere is F (2 pi * F / pi * [mu/4 + mu^2/4] from -1 to 1 = F).
// One step reprojects the light leaving through face f into a VPL of flux
//     F_f = W_f * max(0, I(w_f)) * visibility,  coefficients F_f / pi * sh_cos(n_f),
// and such a VPL carries total flux 2 sqrt(pi) * F_f / pi * sqrt(pi)/2 = F_f. With no GV and no
// boundary in reach, the step's total is therefore
//     S(n) = sum over the 30 faces of W_f * max(0, I(w_f)),
// a 30-point quadrature of the integral of max(0, I).
//  - Exact clamped integral: I < 0 where cos t < -1/2 (a 60 degree cap around -n), so
//        integral max(0, I) = 2 F [mu/4 + mu^2/4] from -1/2 to 1 = 2 F (1/2 + 1/16) = 9/8 F.
//    The 1/8 F is the 2-band lobe's negative part that the clamp refuses to propagate backwards.
//  - Without the clamp the quadrature is exact for ANY 2-band function a + <b, w>:
//        sum_f W_f (a + <b, w_f>) = a * sum_f W_f + <b, sum_f W_f w_f> = 4 pi a + 0,
//    because the solid angles tile the sphere (sum 4 pi) and the direction set is centrally
//    symmetric (with w_f, -w_f is in the set with the same weight, so sum W_f w_f = 0). So the
//    unclamped step conserves exactly F (checked below; it fails with the published side solid
//    angle 0.4234413544, which sums to 4 pi + 2.4e-4).
//  - Hence S(n) = F + sum_f W_f max(0, -I(w_f)) >= F, and since -I <= F / (4 pi) and only the
//    faces within 60 degrees of -n count, S(n) <= F (1 + max_n sum_{cap} W_f / (4 pi)). The most
//    face solid angle a 60-degree cap holds (measured) is 2 front + 8 side faces around an edge
//    direction, 2 W_front + 8 W_side = 4 pi / 3 exactly (as 24 W_side = 4 pi - 6 W_front),
//    giving the rigorous but loose S <= 4/3 F.
//  - The actual quadrature error depends on how the 30 face directions fall inside that cap.
//    Measured over 200000 random normals and refined by local search (the test
//    QuadratureOfClampedLobeStaysWithinMeasuredBound recomputes it over 100000 normals):
//        min S / F = 1.11362  at n ~ (-0.691, 0.691, -0.214) (between axes: the cap catches
//                             directions near its rim, where -I is small),
//        max S / F = 1.14091  at n ~ (-0.161, 0.974, -0.161) (near an axis, tilted towards a
//                             diagonal: the front face at -n and several sides sit deep in the
//                             cap),
//        on an axis 1.13821, on a diagonal 1.12583, vs the exact 9/8 = 1.125 (-1.0% .. +1.4%).
//    So one open-volume step multiplies a VPL's flux by a factor in [1.1136, 1.1410].
//  - For any volume made of non-negative cosine lobes (all that injection and propagation
//    produce), max(0, sum_k I_k) <= sum_k max(0, I_k), so every later step also multiplies the
//    total by a factor in [1, 1.1410]: the uncompensated 2-band clamp makes LPV light grow by up
//    to 14% per step in the open.
//  - That growth is taken back: every face flux of a source is multiplied by
//    lpv_math.h's clamp_compensation, the inverse of the continuous clamped integral's gain for
//    the source's own lobe ratio g (pi m (2 + g + 1/g) / (4 pi m) for g > 1; 9/8 for a VPL). What
//    remains is the quadrature's error: one step from a VPL keeps [1.11362, 1.14091] * 8/9 =
//    [0.9899, 1.0142] of its flux, and later steps change it by a few percent at most.
#include <lpv/cpu_reference.hpp>
#include <lpv/settings.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <vector>

#include "lpv_test_util.hpp"

namespace {

namespace sh = lpv::shared;
using lpv::GvGrid;
using lpv::ShGrid;
using lpv::Vpl;
using lpv::test::uniform;

constexpr double measured_min_ratio = 1.11362;
constexpr double measured_max_ratio = 1.14091;

// S(n) / F through the shared functions, with or without the clamp.
// The paper's standard step evaluates the intensity at the face centres' directions, the
// pencil step over the faces (at their pencils).
double quadrature_ratio(glm::vec3 n, bool clamp,
                        lpv::PropagationMode mode = lpv::PropagationMode::standard) {
    const glm::vec4 c = sh::vpl_coeffs(n, 1.0f);
    double sum = 0.0;
    for (int i = 0; i < sh::LPV_NEIGHBOUR_COUNT; ++i) {
        for (int f = 0; f < sh::LPV_FACE_COUNT; ++f) {
            const double intensity = glm::dot(c, sh::sh_dir(sh::face_sample_dir(i, f, int(mode))));
            sum += sh::face_solid_angle(f) * (clamp ? std::max(0.0, intensity) : intensity);
        }
    }
    return sum;
}

ShGrid single_vpl(int n, glm::ivec3 cell, glm::vec3 normal, glm::vec3 flux) {
    ShGrid grid(n, 1.0f, glm::vec3(0.0f));
    // Placed half a cell against the normal from the centre: the injection shift brings it back.
    const Vpl vpl{grid.cell_centre(cell) - 0.5f * normal * grid.cell_size, normal, flux};
    lpv::inject_vpls(grid, std::span<const Vpl>(&vpl, 1));
    return grid;
}

TEST(Propagation, UnclampedFaceQuadratureConservesFluxExactly) {
    std::mt19937 rng(21);
    for (auto mode : {lpv::PropagationMode::standard, lpv::PropagationMode::pencil})
        for (int trial = 0; trial < 100; ++trial)
            EXPECT_NEAR(quadrature_ratio(lpv::test::random_unit(rng), false, mode), 1.0, 1e-6);
}

TEST(Propagation, QuadratureOfClampedLobeStaysWithinMeasuredBound) {
    std::mt19937 rng(1);
    double lo = 10.0, hi = 0.0;
    for (int trial = 0; trial < 100000; ++trial) {
        const double r = quadrature_ratio(lpv::test::random_unit(rng), true);
        lo = std::min(lo, r);
        hi = std::max(hi, r);
    }
    RecordProperty("min_ratio", std::to_string(lo));
    RecordProperty("max_ratio", std::to_string(hi));
    // Rigorous bracket from the derivation, then the measured extremes (random sampling only
    // approaches them from inside).
    EXPECT_GE(lo, 1.0);
    EXPECT_LE(hi, 4.0 / 3.0);
    EXPECT_GE(lo, measured_min_ratio - 1e-5);
    EXPECT_LE(hi, measured_max_ratio + 1e-5);
    EXPECT_LT(lo, 9.0 / 8.0);
    EXPECT_GT(hi, 9.0 / 8.0);
    EXPECT_LT(lo, measured_min_ratio + 2e-3);
    EXPECT_GT(hi, measured_max_ratio - 2e-3);
    EXPECT_NEAR(quadrature_ratio(glm::vec3(1, 0, 0), true), 1.13821, 1e-5);
    EXPECT_NEAR(quadrature_ratio(glm::normalize(glm::vec3(1, 1, 1)), true), 1.12583, 1e-5);
}

TEST(Propagation, ClampCompensationIsTheInverseGainOfTheClampedIntegral) {
    // I(w) = m (1 + g cos t) clamped at zero: the integral over the sphere, divided by the
    // unclamped flux 4 pi m, is what clamp_compensation undoes.
    for (double g : {0.0, 0.5, 1.0, 1.2, 1.5, 2.0, 2.5, 2.99}) {
        const double m = 0.37;
        const glm::dvec3 d = glm::normalize(glm::dvec3(0.3, -0.8, 0.5));
        const double clamped = lpv::test::integrate_sphere(
            [&](glm::dvec3 w) { return std::max(0.0, m * (1.0 + g * glm::dot(d, w))); });
        // Coefficients with mean intensity m and |band 1| g m / C1 along d, in the basis order.
        const glm::dvec3 v = d * (g * m / sh::LPV_SH_C1);
        const glm::vec4 c(float(m / sh::LPV_SH_C0), float(-v.y), float(v.z), float(-v.x));
        EXPECT_NEAR(sh::clamp_compensation(c, sh::LPV_PROPAGATION_STANDARD),
                    4.0 * std::numbers::pi * m / clamped, 2e-5)
            << "g = " << g;
    }
    // A VPL's cosine lobe (g = 2): the clamp adds 1/8 of its flux.
    EXPECT_NEAR(sh::clamp_compensation(sh::vpl_coeffs(glm::vec3(0, 0, 1), 3.0f), 0), 8.0 / 9.0,
                1e-6);
    EXPECT_EQ(sh::clamp_compensation(glm::vec4(0.0f), 0), 1.0f);
    EXPECT_EQ(sh::clamp_compensation(glm::vec4(-1.0f, 0.5f, 0.0f, 0.0f), 1), 1.0f);
}

TEST(Propagation, OneCompensatedStepKeepsAVplsFluxToTheQuadratureError) {
    // A VPL's lobe has g = 2, compensated by 8/9: one open step carries the clamped 30-face
    // quadrature of the lobe times 8/9. For the standard step that is [0.9899, 1.0142] of the
    // flux (the derivation's measured bounds times 8/9); the pencil step's face averages clamp
    // a little less, compensated with the pencil's length (measured below over random normals:
    // 0.989 .. 1.012). The direction-preserving step sends a third of a VPL's flux as a bundle
    // (exactly: its shares sum to 1) and the rest with the pencil step.
    std::mt19937 rng(4);
    const GvGrid open(32, 1.0f, glm::vec3(0.0f));
    for (auto mode : {lpv::PropagationMode::standard, lpv::PropagationMode::pencil}) {
        for (int trial = 0; trial < 12; ++trial) {
            const glm::vec3 n = lpv::test::random_unit(rng);
            const glm::vec3 flux(1.0f, 2.5f, 0.25f);
            const ShGrid injected = single_vpl(32, glm::ivec3(16), n, flux);
            ShGrid step;
            lpv::propagate_step(injected, open, step, mode);
            const glm::vec3 ratio = lpv::total_flux(step) / flux;
            const double compensation =
                sh::clamp_compensation(injected.r[injected.index(glm::ivec3(16))], int(mode));
            for (int ch = 0; ch < 3; ++ch) {
                EXPECT_NEAR(ratio[ch], quadrature_ratio(n, true, mode) * compensation, 2e-5);
                if (mode == lpv::PropagationMode::standard) {
                    EXPECT_GE(ratio[ch], measured_min_ratio * 8.0 / 9.0 - 1e-5);
                    EXPECT_LE(ratio[ch], measured_max_ratio * 8.0 / 9.0 + 1e-5);
                }
            }
        }
    }
    double lo = 10.0, hi = 0.0;
    for (int trial = 0; trial < 20000; ++trial) {
        const glm::vec3 n = lpv::test::random_unit(rng);
        const double r =
            quadrature_ratio(n, true, lpv::PropagationMode::pencil) *
            sh::clamp_compensation(sh::vpl_coeffs(n, 1.0f), sh::LPV_PROPAGATION_PENCIL);
        ASSERT_TRUE(std::isfinite(r)) << trial;  // std::min and std::max would drop a NaN
        lo = std::min(lo, r);
        hi = std::max(hi, r);
    }
    std::printf("pencil step of a VPL: %.4f .. %.4f of its flux\n", lo, hi);
    EXPECT_GE(lo, 0.985);
    EXPECT_LE(hi, 1.015);
    lo = 10.0, hi = 0.0;
    const GvGrid open_small(8, 1.0f, glm::vec3(0.0f));
    for (int trial = 0; trial < 200; ++trial) {
        const ShGrid injected =
            single_vpl(8, glm::ivec3(4), lpv::test::random_unit(rng), glm::vec3(1.0f));
        ShGrid step;
        lpv::propagate_step(injected, open_small, step, lpv::PropagationMode::direction_preserving);
        const double r = lpv::total_flux(step).r;
        ASSERT_TRUE(std::isfinite(r)) << trial;
        lo = std::min(lo, r);
        hi = std::max(hi, r);
    }
    std::printf("direction-preserving step of a VPL: %.4f .. %.4f of its flux\n", lo, hi);
    EXPECT_GE(lo, 0.985);
    EXPECT_LE(hi, 1.015);
}

TEST(Propagation, LaterOpenStepsChangeTheFluxByLessThanTheFixedPointBound) {
    // After the first step a cell holds a sum of lobes with any g; compensation is exact for the
    // continuous clamped integral, so what is left is the 30-face quadrature's error. The
    // fixed-point path sizes its headroom with lpv::kStepGrowth per step: it must bound it.
    std::mt19937 rng(8);
    const GvGrid open(40, 1.0f, glm::vec3(0.0f));
    double lo = 10.0, hi = 0.0;
    for (auto mode : {lpv::PropagationMode::standard, lpv::PropagationMode::pencil,
                      lpv::PropagationMode::direction_preserving}) {
        for (int trial = 0; trial < 4; ++trial) {
            ShGrid current =
                single_vpl(40, glm::ivec3(20), lpv::test::random_unit(rng), glm::vec3(1.0f));
            float previous = lpv::total_flux(current).r;
            // 16 steps from the centre stay 4 cells inside the boundary: nothing leaves the grid.
            for (int it = 0; it < 16; ++it) {
                ShGrid next;
                lpv::propagate_step(current, open, next, mode);
                const float now = lpv::total_flux(next).r;
                ASSERT_TRUE(std::isfinite(now) && now > 0.0f) << it;
                lo = std::min(lo, double(now / previous));
                hi = std::max(hi, double(now / previous));
                previous = now;
                current = std::move(next);
            }
        }
    }
    std::printf("compensated open steps change the flux by a factor in [%.4f, %.4f]\n", lo, hi);
    EXPECT_LE(hi, double(lpv::kStepGrowth));
    EXPECT_GE(lo, 1.0 / double(lpv::kStepGrowth));
}

// Flux-weighted mean distance (in cells) of a volume's light from `from`.
double mean_distance(const ShGrid& grid, glm::ivec3 from) {
    double flux = 0.0, weighted = 0.0;
    for (int k = 0; k < grid.n; ++k)
        for (int j = 0; j < grid.n; ++j)
            for (int i = 0; i < grid.n; ++i) {
                const double f = grid.r[grid.index(glm::ivec3(i, j, k))].x;
                flux += f;
                weighted += f * glm::length(glm::vec3(glm::ivec3(i, j, k) - from));
            }
    return weighted / flux;
}

TEST(Propagation, PencilLightTravelsOnWhereStandardLightDiffuses) {
    // A VPL in the open, 16 steps: a ballistic beam would be 16 cells away. The standard step
    // turns 4/5 of a beam's light sideways every step, so its light random-walks (mean distance
    // ~ sqrt(steps)); the pencil step keeps the direction it crossed a face in, and the
    // direction-preserving step keeps its collimated part's direction exactly.
    const GvGrid open(48, 1.0f, glm::vec3(0.0f));
    const glm::ivec3 at(24, 24, 24);
    std::map<lpv::PropagationMode, double> distance;
    for (auto mode : {lpv::PropagationMode::standard, lpv::PropagationMode::pencil,
                      lpv::PropagationMode::direction_preserving}) {
        ShGrid current = single_vpl(48, at, glm::normalize(glm::vec3(2, 1, 0)), glm::vec3(1.0f));
        for (int it = 0; it < 16; ++it) {
            ShGrid next;
            lpv::propagate_step(current, open, next, mode);
            current = std::move(next);
        }
        distance[mode] = mean_distance(current, at);
        EXPECT_NEAR(lpv::total_flux(current).r, 1.0, 0.05);
    }
    const double standard = distance[lpv::PropagationMode::standard];
    const double pencil = distance[lpv::PropagationMode::pencil];
    const double preserving = distance[lpv::PropagationMode::direction_preserving];
    std::printf(
        "mean distance after 16 steps: standard %.2f cells, pencil %.2f, direction-preserving "
        "%.2f\n",
        standard, pencil, preserving);
    EXPECT_LT(standard, 5.0);  // measured 4.3
    EXPECT_GT(pencil, 7.5);    // measured 8.1
    EXPECT_GT(preserving, pencil + 1.0);
}

TEST(Propagation, ABeamThroughADoorwayLandsWhereTheGeometrySays) {
    // A VPL aimed up through a doorway in a wall: behind the wall its light should go on along
    // the lines from the VPL through the doorway (the goal of the paper's first extension). The
    // geometric answer: the cosine-weighted mean height at which those lines cross the plane
    // x = kProbe (rays from the VPL's position through every point of the doorway). The
    // propagated answer: the flux-weighted mean height of the accumulated light in the slab of
    // cells at x = kProbe. The standard and pencil steps spread the light around the doorway's
    // height (10.9 and 12.3 cells against 19.4); the direction-preserving step keeps the
    // collimated light's direction and lands it within a fifth of a cell. 64 iterations: the
    // beam rises 36 degrees, so a step moves it 1 / (1 + tan 36) = 0.58 cells along x and it
    // needs 31 steps to reach the probe; 64 let the light behind it arrive too.
    constexpr int n = 40, kWall = 12, kProbe = 22, iterations = 64;
    const glm::ivec3 source(4, 6, 20);
    const int door_lo = 10, door_hi = 13;  // cells y in [10, 13] and z in [18, 21] are open
    GvGrid gv(n, 1.0f, glm::vec3(0.0f));
    std::vector<lpv::Surfel> wall;
    for (int k = 0; k < n; ++k) {
        for (int j = 0; j < n; ++j) {
            const bool open = j >= door_lo && j <= door_hi && k >= 18 && k <= 21;
            if (!open)
                wall.push_back(
                    {gv.cell_centre(glm::ivec3(kWall, j, k)), glm::vec3(-1, 0, 0), 1.0f});
        }
    }
    lpv::inject_geometry(gv, wall);
    const glm::vec3 from = gv.cell_centre(source);
    const glm::vec3 aim = glm::normalize(glm::vec3(kWall, 0.5f * (door_lo + door_hi + 1), 20.0f) -
                                         glm::vec3(from.x, from.y, from.z));
    // The geometry: sample the doorway (the wall's plane x = kWall) and follow each line on.
    double weight = 0.0, height = 0.0;
    for (int a = 0; a < 64; ++a) {
        for (int b = 0; b < 64; ++b) {
            const glm::vec3 door(float(kWall), door_lo + (door_hi + 1 - door_lo) * (a + 0.5f) / 64,
                                 18.0f + 4.0f * (b + 0.5f) / 64);
            const glm::vec3 d = glm::normalize(door - from);
            const double w = std::max(0.0f, glm::dot(d, aim));
            const float t = (float(kProbe) + 0.5f - from.x) / d.x;
            weight += w;
            height += w * (from.y + t * d.y);
        }
    }
    const double geometric = height / weight - 0.5;  // in cell indices (centre at j + 0.5)
    std::map<lpv::PropagationMode, double> landed;
    for (auto mode : {lpv::PropagationMode::standard, lpv::PropagationMode::pencil,
                      lpv::PropagationMode::direction_preserving}) {
        const ShGrid acc = lpv::propagate(single_vpl(n, source, aim, glm::vec3(1.0f)), gv,
                                          iterations, true, lpv::PropagationForm::gather, mode);
        double flux = 0.0, weighted = 0.0;
        for (int k = 0; k < n; ++k)
            for (int j = 0; j < n; ++j) {
                const double f = lpv::shared::cell_flux(acc.r[acc.index(glm::ivec3(kProbe, j, k))]);
                flux += f;
                weighted += f * j;
            }
        ASSERT_GT(flux, 0.0);
        landed[mode] = weighted / flux;
    }
    const double standard = landed[lpv::PropagationMode::standard];
    const double pencil = landed[lpv::PropagationMode::pencil];
    const double preserving = landed[lpv::PropagationMode::direction_preserving];
    std::printf(
        "beam through a doorway, mean height 10 cells behind it: geometry %.2f, "
        "direction-preserving %.2f, pencil %.2f, standard %.2f (cells)\n",
        geometric, preserving, pencil, standard);
    EXPECT_NEAR(geometric, 19.38, 0.01);
    EXPECT_NEAR(preserving, geometric, 0.5);  // measured 19.24
    EXPECT_NEAR(pencil, 12.33, 0.3);
    EXPECT_NEAR(standard, 10.91, 0.3);
}

TEST(Propagation, ACollimatedBundleKeepsItsDirectionAndMovesAlongIt) {
    // A single direction D (coefficients flux * sh_dir(D)): all of it is a bundle, whatever the
    // threshold. Each step moves its light by D / |D|_1 on average (a cell along the axes, in
    // the shares of D's components) and keeps it a single direction along D.
    const GvGrid open(40, 1.0f, glm::vec3(0.0f));
    const glm::ivec3 at(4, 4, 20);
    const glm::vec3 d = glm::normalize(glm::vec3(3.0f, 2.0f, -1.0f));
    ShGrid current(40, 1.0f, glm::vec3(0.0f));
    current.r[current.index(at)] = sh::sh_dir(d);
    current.g[current.index(at)] = sh::sh_dir(d);
    current.b[current.index(at)] = sh::sh_dir(d);
    constexpr int steps = 12;
    for (int it = 0; it < steps; ++it) {
        ShGrid next;
        lpv::propagate_step(current, open, next, lpv::PropagationMode::direction_preserving);
        current = std::move(next);
    }
    glm::dvec3 centroid(0.0);
    double flux = 0.0;
    glm::dvec4 sum(0.0);
    for (int k = 0; k < 40; ++k)
        for (int j = 0; j < 40; ++j)
            for (int i = 0; i < 40; ++i) {
                const glm::vec4 c = current.r[current.index(glm::ivec3(i, j, k))];
                flux += c.x;
                centroid += double(c.x) * glm::dvec3(i, j, k);
                sum += glm::dvec4(c);
            }
    centroid = centroid / flux - glm::dvec3(at);
    const glm::dvec3 expected =
        double(steps) * glm::dvec3(d) / double(glm::dot(glm::abs(d), glm::vec3(1.0f)));
    EXPECT_NEAR(flux, sh::LPV_SH_C0, 1e-5);  // the flux is kept
    EXPECT_LT(glm::length(centroid - expected), 1e-3);
    // The summed light is still the single direction D: sh_dir(D) times its flux.
    const glm::dvec4 single = glm::dvec4(sh::sh_dir(d)) * (flux / sh::LPV_SH_C0);
    EXPECT_LT(glm::length(sum - single), 1e-5);
}

TEST(Propagation, LightMovesOneCellPerStepAndNotBehindTheLobe) {
    const GvGrid open(8, 1.0f, glm::vec3(0.0f));
    const glm::ivec3 c(4, 4, 4);
    const ShGrid injected = single_vpl(8, c, glm::vec3(1, 0, 0), glm::vec3(1.0f));
    ShGrid step;
    lpv::propagate_step(injected, open, step);
    for (int k = 0; k < 8; ++k) {
        for (int j = 0; j < 8; ++j) {
            for (int i = 0; i < 8; ++i) {
                const glm::ivec3 cell(i, j, k);
                const glm::ivec3 delta = glm::abs(cell - c);
                const bool neighbour = delta.x + delta.y + delta.z == 1;
                const bool behind = cell == c - glm::ivec3(1, 0, 0);
                const float dc = step.r[step.index(cell)].x;
                if (neighbour && !behind)
                    EXPECT_GT(dc, 0.0f) << i << "," << j << "," << k;
                else
                    EXPECT_EQ(dc, 0.0f) << i << "," << j << "," << k;
            }
        }
    }
    // The front neighbour gets the most.
    const float front = step.r[step.index(c + glm::ivec3(1, 0, 0))].x;
    const float side = step.r[step.index(c + glm::ivec3(0, 1, 0))].x;
    EXPECT_GT(front, side);
}

TEST(Propagation, AccumulationIsInjectedPlusEachIterationOfThePrevious) {
    std::mt19937 rng(9);
    ShGrid injected(10, 0.5f, glm::vec3(-1.0f));
    std::vector<Vpl> vpls;
    for (int v = 0; v < 50; ++v)
        vpls.push_back({glm::vec3(uniform(rng, 0.0f, 3.0f), uniform(rng, 0.0f, 3.0f),
                                  uniform(rng, 0.0f, 3.0f)),
                        lpv::test::random_unit(rng), glm::vec3(uniform(rng, 0.0f, 1.0f))});
    lpv::inject_vpls(injected, vpls);
    const GvGrid gv(10, 0.5f, glm::vec3(-1.0f));

    const ShGrid none = lpv::propagate(injected, gv, 0, true);
    EXPECT_EQ(none.r, injected.r);

    ShGrid expected = injected, current = injected;
    for (int it = 0; it < 3; ++it) {
        ShGrid next;
        lpv::propagate_step(current, gv, next);
        for (std::size_t c = 0; c < expected.cell_count(); ++c) {
            expected.r[c] += next.r[c];
            expected.g[c] += next.g[c];
            expected.b[c] += next.b[c];
        }
        current = std::move(next);
    }
    const ShGrid got = lpv::propagate(injected, gv, 3, true);
    EXPECT_EQ(got.r, expected.r);
    EXPECT_EQ(got.g, expected.g);
    EXPECT_EQ(got.b, expected.b);
}

TEST(Propagation, GatherAndScatterAgreeOnRandomVolumeWithRandomGv) {
    std::mt19937 rng(13);
    const int n = 16;
    ShGrid injected(n, 0.25f, glm::vec3(2.0f, -1.0f, 0.5f));
    std::uniform_real_distribution<float> coeff(-1.0f, 1.0f);
    auto random_vec4 = [&] { return glm::vec4(coeff(rng), coeff(rng), coeff(rng), coeff(rng)); };
    for (std::size_t c = 0; c < injected.cell_count(); ++c) {
        injected.r[c] = random_vec4();
        injected.g[c] = random_vec4();
        injected.b[c] = random_vec4();
    }
    GvGrid gv(n, injected.cell_size, injected.origin);
    std::vector<lpv::Surfel> surfels;
    const float extent = n * injected.cell_size;
    for (int s = 0; s < 3000; ++s)
        surfels.push_back(
            {injected.origin + glm::vec3(uniform(rng, 0.0f, extent), uniform(rng, 0.0f, extent),
                                         uniform(rng, 0.0f, extent)),
             lpv::test::random_unit(rng),
             uniform(rng, 0.0f, 1.5f) * injected.cell_size * injected.cell_size});
    lpv::inject_geometry(gv, surfels);

    for (int iterations : {1, 8}) {
        const ShGrid gather =
            lpv::propagate(injected, gv, iterations, true, lpv::PropagationForm::gather);
        const ShGrid scatter =
            lpv::propagate(injected, gv, iterations, true, lpv::PropagationForm::scatter);
        // The propagated part is a sum of non-negative multiples of cosine lobes, whose linear
        // coefficients never exceed 1.16 x their DC: its DC is the cell's magnitude scale.
        const float eps = std::numeric_limits<float>::epsilon();
        int bad = 0;
        for (std::size_t c = 0; c < injected.cell_count(); ++c) {
            const std::vector<glm::vec4>* channels[2][3] = {{&gather.r, &gather.g, &gather.b},
                                                            {&scatter.r, &scatter.g, &scatter.b}};
            const std::vector<glm::vec4>* inj[3] = {&injected.r, &injected.g, &injected.b};
            for (int ch = 0; ch < 3; ++ch) {
                const glm::vec4 a = (*channels[0][ch])[c];
                const glm::vec4 b = (*channels[1][ch])[c];
                const float scale = 2.0f * (a.x - (*inj[ch])[c].x) + 1e-30f;
                // Plus the rounding of adding into the accumulation (a few ulps of the sum).
                // Written as "not within", so that a NaN on either side counts.
                for (int k = 0; k < 4; ++k)
                    if (!(std::abs(a[k] - b[k]) <= 1e-5f * scale + 4.0f * eps * std::abs(a[k])))
                        ++bad;
            }
        }
        EXPECT_EQ(bad, 0) << iterations << " iterations";
        const glm::vec3 fg = lpv::total_flux(gather), fs = lpv::total_flux(scatter);
        for (int ch = 0; ch < 3; ++ch)
            EXPECT_NEAR(fg[ch], fs[ch], 1e-5f * std::abs(fg[ch])) << iterations << " iterations";
    }
}

TEST(Propagation, RejectsMismatchedGvAndNegativeIterations) {
    const ShGrid grid(8, 1.0f, glm::vec3(0.0f));
    const GvGrid other_size(4, 1.0f, glm::vec3(0.0f));
    const GvGrid other_origin(8, 1.0f, glm::vec3(0.5f));
    ShGrid out;
    EXPECT_THROW(lpv::propagate_step(grid, other_size, out), eng::Error);
    EXPECT_THROW(lpv::propagate_step_scatter(grid, other_origin, out), eng::Error);
    EXPECT_THROW((void)lpv::propagate(grid, GvGrid(8, 1.0f, glm::vec3(0.0f)), -1, true),
                 eng::Error);
    EXPECT_THROW((void)lpv::propagate(grid, other_size, 2, true), eng::Error);
    ShGrid same(8, 1.0f, glm::vec3(0.0f));
    EXPECT_THROW(lpv::propagate_step(same, GvGrid(8, 1.0f, glm::vec3(0.0f)), same), eng::Error);
    // Without occlusion the GV is never read.
    EXPECT_NO_THROW((void)lpv::propagate(grid, GvGrid{}, 2, false));
}

}  // namespace
