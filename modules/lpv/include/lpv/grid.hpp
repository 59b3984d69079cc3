#pragma once
// The CPU-side volumes of the LPV reference and the conventions the GPU passes must share.
//
// World placement (both grids): n cells per axis (cubic), cell size s, `origin` = world position
// of the LPV grid's minimum corner.
//  - ShGrid, the light volume: cell (i, j, k) spans origin + [i, i+1) s (per axis), its centre is
//    origin + (i + 0.5, j + 0.5, k + 0.5) s. Three channels r, g, b of n^3 SH coefficient vectors
//    (order Y00, Y1-1, Y10, Y11, see lpv_math.h) and the emitter mask m (M.xyz, W), linear index
//    i + n (j + n k), i fastest.
//  - GvGrid, the geometry volume: same n, s and origin; texel (i, j, k) holds in .x, .y, .z the
//    coverage (0..1) of LPV cell (i, j, k)'s three lower faces, the ones through its corner
//    origin + (i, j, k) s (lpv_math.h, face coverage). Texels outside [0, n) read as zero, so the
//    grid's upper boundary faces never occlude.
#include <engine/util/error.hpp>

#include "engine/util/glm.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace lpv {

// Largest grid the reference accepts: 512^3 cells are already 6 GiB of coefficients.
inline constexpr int max_grid_size = 512;

inline void validate_grid(int n, float cell_size, const char* what) {
    if (n <= 0 || n > max_grid_size)
        eng::fail("{}: grid size n = {} is out of range; use 1..{} cells per axis", what, n,
                  max_grid_size);
    if (!(cell_size > 0.0f) || !std::isfinite(cell_size))
        eng::fail("{}: cell size {} must be finite and > 0", what, cell_size);
}

// Shared indexing for both grids.
struct GridShape {
    int n = 0;
    float cell_size = 0.0f;
    glm::vec3 origin{0.0f};

    [[nodiscard]] std::size_t cell_count() const {
        return static_cast<std::size_t>(n) * static_cast<std::size_t>(n) *
               static_cast<std::size_t>(n);
    }
    [[nodiscard]] bool contains(glm::ivec3 c) const {
        return c.x >= 0 && c.y >= 0 && c.z >= 0 && c.x < n && c.y < n && c.z < n;
    }
    [[nodiscard]] std::size_t index(glm::ivec3 c) const {
        return static_cast<std::size_t>(c.x) +
               static_cast<std::size_t>(n) *
                   (static_cast<std::size_t>(c.y) +
                    static_cast<std::size_t>(n) * static_cast<std::size_t>(c.z));
    }
    [[nodiscard]] bool same_shape(const GridShape& o) const {
        return n == o.n && cell_size == o.cell_size && origin == o.origin;
    }
};

struct ShGrid : GridShape {
    std::vector<glm::vec4> r, g, b, m;
    // The cells light propagates in, the first and the last of each axis (lpv::propagation_box:
    // those within a cell of the scene's bounds); the whole grid unless set. Propagation keeps
    // nothing outside it.
    glm::ivec3 box_min{0}, box_max{-1};

    ShGrid() = default;
    ShGrid(int size, float cell, glm::vec3 min_corner) {
        validate_grid(size, cell, "ShGrid");
        n = size;
        cell_size = cell;
        origin = min_corner;
        box_max = glm::ivec3(n - 1);
        clear();
    }

    [[nodiscard]] bool propagates(glm::ivec3 c) const {
        return glm::all(glm::greaterThanEqual(c, box_min)) &&
               glm::all(glm::lessThanEqual(c, box_max));
    }

    [[nodiscard]] glm::vec3 cell_centre(glm::ivec3 c) const {
        return origin + (glm::vec3(c) + 0.5f) * cell_size;
    }
    void clear() {
        for (auto* v : channels()) v->assign(cell_count(), glm::vec4(0.0f));
    }
    // r, g, b, m in the order of the GPU's volumes.
    std::array<std::vector<glm::vec4>*, 4> channels() { return {&r, &g, &b, &m}; }
    std::array<const std::vector<glm::vec4>*, 4> channels() const { return {&r, &g, &b, &m}; }
};

struct GvGrid : GridShape {
    std::vector<glm::vec4> coverage;
    // Per face (.x, .y, .z as coverage), the coverage-weighted mean position of what covers it
    // along its axis, in cells from the face (-0.5 to 0.5; lpv_math.h, face_offset); 0 where
    // nothing does. Only the resolve reads it; may be left empty (every blocker at its face).
    std::vector<glm::vec4> offset;

    GvGrid() = default;
    GvGrid(int size, float cell, glm::vec3 lpv_min_corner) {
        validate_grid(size, cell, "GvGrid");
        n = size;
        cell_size = cell;
        origin = lpv_min_corner;
        coverage.assign(cell_count(), glm::vec4(0.0f));
        offset.assign(cell_count(), glm::vec4(0.0f));
    }

    // The lower corner of cell c, where its three lower faces meet.
    [[nodiscard]] glm::vec3 cell_centre(glm::ivec3 c) const {
        return origin + glm::vec3(c) * cell_size;
    }
    // Zero outside the grid: nothing covered.
    [[nodiscard]] glm::vec4 at(glm::ivec3 c) const {
        return contains(c) ? coverage[index(c)] : glm::vec4(0.0f);
    }
    [[nodiscard]] glm::vec4 offset_at(glm::ivec3 c) const {
        return contains(c) && !offset.empty() ? offset[index(c)] : glm::vec4(0.0f);
    }
};

}  // namespace lpv
