#include "lpv/cpu_reference.hpp"

#include <engine/util/error.hpp>

#include <algorithm>
#include <cmath>

namespace lpv {

namespace {

// Integer cell of a continuous grid coordinate, or false when outside [0, n) or not finite.
// Compares in float before converting, so NaN and huge values never reach the int conversion.
bool cell_of(glm::vec3 u, int n, glm::ivec3& cell) {
    const float limit = static_cast<float>(n);
    for (int a = 0; a < 3; ++a)
        if (!(u[a] >= 0.0f && u[a] < limit)) return false;
    cell = glm::min(glm::ivec3(glm::floor(u)), glm::ivec3(n - 1));
    return true;
}

void check_same_shape(const ShGrid& src, const GvGrid& gv, const char* what) {
    if (!src.same_shape(gv))
        eng::fail(
            "{}: the geometry volume ({}^3 cells of {} at ({}, {}, {})) must have the light "
            "volume's shape ({}^3 cells of {} at ({}, {}, {})); build it with the same n, cell "
            "size and origin",
            what, gv.n, gv.cell_size, gv.origin.x, gv.origin.y, gv.origin.z, src.n, src.cell_size,
            src.origin.x, src.origin.y, src.origin.z);
}

void reset_like(const ShGrid& src, ShGrid& dst, const char* what) {
    // Clearing dst first would wipe the source: a step always writes another volume (ping-pong).
    if (&src == &dst) eng::fail("{}: src and dst are the same grid; pass a separate output", what);
    if (!dst.same_shape(src) || dst.r.size() != src.cell_count()) {
        dst = ShGrid(src.n, src.cell_size, src.origin);
    } else {
        dst.clear();
    }
}

void add(ShGrid& grid, std::size_t index, const ShRgb& v) {
    grid.r[index] += v.r;
    grid.g[index] += v.g;
    grid.b[index] += v.b;
}

void accumulate(ShGrid& into, const ShGrid& from) {
    for (std::size_t c = 0; c < into.cell_count(); ++c) {
        into.r[c] += from.r[c];
        into.g[c] += from.g[c];
        into.b[c] += from.b[c];
    }
}

}  // namespace

void inject_vpls(ShGrid& grid, std::span<const Vpl> vpls) {
    for (const Vpl& vpl : vpls) {
        const glm::vec3 shifted = vpl.position + 0.5f * grid.cell_size * vpl.normal;
        glm::ivec3 cell;
        if (!cell_of((shifted - grid.origin) / grid.cell_size, grid.n, cell)) continue;
        const std::size_t c = grid.index(cell);
        grid.r[c] += shared::vpl_coeffs(vpl.normal, vpl.flux.r);
        grid.g[c] += shared::vpl_coeffs(vpl.normal, vpl.flux.g);
        grid.b[c] += shared::vpl_coeffs(vpl.normal, vpl.flux.b);
    }
}

void inject_geometry(GvGrid& gv, std::span<const Surfel> surfels) {
    // The maximum starts from "empty", not from zero: max(0, c) would clamp away the negative
    // (directional) coefficients of the first surfel and make every blocker isotropic.
    std::vector<bool> occupied(gv.blocking.size(), false);
    for (size_t i = 0; i < gv.blocking.size(); ++i) {
        occupied[i] = gv.blocking[i] != glm::vec4(0.0f);
    }
    for (const Surfel& surfel : surfels) {
        // GV centres sit on integer coordinates, so rounding picks the nearest centre.
        glm::ivec3 cell;
        if (!cell_of((surfel.position - gv.origin) / gv.cell_size + 0.5f, gv.n, cell)) continue;
        const size_t index = gv.index(cell);
        const glm::vec4 b = shared::blocking_coeffs(surfel.normal, surfel.area, gv.cell_size);
        gv.blocking[index] = occupied[index] ? glm::max(gv.blocking[index], b) : b;
        occupied[index] = true;
    }
}

glm::vec4 gv_at_face(const GvGrid& gv, glm::ivec3 dst, int neighbour) {
    // In GV index space the face centre is dst + 0.5 - 0.5 d: on d's axis it is a GV plane (dst
    // for +d, dst + 1 for -d), on the two others it lies halfway between dst and dst + 1.
    const int axis = neighbour / 2;
    const int a1 = (axis + 1) % 3;
    const int a2 = (axis + 2) % 3;
    glm::ivec3 corner = dst;
    corner[axis] += (neighbour % 2 == 0) ? 0 : 1;
    glm::vec4 sum(0.0f);
    for (int o1 = 0; o1 < 2; ++o1) {
        for (int o2 = 0; o2 < 2; ++o2) {
            glm::ivec3 c = corner;
            c[a1] += o1;
            c[a2] += o2;
            sum += gv.at(c);
        }
    }
    return 0.25f * sum;
}

void propagate_step(const ShGrid& src, const GvGrid& gv, ShGrid& dst) {
    check_same_shape(src, gv, "propagate_step");
    reset_like(src, dst, "propagate_step");
    const int n = src.n;
    for (int k = 0; k < n; ++k) {
        for (int j = 0; j < n; ++j) {
            for (int i = 0; i < n; ++i) {
                const glm::ivec3 cell(i, j, k);
                ShRgb sum{glm::vec4(0.0f), glm::vec4(0.0f), glm::vec4(0.0f)};
                for (int nb = 0; nb < shared::LPV_NEIGHBOUR_COUNT; ++nb) {
                    const glm::ivec3 source = cell - shared::neighbour_offset(nb);
                    if (!src.contains(source)) continue;
                    const std::size_t s = src.index(source);
                    const ShRgb in = shared::propagate_neighbour(nb, src.r[s], src.g[s], src.b[s],
                                                                 gv_at_face(gv, cell, nb));
                    sum.r += in.r;
                    sum.g += in.g;
                    sum.b += in.b;
                }
                add(dst, dst.index(cell), sum);
            }
        }
    }
}

void propagate_step_scatter(const ShGrid& src, const GvGrid& gv, ShGrid& dst) {
    check_same_shape(src, gv, "propagate_step_scatter");
    reset_like(src, dst, "propagate_step_scatter");
    const int n = src.n;
    for (int k = 0; k < n; ++k) {
        for (int j = 0; j < n; ++j) {
            for (int i = 0; i < n; ++i) {
                const glm::ivec3 source(i, j, k);
                const std::size_t s = src.index(source);
                for (int nb = 0; nb < shared::LPV_NEIGHBOUR_COUNT; ++nb) {
                    const glm::ivec3 cell = source + shared::neighbour_offset(nb);
                    if (!src.contains(cell)) continue;
                    add(dst, dst.index(cell),
                        shared::propagate_neighbour(nb, src.r[s], src.g[s], src.b[s],
                                                    gv_at_face(gv, cell, nb)));
                }
            }
        }
    }
}

ShGrid propagate(const ShGrid& injected, const GvGrid& gv, int iterations, bool occlusion,
                 PropagationForm form) {
    if (iterations < 0) eng::fail("propagate: iterations = {} must be >= 0", iterations);
    // Without occlusion the GV is not read, so any GV (even an empty GvGrid{}) will do.
    if (occlusion) check_same_shape(injected, gv, "propagate");
    const GvGrid open =
        occlusion ? GvGrid() : GvGrid(injected.n, injected.cell_size, injected.origin);
    const GvGrid& used = occlusion ? gv : open;

    ShGrid accum = injected;
    ShGrid previous = injected;
    ShGrid next;
    for (int it = 0; it < iterations; ++it) {
        if (form == PropagationForm::gather) {
            propagate_step(previous, used, next);
        } else {
            propagate_step_scatter(previous, used, next);
        }
        accumulate(accum, next);
        std::swap(previous, next);
    }
    return accum;
}

glm::vec3 total_flux(const ShGrid& grid) {
    double r = 0.0, g = 0.0, b = 0.0;
    for (std::size_t c = 0; c < grid.cell_count(); ++c) {
        r += grid.r[c].x;
        g += grid.g[c].x;
        b += grid.b[c].x;
    }
    const double k = shared::LPV_DC_TO_FLUX;
    return glm::vec3(static_cast<float>(k * r), static_cast<float>(k * g),
                     static_cast<float>(k * b));
}

ShRgb sample_trilinear(const ShGrid& grid, glm::vec3 world_pos) {
    // Continuous cell-centred coordinate: cell centre i sits at i.
    const float last = static_cast<float>(grid.n - 1);
    glm::vec3 u = (world_pos - grid.origin) / grid.cell_size - 0.5f;
    u = glm::clamp(u, glm::vec3(0.0f), glm::vec3(last));
    const glm::ivec3 i0 = glm::min(glm::ivec3(glm::floor(u)), glm::ivec3(grid.n - 1));
    const glm::ivec3 i1 = glm::min(i0 + 1, glm::ivec3(grid.n - 1));
    const glm::vec3 t = u - glm::vec3(i0);

    ShRgb out{glm::vec4(0.0f), glm::vec4(0.0f), glm::vec4(0.0f)};
    for (int corner = 0; corner < 8; ++corner) {
        const glm::bvec3 hi((corner & 1) != 0, (corner & 2) != 0, (corner & 4) != 0);
        const glm::ivec3 c(hi.x ? i1.x : i0.x, hi.y ? i1.y : i0.y, hi.z ? i1.z : i0.z);
        const float w =
            (hi.x ? t.x : 1.0f - t.x) * (hi.y ? t.y : 1.0f - t.y) * (hi.z ? t.z : 1.0f - t.z);
        const std::size_t idx = grid.index(c);
        out.r += w * grid.r[idx];
        out.g += w * grid.g[idx];
        out.b += w * grid.b[idx];
    }
    return out;
}

float irradiance(const glm::vec4& c, const glm::vec3& n) {
    return shared::irradiance(c, n);
}

glm::vec3 irradiance(const ShRgb& c, const glm::vec3& n) {
    return glm::vec3(shared::irradiance(c.r, n), shared::irradiance(c.g, n),
                     shared::irradiance(c.b, n));
}

}  // namespace lpv
