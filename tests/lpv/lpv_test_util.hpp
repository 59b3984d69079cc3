#pragma once
// Helpers shared by the LPV tests: seeded random directions and a sphere quadrature.
#include <glm/glm.hpp>

#include <cmath>
#include <numbers>
#include <random>

namespace lpv::test {

inline glm::dvec3 random_unit_d(std::mt19937& rng) {
    std::normal_distribution<double> gauss(0.0, 1.0);
    glm::dvec3 v(0.0);
    while (glm::length(v) < 1e-6) v = glm::dvec3(gauss(rng), gauss(rng), gauss(rng));
    return glm::normalize(v);
}

inline glm::vec3 random_unit(std::mt19937& rng) {
    return glm::vec3(random_unit_d(rng));
}

inline float uniform(std::mt19937& rng, float lo, float hi) {
    return std::uniform_real_distribution<float>(lo, hi)(rng);
}

// Midpoint rule on the unit sphere, uniform in z = cos(theta) and in phi: by Archimedes' theorem
// the cells have equal area, so every sample weighs 4 pi / (nz nphi). f(glm::dvec3 w) returns a
// double or a glm::dvec4 (four integrals in one pass).
// Error O(1/nz^2) for smooth integrands; a kink (clamped cosine) adds a few 1e-6 at the default.
template <typename F>
auto integrate_sphere(F&& f, int nz = 600, int nphi = 1200) {
    using R = decltype(f(glm::dvec3(0.0)));
    const double two_pi = 2.0 * std::numbers::pi;
    R sum = R(0.0);
    for (int iz = 0; iz < nz; ++iz) {
        const double z = -1.0 + (iz + 0.5) * 2.0 / nz;
        const double r = std::sqrt(1.0 - z * z);
        for (int ip = 0; ip < nphi; ++ip) {
            const double phi = (ip + 0.5) * two_pi / nphi;
            sum += f(glm::dvec3(r * std::cos(phi), r * std::sin(phi), z));
        }
    }
    return sum * (4.0 * std::numbers::pi / (static_cast<double>(nz) * nphi));
}

}  // namespace lpv::test
