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

// An axis-aligned rectangle of whole cells: corner + s * a + t * b for s in [0, na], t in
// [0, nb] (a, b unit axes), facing `normal`.
struct Rect {
    glm::vec3 corner, a, b, normal;
    int na, nb;
    // Its points at the centres of an f x f raster per cell.
    template <class F>
    void each_point(int f, F&& visit) const {
        for (int i = 0; i < na * f; ++i) {
            for (int j = 0; j < nb * f; ++j) {
                visit(glm::dvec3(corner) + (i + 0.5) / f * glm::dvec3(a) +
                      (j + 0.5) / f * glm::dvec3(b));
            }
        }
    }
};

const Rect kFloor{{0, kFloorY, 0}, {1, 0, 0}, {0, 0, 1}, {0, 1, 0}, kGrid, kGrid};
const Rect kWall{{kWallX, kFloorY, kZ0}, {0, 1, 0},     {0, 0, 1}, {1, 0, 0},
                 int(kHeight),           int(kZ1 - kZ0)};

struct Scene {
    GvGrid gv{kGrid, 1.0f, glm::vec3(0.0f)};
    ShGrid injected{kGrid, 1.0f, glm::vec3(0.0f)};
};

// `blockers` in the GV (sampled kSub x kSub per cell face as surfels) and `emitter` also as
// VPLs: a Lambertian emitter of exitance B = 1, flux B dA per VPL.
Scene scene_of(const std::vector<Rect>& blockers, const Rect& emitter) {
    Scene s;
    const float area = 1.0f / (kSub * kSub);
    for (const Rect& r : blockers) {
        std::vector<lpv::Surfel> surfels;
        r.each_point(kSub, [&](glm::dvec3 q) {
            surfels.push_back({glm::vec3(q), r.normal, area});
        });
        // One call per source, as the GPU's RSM and camera shares: each face keeps the larger.
        lpv::inject_geometry(s.gv, surfels);
    }
    std::vector<lpv::Vpl> vpls;
    emitter.each_point(kSub, [&](glm::dvec3 q) {
        vpls.push_back({glm::vec3(q), emitter.normal, glm::vec3(area)});
    });
    lpv::inject_vpls(s.injected, vpls);
    return s;
}

// The irradiance at point p (normal n) from `emitter`: the integral of B / pi cos(emitter)
// cos(receiver) / r^2 over it (midpoint rule, f x f per cell face), unoccluded.
double form_factor_irradiance(const Rect& emitter, glm::dvec3 p, glm::dvec3 n, int f = 16) {
    double e = 0.0;
    emitter.each_point(f, [&](glm::dvec3 q) {
        const glm::dvec3 v = p - q;
        const double r2 = glm::dot(v, v), r = std::sqrt(r2);
        const double out = glm::dot(v, glm::dvec3(emitter.normal)) / r, in = -glm::dot(v, n) / r;
        if (out > 0.0 && in > 0.0) e += out * in / r2;
    });
    return e / (std::numbers::pi * f * f);
}

// Ours / the form factor's at receiver p (normal n) after `iterations` steps.
double ratio(const Scene& s, const ShGrid& acc, const Rect& emitter, glm::vec3 p, glm::vec3 n) {
    return lpv::resolve(acc, s.gv, p, n, true).r /
           form_factor_irradiance(emitter, glm::dvec3(p), glm::dvec3(n), 8);
}

TEST(Transport, AWallLightsTheFloorBesideItAsTheFormFactorSaysNearByAndShortOfItFarAway) {
    const Scene scene = scene_of({kFloor, kWall}, kWall);
    const ShGrid defaults = lpv::propagate(scene.injected, scene.gv, 16, true);  // the default
    const ShGrid converged = lpv::propagate(scene.injected, scene.gv, 48, true);
    std::printf("   d (cells)  form factor  16 steps / it  48 steps / it\n");
    for (const float d : {0.5f, 1.0f, 1.5f, 2.0f, 3.0f, 4.0f, 6.0f, 8.0f, 12.0f}) {
        const glm::vec3 p(kWallX + d, kFloorY, 0.5f * (kZ0 + kZ1));
        const double truth = form_factor_irradiance(kWall, glm::dvec3(p), glm::dvec3(0, 1, 0));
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

TEST(Transport, ASunlitFloorLightsTheWallOnItNearItsFootAndShortOfItHigherUp) {
    // The floor emits over x in [6, 30] (24 cells out from the wall's foot), the wall is its
    // blocker at x = 6, 16 cells high; receivers on the wall at height h above the floor.
    const Rect floor{{kWallX, kFloorY, 0}, {1, 0, 0}, {0, 0, 1}, {0, 1, 0}, 24, kGrid};
    const Rect wall{{kWallX, kFloorY, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 0}, 16, kGrid};
    const Scene scene = scene_of({floor, wall}, floor);
    const ShGrid at16 = lpv::propagate(scene.injected, scene.gv, 16, true);
    const ShGrid at48 = lpv::propagate(scene.injected, scene.gv, 48, true);
    std::printf("   h (cells)  16 steps / it  48 steps / it\n");
    for (const float h : {0.5f, 1.0f, 2.0f, 4.0f, 8.0f}) {
        const glm::vec3 p(kWallX, kFloorY + h, 16.0f), n(1, 0, 0);
        const double r16 = ratio(scene, at16, floor, p, n), r48 = ratio(scene, at48, floor, p, n);
        std::printf("   %5.1f      %8.3f       %8.3f\n", h, r16, r48);
        // Measured: 1.16 / 1.25 at half a cell, 1.04 / 1.15 at 1, 0.83 / 0.97 at 2, 0.54 /
        // 0.74 at 4 and 0.15 / 0.52 at 8 cells up: too much by the floor (the 2-band lobes'
        // grazing light), and the light that reaches higher up arrives late and diffused.
        // Held where measured, so that a change that loses more of it fails.
        if (h <= 1.0f) {
            EXPECT_GT(r16, 0.9) << h;
            EXPECT_LT(r48, 1.35) << h;
        }
        if (h == 4.0f) {
            EXPECT_GT(r48, 0.65);
        }
    }
}

TEST(Transport, AWallLightsTheWallFacingItShortOfTheFormFactorEvenConverged) {
    // The wall of the first test lights a blocker facing it 6 cells away, on the same floor.
    const Rect facing{{kWallX + 6.0f, kFloorY, kZ0},
                      {0, 1, 0},
                      {0, 0, 1},
                      {-1, 0, 0},
                      int(kHeight),
                      int(kZ1 - kZ0)};
    const Scene scene = scene_of({kFloor, kWall, facing}, kWall);
    const ShGrid at16 = lpv::propagate(scene.injected, scene.gv, 16, true);
    const ShGrid at48 = lpv::propagate(scene.injected, scene.gv, 48, true);
    for (const float h : {1.0f, 4.0f, 7.0f}) {
        const glm::vec3 p(kWallX + 6.0f, kFloorY + h, 16.0f), n(-1, 0, 0);
        const double r16 = ratio(scene, at16, kWall, p, n), r48 = ratio(scene, at48, kWall, p, n);
        std::printf("   h %4.1f: 16 steps %.3f, 48 steps %.3f of the form factor\n", h, r16, r48);
        // Measured 0.61-0.68 at both: the light that leaves the wall head-on spreads sideways
        // and down at every step, and the floor absorbs what turns down into it (3 cells
        // apart: 0.83-0.92). Held where measured.
        EXPECT_GT(r48, 0.55) << h;
        EXPECT_LT(r48, 1.0) << h;
    }
}

}  // namespace
