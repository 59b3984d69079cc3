// More bounces (Settings::bounces): the re-injection (shaders/lpv/bounce.comp) against the same
// maths on the CPU (lpv_math.h, cell_face_kernel), the voxelized albedo beside the Cornell box's
// red wall, and the accumulation of both bounces. With no propagation each bounce's
// accumulation is its injected light, so the GPU's volumes can be checked texel by texel.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "engine/scene/builtin.hpp"
#include "gpu_fixture.hpp"
#include "lpv/lpv_math.hpp"
#include "samples/renderer.hpp"

namespace eng::test {
namespace {

std::vector<glm::vec4> texels(const rg::ImageReadback& rb) {
    std::vector<glm::vec4> out(rb.size() / sizeof(glm::vec4));
    std::memcpy(out.data(), rb.data(), out.size() * sizeof(glm::vec4));
    return out;
}

class Bounce : public GpuTest {};

class BounceScenes : public Bounce, public ::testing::WithParamInterface<const char*> {};

TEST_P(BounceScenes, TheSecondBounceReflectsWhatTheFirstBringsToTheCoveredFacesWithTheirAlbedo) {
    const bool is_cornell = std::string(GetParam()) == "cornell";
    const scene::Scene cornell = is_cornell ? scene::cornell_box() : scene::atrium();
    samples::Renderer r(context(), cornell);
    r.settings.width = 64;
    r.settings.height = 48;
    r.settings.lpv.cascades = 1;
    r.settings.lpv.format = lpv::VolumeFormat::Float32;
    r.settings.lpv.propagations = 0;  // each bounce's accumulation is its injected light
    r.settings.lpv.bounces = 2;
    const std::string rgbm = "rgbm";
    std::vector<std::string> capture{"lpv.gv", "lpv.albedo"};
    for (char c : rgbm) {
        capture.push_back(std::string("lpv.injected.") + c);
        capture.push_back(std::string("lpv.bounce2.injected.") + c);
        capture.push_back(std::string("lpv.accum.") + c);
        capture.push_back(std::string("lpv.bounces.") + c);
    }
    r.render(cornell.cameras[0], cornell.lights[0], capture);
    const int n = int(r.settings.lpv.grid);
    const std::vector<glm::vec4> gv = texels(r.readback("lpv.gv"));
    const std::vector<glm::vec4> albedo = texels(r.readback("lpv.albedo"));
    std::vector<glm::vec4> first[4], second[4], accum[4], later[4];
    for (int k = 0; k < 4; ++k) {
        first[k] = texels(r.readback(std::string("lpv.injected.") + rgbm[size_t(k)]));
        second[k] = texels(r.readback(std::string("lpv.bounce2.injected.") + rgbm[size_t(k)]));
        accum[k] = texels(r.readback(std::string("lpv.accum.") + rgbm[size_t(k)]));
        later[k] = texels(r.readback(std::string("lpv.bounces.") + rgbm[size_t(k)]));
    }
    ASSERT_EQ(gv.size(), size_t(n) * n * n);
    const auto at = [&](glm::ivec3 c) { return size_t(c.x + n * (c.y + n * c.z)); };
    const auto inside = [&](glm::ivec3 c) {
        return glm::all(glm::greaterThanEqual(c, glm::ivec3(0))) &&
               glm::all(glm::lessThan(c, glm::ivec3(n)));
    };
    double worst = 0.0, largest = 0.0, worst_sum = 0.0;
    size_t reflecting = 0;
    for (int z = 0; z < n; ++z) {
        for (int y = 0; y < n; ++y) {
            for (int x = 0; x < n; ++x) {
                const glm::ivec3 cell(x, y, z);
                glm::vec4 expected[4] = {glm::vec4(0.0f), glm::vec4(0.0f), glm::vec4(0.0f),
                                         glm::vec4(0.0f)};
                for (int i = 0; i < 6; ++i) {
                    const glm::vec3 d = lpv::shared::neighbour_dir(i);
                    const int axis = i / 2;
                    glm::ivec3 owner = cell;
                    if (i % 2 == 0) owner[axis] += 1;  // the upper face is the neighbour's
                    if (!inside(owner)) continue;
                    const float coverage = std::clamp(gv[at(owner)][axis], 0.0f, 1.0f);
                    const glm::vec3 rho(albedo[at(owner)]);
                    const glm::vec4 k = lpv::shared::cell_face_kernel(d);
                    glm::vec3 flux;
                    for (int c = 0; c < 3; ++c) {
                        flux[c] =
                            rho[c] * coverage * std::max(0.0f, glm::dot(first[c][at(cell)], k));
                    }
                    const glm::vec4 lobe = lpv::shared::vpl_coeffs(-d, 1.0f);
                    for (int c = 0; c < 3; ++c) expected[c] += lobe * flux[c];
                    expected[3] += lpv::shared::vpl_mask(-d, lpv::shared::luminance_of(flux));
                }
                reflecting += expected[0].x > 0.0f;
                for (int c = 0; c < 4; ++c) {
                    const glm::vec4 g = second[c][at(cell)];
                    for (int j = 0; j < 4; ++j) {
                        const double diff = std::abs(double(g[j]) - expected[c][j]);
                        worst = std::isfinite(diff) ? std::max(worst, diff) : INFINITY;
                        largest = std::max(largest, double(std::abs(expected[c][j])));
                        // The first bounce's accumulation stays its own; the later bounces'
                        // (here the second's injected light alone) are apart.
                        const double apart =
                            std::max(std::abs(accum[c][at(cell)][j] - first[c][at(cell)][j]),
                                     std::abs(later[c][at(cell)][j] - second[c][at(cell)][j]));
                        // Either side NaN: std::max would drop it.
                        const bool finite = std::isfinite(accum[c][at(cell)][j]) &&
                                            std::isfinite(first[c][at(cell)][j]) &&
                                            std::isfinite(later[c][at(cell)][j]) &&
                                            std::isfinite(second[c][at(cell)][j]);
                        worst_sum = finite ? std::max(worst_sum, apart) : INFINITY;
                    }
                }
            }
        }
    }
    std::printf(
        "second bounce vs the CPU: %zu cells reflect, worst difference %.3g of the largest "
        "coefficient; the accumulations are the bounces' apart to %.3g\n",
        reflecting, worst / largest, worst_sum / largest);
    // The Cornell box's sunlit patch has few VPLs beside covered faces; the atrium's sunlit
    // walls stand on its floor.
    EXPECT_GT(reflecting, is_cornell ? 4u : 40u);  // measured 6 and 62
    EXPECT_LT(worst, 1e-5 * largest);
    EXPECT_LT(worst_sum, 1e-5 * largest);
    if (!is_cornell) return;
    // The first cells along X that cover their X face, in the middle of the other two axes:
    // the red wall (-X; its black exterior face may share the cell, not its colour).
    glm::dvec3 red(0.0);
    for (int z = n / 3; z < 2 * n / 3; ++z) {
        for (int y = n / 3; y < 2 * n / 3; ++y) {
            for (int x = 0; x < n; ++x) {
                if (gv[at({x, y, z})].x < 0.5f) continue;
                red += glm::dvec3(albedo[at({x, y, z})]);
                break;
            }
        }
    }
    std::printf("albedo at the red wall: (%.3f, %.3f, %.3f) summed\n", red.r, red.g, red.b);
    ASSERT_GT(red.r, 0.0) << "no cell holds the red wall's albedo";
    EXPECT_GT(red.r / red.g, 3.0) << "(some cells hold the white floor's or ceiling's edge too)";
}

INSTANTIATE_TEST_SUITE_P(Scenes, BounceScenes, ::testing::Values("cornell", "atrium"),
                         [](const ::testing::TestParamInfo<const char*>& p) {
                             return std::string(p.param);
                         });

}  // namespace
}  // namespace eng::test
