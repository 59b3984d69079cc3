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
    dst.box_min = src.box_min;
    dst.box_max = src.box_max;
}

LpvCell cell_at(const ShGrid& grid, std::size_t index) {
    return {grid.r[index], grid.g[index], grid.b[index], grid.m[index]};
}

void add(ShGrid& grid, std::size_t index, const LpvCell& v) {
    grid.r[index] += v.r;
    grid.g[index] += v.g;
    grid.b[index] += v.b;
    grid.m[index] += v.m;
}

void accumulate(ShGrid& into, const ShGrid& from) {
    for (std::size_t c = 0; c < into.cell_count(); ++c) add(into, c, cell_at(from, c));
}

// Nothing to propagate (the GPU's cell_is_dark): sparse test volumes skip most of their cells.
bool dark(const LpvCell& c) {
    const glm::vec4 zero(0.0f);
    return c.r == zero && c.g == zero && c.b == zero;
}

void add_scaled(LpvCell& into, const LpvCell& c, float w) {
    into.r += w * c.r;
    into.g += w * c.g;
    into.b += w * c.b;
    into.m += w * c.m;
}

}  // namespace

void inject_vpls(ShGrid& grid, std::span<const Vpl> vpls) {
    for (const Vpl& vpl : vpls) {
        const glm::vec3 shifted = vpl.position + 0.5f * grid.cell_size * vpl.normal;
        glm::ivec3 cell;
        if (!cell_of((shifted - grid.origin) / grid.cell_size, grid.n, cell)) continue;
        const std::size_t c = grid.index(cell);
        // Per unit of the cell's cross-section (lpv_math.h, conventions).
        const glm::vec3 flux = vpl.flux / (grid.cell_size * grid.cell_size);
        grid.r[c] += shared::vpl_coeffs(vpl.normal, flux.r);
        grid.g[c] += shared::vpl_coeffs(vpl.normal, flux.g);
        grid.b[c] += shared::vpl_coeffs(vpl.normal, flux.b);
        grid.m[c] += shared::vpl_mask(vpl.normal, shared::luminance_of(flux));
    }
}

std::vector<RsmTexel> merge_rsm_block(std::span<const RsmTexel> texels, glm::vec3 origin, float s,
                                      int n, int slots, glm::vec3 to_sun) {
    if (slots < 1) eng::fail("merge_rsm_block: {} slots (needs 1 or more)", slots);
    // The grazing texels' weights, and the block's rescale that keeps its flux per channel.
    glm::vec3 total(0.0f), weighted(0.0f), total_tr(0.0f), weighted_tr(0.0f);
    for (const RsmTexel& t : texels) {
        const float g = shared::rsm_grazing_weight(t.vpl.normal, to_sun);
        total += t.vpl.flux;
        weighted += g * t.vpl.flux;
        total_tr += t.transmitted;
        weighted_tr += g * t.transmitted;
    }
    const glm::vec3 rescale = shared::rsm_grazing_rescale(total, weighted);
    const glm::vec3 rescale_tr = shared::rsm_grazing_rescale(total_tr, weighted_tr);
    const auto key = [&](const RsmTexel& t) {
        return shared::vpl_cell_key(shared::vpl_target(t.vpl.position, t.vpl.normal, s), origin, s,
                                    n);
    };
    // The shader's scans, in the same order: the block's keys ascending, one slot each while
    // the cell's texels carry light, the last slot taking every key from its own on.
    std::vector<int> keys;
    for (const RsmTexel& t : texels) keys.push_back(key(t));
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    std::vector<RsmTexel> out;
    for (size_t k = 0; k < keys.size() && int(out.size()) < slots; ++k) {
        const bool last = int(out.size()) == slots - 1;
        RsmTexel sum{{glm::vec3(0.0f), glm::vec3(0.0f), glm::vec3(0.0f)}};
        glm::vec3 target(0.0f);
        float weight = 0.0f;
        for (const RsmTexel& t : texels) {
            const int tk = key(t);
            if (!(tk == keys[k] || (last && tk > keys[k]))) continue;
            const float g = shared::rsm_grazing_weight(t.vpl.normal, to_sun);
            const glm::vec3 flux = g * rescale * t.vpl.flux;
            const glm::vec3 transmitted = g * rescale_tr * t.transmitted;
            const float w = shared::luminance_of(flux + transmitted);
            if (!(w > 0.0f)) continue;
            sum.vpl.flux += flux;
            sum.transmitted += transmitted;
            sum.vpl.normal += w * t.vpl.normal;
            target += w * shared::vpl_target(t.vpl.position, t.vpl.normal, s);
            weight += w;
        }
        if (!(weight > 0.0f)) continue;
        sum.vpl.normal /= weight;
        sum.vpl.position = shared::merged_vpl_position(
            target / weight, sum.vpl.normal, shared::vpl_key_corner(keys[k], origin, s, n), s);
        out.push_back(sum);
        if (last) break;
    }
    return out;
}

void inject_geometry(GvGrid& gv, std::span<const Surfel> surfels) {
    std::vector<glm::vec4> sum(gv.coverage.size(), glm::vec4(0.0f)), at(sum);
    for (const Surfel& surfel : surfels) {
        const glm::vec3 u = (surfel.position - gv.origin) / gv.cell_size;
        glm::ivec3 inside;
        // Finite and near the grid (the faces at index n may be rounded to; they are dropped).
        if (!cell_of(u + 0.5f, gv.n + 1, inside)) continue;
        const glm::vec3 c = shared::surfel_coverage(surfel.normal, surfel.area, gv.cell_size);
        for (int a = 0; a < 3; ++a) {
            const glm::ivec3 t = shared::face_texel(u, a);
            if (!gv.contains(t)) continue;
            sum[gv.index(t)][a] += c[a];
            at[gv.index(t)][a] += c[a] * shared::face_offset(u, a);
        }
    }
    if (gv.offset.size() != gv.coverage.size())
        gv.offset.assign(gv.coverage.size(), glm::vec4(0.0f));
    for (size_t i = 0; i < sum.size(); ++i) {
        for (int a = 0; a < 3; ++a) {
            if (!(sum[i][a] > gv.coverage[i][a])) continue;
            gv.coverage[i][a] = std::min(sum[i][a], 1.0f);
            gv.offset[i][a] = at[i][a] / sum[i][a];
        }
    }
}

float face_visibility(const GvGrid& gv, glm::ivec3 dst, int neighbour) {
    // The face of dst towards its source: its lower face on d's axis when the source lies below
    // (d = +e_a), the lower face of dst + e_a (its upper face) when it lies above.
    const int axis = neighbour / 2;
    glm::ivec3 t = dst;
    if (neighbour % 2 == 1) t[axis] += 1;
    return shared::gv_visibility(gv.at(t)[axis]);
}

void propagate_step(const ShGrid& src, const GvGrid& gv, ShGrid& dst, PropagationMode mode) {
    check_same_shape(src, gv, "propagate_step");
    reset_like(src, dst, "propagate_step");
    const int n = src.n;
    for (int k = 0; k < n; ++k) {
        for (int j = 0; j < n; ++j) {
            for (int i = 0; i < n; ++i) {
                const glm::ivec3 cell(i, j, k);
                if (!src.propagates(cell)) continue;
                LpvCell sum{};
                for (int nb = 0; nb < shared::LPV_NEIGHBOUR_COUNT; ++nb) {
                    const glm::ivec3 source = cell - shared::neighbour_offset(nb);
                    if (!src.propagates(source)) continue;
                    const LpvCell s = cell_at(src, src.index(source));
                    if (dark(s)) continue;
                    add_scaled(sum,
                               shared::propagate_neighbour(nb, s, face_visibility(gv, cell, nb),
                                                           int(mode)),
                               1.0f);
                }
                add(dst, dst.index(cell), sum);
            }
        }
    }
}

void propagate_step_scatter(const ShGrid& src, const GvGrid& gv, ShGrid& dst,
                            PropagationMode mode) {
    check_same_shape(src, gv, "propagate_step_scatter");
    reset_like(src, dst, "propagate_step_scatter");
    const int n = src.n;
    for (int k = 0; k < n; ++k) {
        for (int j = 0; j < n; ++j) {
            for (int i = 0; i < n; ++i) {
                const glm::ivec3 source(i, j, k);
                const LpvCell s = cell_at(src, src.index(source));
                if (dark(s)) continue;
                for (int nb = 0; nb < shared::LPV_NEIGHBOUR_COUNT; ++nb) {
                    const glm::ivec3 cell = source + shared::neighbour_offset(nb);
                    if (!src.propagates(cell)) continue;
                    add(dst, dst.index(cell),
                        shared::propagate_neighbour(nb, s, face_visibility(gv, cell, nb),
                                                    int(mode)));
                }
            }
        }
    }
}

ShGrid propagate(const ShGrid& injected, const GvGrid& gv, int iterations, bool occlusion,
                 PropagationForm form, PropagationMode mode) {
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
            propagate_step(previous, used, next, mode);
        } else {
            propagate_step_scatter(previous, used, next, mode);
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
    const double k = shared::LPV_DC_TO_FLUX * double(grid.cell_size) * double(grid.cell_size);
    return glm::vec3(static_cast<float>(k * r), static_cast<float>(k * g),
                     static_cast<float>(k * b));
}

LpvCell sample_trilinear(const ShGrid& grid, glm::vec3 world_pos) {
    // Continuous cell-centred coordinate: cell centre i sits at i.
    const float last = static_cast<float>(grid.n - 1);
    glm::vec3 u = (world_pos - grid.origin) / grid.cell_size - 0.5f;
    u = glm::clamp(u, glm::vec3(0.0f), glm::vec3(last));
    const glm::ivec3 i0 = glm::min(glm::ivec3(glm::floor(u)), glm::ivec3(grid.n - 1));
    const glm::ivec3 i1 = glm::min(i0 + 1, glm::ivec3(grid.n - 1));
    const glm::vec3 t = u - glm::vec3(i0);

    LpvCell out{};
    for (int corner = 0; corner < 8; ++corner) {
        const glm::bvec3 hi((corner & 1) != 0, (corner & 2) != 0, (corner & 4) != 0);
        const glm::ivec3 c(hi.x ? i1.x : i0.x, hi.y ? i1.y : i0.y, hi.z ? i1.z : i0.z);
        const float w =
            (hi.x ? t.x : 1.0f - t.x) * (hi.y ? t.y : 1.0f - t.y) * (hi.z ? t.z : 1.0f - t.z);
        add_scaled(out, cell_at(grid, grid.index(c)), w);
    }
    return out;
}

float irradiance(const glm::vec4& c, const glm::vec3& n) {
    return shared::irradiance(c, n);
}

glm::vec3 irradiance(const LpvCell& c, const glm::vec3& n) {
    return shared::cell_irradiance(c, n, false);
}

glm::vec3 resolve(const ShGrid& grid, const GvGrid& gv, glm::vec3 p, glm::vec3 n, bool mask) {
    if (grid.n < 2) eng::fail("resolve: the grid needs at least 2 cells per axis");
    const bool occlusion = !gv.coverage.empty();
    if (occlusion) check_same_shape(grid, gv, "resolve");
    const float s = grid.cell_size;
    const shared::ResolveBlock block = shared::resolve_block(p, n, grid.origin, s, grid.n);
    glm::vec3 coverage(0.0f), offset(0.0f);
    if (occlusion) {
        const glm::ivec3 faces(shared::resolve_face_cell(block));
        coverage = glm::vec3(gv.at(faces));
        offset = glm::vec3(gv.offset_at(faces));
    }
    // A texture coordinate in texels: trilinear filtering around it, clamped to the edge.
    const glm::vec3 u = shared::resolve_block_coordinate(block, coverage, offset) - glm::vec3(0.5f);
    const glm::ivec3 i0 = glm::min(glm::ivec3(glm::floor(u)), glm::ivec3(grid.n - 2));
    const glm::vec3 t = u - glm::vec3(i0);
    LpvCell sum{};
    for (int k = 0; k < 8; ++k) {
        const glm::ivec3 o(k & 1, (k >> 1) & 1, (k >> 2) & 1);
        const glm::vec3 f = glm::mix(glm::vec3(1.0f) - t, t, glm::vec3(o));
        add_scaled(sum, cell_at(grid, grid.index(i0 + o)), f.x * f.y * f.z);
    }
    return shared::cell_irradiance(sum, n, mask);
}

}  // namespace lpv
