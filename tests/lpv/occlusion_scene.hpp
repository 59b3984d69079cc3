#pragma once
// The occlusion test scene, shared by the CPU reference test and the GPU variants' test.
//
// Cell size 1, 24^3 cells: a VPL with normal +X in cell (5, 12, 12); a wall of surfels of area s^2
// facing the VPL (normal -X) on the plane x = 8, i.e. on the faces between LPV cells x = 7 and
// x = 8, covering the whole grid cross-section (optionally with a square hole); the receiver
// region is every cell with x >= 8, behind the wall. 8 iterations.
#include <lpv/cpu_reference.hpp>

#include <vector>

namespace lpv::test {

inline constexpr int kOcclusionGrid = 24;
inline constexpr int kWallX = 8;
inline constexpr int kOcclusionIterations = 8;
inline const glm::ivec3 kSourceCell(5, 12, 12);

struct Hole {
    int lo = 0, hi = -1;  // cells [lo, hi] whose faces stay open, on both in-plane axes
};

inline GvGrid occlusion_wall(Hole hole = {}) {
    GvGrid gv(kOcclusionGrid, 1.0f, glm::vec3(0.0f));
    std::vector<Surfel> surfels;
    for (int k = 0; k < kOcclusionGrid; ++k) {
        for (int j = 0; j < kOcclusionGrid; ++j) {
            const bool open = j >= hole.lo && j <= hole.hi && k >= hole.lo && k <= hole.hi;
            if (open) continue;
            surfels.push_back(
                {gv.cell_centre(glm::ivec3(kWallX, j, k)), glm::vec3(-1, 0, 0), 1.0f});
        }
    }
    inject_geometry(gv, surfels);
    return gv;
}

inline ShGrid occlusion_source() {
    ShGrid injected(kOcclusionGrid, 1.0f, glm::vec3(0.0f));
    const glm::vec3 n(1, 0, 0);
    const Vpl vpl{injected.cell_centre(kSourceCell) - 0.25f * n, n, glm::vec3(1.0f)};
    inject_vpls(injected, std::span<const Vpl>(&vpl, 1));
    return injected;
}

// Flux (red channel) in the cells with x >= x_min and both other indices in [lo, hi].
inline double region_flux(const ShGrid& g, int x_min, int lo = 0, int hi = kOcclusionGrid - 1) {
    double sum = 0.0;
    for (int k = lo; k <= hi; ++k)
        for (int j = lo; j <= hi; ++j)
            for (int i = x_min; i < g.n; ++i)
                sum += shared::cell_flux(g.r[g.index(glm::ivec3(i, j, k))]);
    return sum;
}

}  // namespace lpv::test
