// The SH constants of lpv_math.h against numerical integration over the sphere.
#include <lpv/lpv_math.hpp>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "lpv_test_util.hpp"

namespace {

using lpv::test::integrate_sphere;
namespace sh = lpv::shared;

glm::dvec4 basis(glm::dvec3 w) {
    return glm::dvec4(sh::sh_dir(glm::vec3(w)));
}

// Checks a clamped-cosine projection function (sh_cos or a deliberately wrong one) against the
// numerical projection of max(0, <n, w>) onto the basis, for the axes and random normals. Returns
// one message per wrong coefficient; empty means correct.
using ShCosFn = glm::vec4 (*)(glm::vec3);
std::vector<std::string> check_cosine_lobe(ShCosFn sh_cos_fn) {
    std::vector<glm::dvec3> normals = {{1, 0, 0}, {0, -1, 0}, {0, 0, 1}};
    std::mt19937 rng(7);
    for (int i = 0; i < 4; ++i) normals.push_back(lpv::test::random_unit_d(rng));

    std::vector<std::string> problems;
    for (const glm::dvec3& n : normals) {
        const glm::dvec4 numeric = integrate_sphere(
            [&](glm::dvec3 w) { return std::max(0.0, glm::dot(n, w)) * basis(w); });
        const glm::vec4 got = sh_cos_fn(glm::vec3(n));
        for (int k = 0; k < 4; ++k) {
            if (!(std::abs(got[k] - numeric[k]) <= 2e-5))  // a NaN is a problem too
                problems.push_back(
                    fmt::format("n = ({:.3f}, {:.3f}, {:.3f}): coefficient {} is {:.7f}, "
                                "numerical projection {:.7f}",
                                n.x, n.y, n.z, k, got[k], numeric[k]));
        }
    }
    return problems;
}

// sqrt(pi) / 3 instead of sqrt(pi / 3) for the linear band: a bug of public implementations.
glm::vec4 sh_cos_with_wrong_constant(glm::vec3 n) {
    const float c1 = std::sqrt(std::numbers::pi_v<float>) / 3.0f;
    return glm::vec4(sh::LPV_SH_COS_C0, -c1 * n.y, c1 * n.z, -c1 * n.x);
}

TEST(ShBasis, IsOrthonormalUnderNumericalIntegration) {
    for (int a = 0; a < 4; ++a) {
        const glm::dvec4 row =
            integrate_sphere([&](glm::dvec3 w) { return basis(w)[a] * basis(w); });
        for (int b = 0; b < 4; ++b)
            EXPECT_NEAR(row[b], a == b ? 1.0 : 0.0, 1e-5) << "<Y" << a << ", Y" << b << ">";
    }
}

TEST(ShBasis, ConstantsMatchTheirClosedForms) {
    const double pi = std::numbers::pi;
    EXPECT_NEAR(sh::LPV_SH_C0, 0.5 / std::sqrt(pi), 1e-7);
    EXPECT_NEAR(sh::LPV_SH_C1, std::sqrt(3.0 / (4.0 * pi)), 1e-7);
    EXPECT_NEAR(sh::LPV_SH_COS_C0, std::sqrt(pi) / 2.0, 1e-7);
    EXPECT_NEAR(sh::LPV_SH_COS_C1, std::sqrt(pi / 3.0), 1e-7);
    EXPECT_NEAR(sh::LPV_DC_TO_FLUX, 2.0 * std::sqrt(pi), 1e-6);
    EXPECT_NEAR(sh::LPV_INV_PI, 1.0 / pi, 1e-7);
}

TEST(ShBasis, ClampedCosineLobeProjectsToShCos) {
    const std::vector<std::string> problems = check_cosine_lobe(&sh::sh_cos);
    EXPECT_TRUE(problems.empty()) << fmt::format("{}", fmt::join(problems, "\n"));
}

TEST(ShBasis, CosineLobeCheckCatchesTheSqrtPiOverThreeBug) {
    const std::vector<std::string> problems = check_cosine_lobe(&sh_cos_with_wrong_constant);
    // Every normal has at least one non-zero linear coefficient, so each one is reported.
    EXPECT_GE(problems.size(), 7u);
}

TEST(ShBasis, IntegralOfProductOfExpansionsIsDotProductOfCoefficients) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> coeff(-1.0, 1.0);
    for (int trial = 0; trial < 4; ++trial) {
        const glm::dvec4 a(coeff(rng), coeff(rng), coeff(rng), coeff(rng));
        const glm::dvec4 b(coeff(rng), coeff(rng), coeff(rng), coeff(rng));
        const double numeric = integrate_sphere(
            [&](glm::dvec3 w) { return glm::dot(a, basis(w)) * glm::dot(b, basis(w)); });
        EXPECT_NEAR(numeric, glm::dot(a, b), 1e-5);
    }
}

TEST(ShBasis, CosineLobeExpansionIntegratesToPi) {
    // The projected lobe keeps the exact lobe's integral (pi): the flux rule of injection.
    std::mt19937 rng(3);
    const glm::vec3 n = lpv::test::random_unit(rng);
    const glm::dvec4 c(sh::sh_cos(n));
    const double integral = integrate_sphere([&](glm::dvec3 w) { return glm::dot(c, basis(w)); });
    EXPECT_NEAR(integral, std::numbers::pi, 1e-5);
    EXPECT_NEAR(sh::cell_flux(sh::vpl_coeffs(n, 2.0f)), 2.0f, 1e-6f);
}

}  // namespace
