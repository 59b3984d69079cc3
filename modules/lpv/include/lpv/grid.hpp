#pragma once
// The CPU-side volumes of the LPV reference and the conventions the GPU passes must share.
//
// World placement (both grids): n cells per axis (cubic), cell size s, `origin` = world position
// of the LPV grid's minimum corner.
//  - ShGrid, the light volume: cell (i, j, k) spans origin + [i, i+1) s (per axis), its centre is
//    origin + (i + 0.5, j + 0.5, k + 0.5) s. Three channels r, g, b of n^3 SH coefficient vectors
//    (order Y00, Y1-1, Y10, Y11, see lpv_math.h), linear index i + n (j + n k), i fastest.
//  - GvGrid, the geometry volume: same n, s and origin, but offset by half a cell: GV cell
//    (i, j, k) is centred on the LPV cell corner origin + (i, j, k) s. Cells outside [0, n) read as
//    zero (the GPU samples it with a transparent-black border), so the corner plane at index n is
//    never occluding.
#include <engine/util/error.hpp>

#include <glm/glm.hpp>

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
    std::vector<glm::vec4> r, g, b;

    ShGrid() = default;
    ShGrid(int size, float cell, glm::vec3 min_corner) {
        validate_grid(size, cell, "ShGrid");
        n = size;
        cell_size = cell;
        origin = min_corner;
        r.assign(cell_count(), glm::vec4(0.0f));
        g.assign(cell_count(), glm::vec4(0.0f));
        b.assign(cell_count(), glm::vec4(0.0f));
    }

    [[nodiscard]] glm::vec3 cell_centre(glm::ivec3 c) const {
        return origin + (glm::vec3(c) + 0.5f) * cell_size;
    }
    void clear() {
        r.assign(cell_count(), glm::vec4(0.0f));
        g.assign(cell_count(), glm::vec4(0.0f));
        b.assign(cell_count(), glm::vec4(0.0f));
    }
};

struct GvGrid : GridShape {
    std::vector<glm::vec4> blocking;

    GvGrid() = default;
    GvGrid(int size, float cell, glm::vec3 lpv_min_corner) {
        validate_grid(size, cell, "GvGrid");
        n = size;
        cell_size = cell;
        origin = lpv_min_corner;
        blocking.assign(cell_count(), glm::vec4(0.0f));
    }

    [[nodiscard]] glm::vec3 cell_centre(glm::ivec3 c) const {
        return origin + glm::vec3(c) * cell_size;
    }
    // Zero outside the grid, like the GPU's border colour.
    [[nodiscard]] glm::vec4 at(glm::ivec3 c) const {
        return contains(c) ? blocking[index(c)] : glm::vec4(0.0f);
    }
};

}  // namespace lpv
