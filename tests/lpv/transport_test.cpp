// Transport against an analytic truth: the irradiance that a uniformly emitting wall brings to
// the floor beside it, the CPU reference's LPV (injection, propagation with the GV, resolve with
// the emitter mask) against the form-factor integral. This is the light that the truth kit's
// sunlit ground gets from sunlit walls (tests/truth/README.md, "What holds the sunlit row back"),
// without the cascades, the RSM or the rasterised GV in the way.
//
// Cell size 1, 32^3 cells. The floor covers the plane y = 6 (every face there); the wall, a
// Lambertian emitter of exitance B = 1 facing +X, covers x = 6 over y in [6, 14] and z in
// [8, 24] (8 cells high, 16 wide), sampled 4 x 4 per cell face as VPLs and as GV surfels. The
// receivers are floor points at distance d in front of the wall's middle.
#include <lpv/cpu_reference.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

namespace {

using lpv::GvGrid;
using lpv::ShGrid;

constexpr int kGrid = 32;
constexpr float kFloorY = 6.0f, kWallX = 6.0f, kHeight = 8.0f, kZ0 = 8.0f, kZ1 = 24.0f;
constexpr int kSub = 4;  // VPLs and surfels per cell edge

struct WallAndFloor {
    GvGrid gv{kGrid, 1.0f, glm::vec3(0.0f)};
    ShGrid injected{kGrid, 1.0f, glm::vec3(0.0f)};
};

WallAndFloor wall_and_floor() {
    WallAndFloor s;
    std::vector<lpv::Surfel> floor, wall;
    const float area = 1.0f / (kSub * kSub);
    for (int i = 0; i < kGrid * kSub; ++i) {
        for (int k = 0; k < kGrid * kSub; ++k) {
            floor.push_back({glm::vec3((i + 0.5f) / kSub, kFloorY, (k + 0.5f) / kSub),
                             glm::vec3(0, 1, 0), area});
        }
    }
    std::vector<lpv::Vpl> vpls;
    for (int j = 0; j < int(kHeight) * kSub; ++j) {
        for (int k = 0; k < int(kZ1 - kZ0) * kSub; ++k) {
            const glm::vec3 q(kWallX, kFloorY + (j + 0.5f) / kSub, kZ0 + (k + 0.5f) / kSub);
            wall.push_back({q, glm::vec3(1, 0, 0), area});
            vpls.push_back({q, glm::vec3(1, 0, 0), glm::vec3(area)});  // flux B dA
        }
    }
    // One call per source, as the GPU's RSM and camera shares: each face keeps the larger.
    lpv::inject_geometry(s.gv, floor);
    lpv::inject_geometry(s.gv, wall);
    lpv::inject_vpls(s.injected, vpls);
    return s;
}

// The irradiance at floor point p from the wall: the integral of B / pi cos(emitter) cos(receiver)
// / r^2 over it (midpoint rule, 16 x 16 per cell face).
double form_factor_irradiance(glm::dvec3 p) {
    constexpr int f = 16;
    double e = 0.0;
    for (int j = 0; j < int(kHeight) * f; ++j) {
        for (int k = 0; k < int(kZ1 - kZ0) * f; ++k) {
            const glm::dvec3 q(kWallX, kFloorY + (j + 0.5) / f, kZ0 + (k + 0.5) / f);
            const glm::dvec3 v = p - q;
            const double r2 = glm::dot(v, v), r = std::sqrt(r2);
            const double emitter = v.x / r, receiver = -v.y / r;
            if (emitter > 0.0 && receiver > 0.0) e += emitter * receiver / r2;
        }
    }
    return e / (std::numbers::pi * f * f);
}

TEST(Transport, AWallLightsTheFloorBesideItAsTheFormFactorSaysNearByAndShortOfItFarAway) {
    const WallAndFloor scene = wall_and_floor();
    const ShGrid defaults = lpv::propagate(scene.injected, scene.gv, 16, true);  // the default
    const ShGrid converged = lpv::propagate(scene.injected, scene.gv, 48, true);
    std::printf("   d (cells)  form factor  16 steps / it  48 steps / it\n");
    for (const float d : {0.5f, 1.0f, 1.5f, 2.0f, 3.0f, 4.0f, 6.0f, 8.0f, 12.0f}) {
        const glm::vec3 p(kWallX + d, kFloorY, 0.5f * (kZ0 + kZ1));
        const double truth = form_factor_irradiance(glm::dvec3(p));
        const double at16 = lpv::resolve(defaults, scene.gv, p, glm::vec3(0, 1, 0), true).r / truth;
        const double at48 =
            lpv::resolve(converged, scene.gv, p, glm::vec3(0, 1, 0), true).r / truth;
        std::printf("   %5.1f      %8.5f     %8.3f       %8.3f\n", d, truth, at16, at48);
        // Within a quarter of the truth near the wall, where the truth kit's floors get most of
        // a wall's light (measured 0.85-1.17 up to 3 cells).
        if (d <= 3.0f) {
            EXPECT_GT(at16, 0.8) << d;
            EXPECT_LT(at16, 1.25) << d;
        }
        // Farther away the light of 16 steps has not all arrived (the pencil step's light moves
        // about half a cell per step on average): 0.78 of the truth at 4 cells, 0.39 at 8, 0.03
        // at 12. Converged, it is still short: light running along the floor reaches it, and is
        // absorbed by it, before it should (0.82 at 4 cells, 0.69 at 8, 0.60 at 12; without the
        // floor in the GV, 64 steps on a 48^3 grid: 0.81-0.87 from 4 to 16 cells). Held where
        // measured, so that a change that loses more of it fails.
        if (d == 8.0f) {
            EXPECT_GT(at16, 0.3);
            EXPECT_GT(at48, 0.6);
            EXPECT_LT(at48, 1.0);
        }
    }
}

}  // namespace
