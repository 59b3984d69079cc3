#include "lpv/cascades.hpp"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <vector>

#include "engine/util/error.hpp"

namespace lpv {

namespace {

float smallest_extent(const eng::scene::Bounds& b) {
    const glm::vec3 size = b.size();
    return std::max(std::min({size.x, size.y, size.z}), 1e-3f);
}

}  // namespace

float auto_cell_size(const eng::scene::Bounds& scene, const eng::scene::Bounds& robust) {
    return std::min(smallest_extent(scene), 1.4f * smallest_extent(robust)) / 8.0f;
}

eng::scene::Bounds robust_bounds(const eng::scene::Scene& scene) {
    if (scene.vertices.empty()) return scene.bounds();
    eng::scene::Bounds b;
    std::vector<float> v(scene.vertices.size());
    for (int a = 0; a < 3; ++a) {
        for (size_t i = 0; i < v.size(); ++i) v[i] = scene.vertices[i].position[a];
        const size_t lo = v.size() * 15 / 100, hi = v.size() - 1 - lo;
        std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(lo), v.end());
        b.min[a] = v[lo];
        std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(hi), v.end());
        b.max[a] = v[hi];
    }
    return b;
}

std::vector<CascadeGrid> place_cascades(glm::vec3 camera, float finest_cell, uint32_t count,
                                        uint32_t grid, const eng::scene::Bounds& scene) {
    if (!(finest_cell > 0.0f) || !std::isfinite(finest_cell)) {
        eng::fail("LPV cell size {} is not usable", finest_cell);
    }
    std::vector<CascadeGrid> out;
    float cell = finest_cell;
    for (uint32_t c = 0; c < count; ++c) {
        CascadeGrid g;
        g.cell_size = cell;
        g.n = grid;
        const float half = 0.5f * cell * float(grid);
        glm::vec3 centre = camera;
        for (int a = 0; a < 3; ++a) {
            const float lo = scene.min[a] + half, hi = scene.max[a] - half;
            centre[a] =
                lo <= hi ? std::clamp(centre[a], lo, hi) : 0.5f * (scene.min[a] + scene.max[a]);
        }
        // Whole cells only: the grid moves in steps of its own cell size.
        g.origin = (glm::floor(centre / cell) - glm::vec3(float(grid / 2))) * cell;
        out.push_back(g);
        cell *= 2.0f;
    }
    return out;
}

RsmView rsm_view(const CascadeGrid& cascade, glm::vec3 light_direction, uint32_t rsm_size,
                 uint32_t supersample, const eng::scene::Bounds& scene) {
    if (rsm_size < 4 || supersample < 1) {
        eng::fail("rsm_view: {} VPLs across at {}x supersampling (needs 4 or more, and 1x or more)",
                  rsm_size, supersample);
    }
    const glm::vec3 l = glm::normalize(light_direction);
    const glm::vec3 up = std::abs(l.y) > 0.99f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    const glm::mat4 view = glm::lookAt(glm::vec3(0.0f), l, up);
    // The footprints of the cascade's cube and of the scene in light space. Their sizes depend
    // only on the light direction, so the VPL density does not change as the camera moves.
    glm::vec3 lo(1e30f), hi(-1e30f), slo(1e30f), shi(-1e30f);
    for (int i = 0; i < 8; ++i) {
        const glm::vec3 corner(i & 1, (i >> 1) & 1, (i >> 2) & 1);
        const glm::vec3 p =
            glm::vec3(view * glm::vec4(cascade.origin + cascade.extent() * corner, 1.0f));
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
        const glm::vec3 q =
            glm::vec3(view * glm::vec4(glm::mix(scene.min, scene.max, corner), 1.0f));
        slo = glm::min(slo, q);
        shi = glm::max(shi, q);
    }
    // The view covers what the cube holds of the scene: where the scene is smaller than the
    // cube (a room, a box inside the finest cascade), the scene's footprint, so that the texels
    // go where the geometry is (the kit's Cornell box, 1 m in a 4 m cascade, gets 4x finer
    // texels: its sunlit patch had been a dozen texels across, and their count moved the
    // indirect light by 2-3 % per 0.5 degree of sun; tests/truth/README.md). Neither side
    // depends on the camera; the centre, that of the footprints' overlap, snaps as below.
    const float cube_side = std::max(hi.x - lo.x, hi.y - lo.y);
    const float scene_side = std::max(shi.x - slo.x, shi.y - slo.y);
    const float side = std::min(cube_side, std::max(scene_side, cascade.cell_size));
    const glm::vec2 olo = glm::max(glm::vec2(lo), glm::vec2(slo));
    const glm::vec2 ohi = glm::min(glm::vec2(hi), glm::vec2(shi));
    const bool overlap = olo.x < ohi.x && olo.y < ohi.y;
    // The view is the footprint and a VPL of margin on each side (for the snap), rsm_size VPLs
    // of `vpl` metres: vpl (rsm_size - 2) = side. Its centre snaps to whole VPLs, so that the
    // VPL grid (and the rendered texels in it) stays where it is in light space as the cascade
    // moves. (Snapping to the footprint's side / rsm_size instead, as this did until
    // 2026-12-21, moved the grid by up to a fifth of a VPL per move of a cell.)
    const float vpl = side / float(rsm_size - 2);
    glm::vec2 centre = overlap ? (olo + ohi) * 0.5f : (glm::vec2(lo) + glm::vec2(hi)) * 0.5f;
    centre = glm::floor(centre / vpl) * vpl;
    const float half = 0.5f * vpl * float(rsm_size);
    // Depth (distance towards the light's travel is -z): from the scene's nearest point to the
    // sun, every caster that can shadow the cube, to the nearer of the cube's and the scene's far
    // ends, with a VPL of margin. Nothing outside the scene is drawn, so a cube reaching beyond
    // it needs no more; and a cube that holds the scene gets the scene's range, so that the
    // cascades holding the whole scene get identical views and share one rendered tile
    // (assign_rsm_tiles).
    const float z_near = -shi.z - vpl;
    const float z_far = std::max(std::min(-lo.z, -slo.z) + vpl, z_near + 2.0f * vpl);
    const glm::mat4 proj = glm::orthoRH_ZO(centre.x - half, centre.x + half, centre.y - half,
                                           centre.y + half, z_near, z_far);
    RsmView v;
    v.view_proj = proj * view;
    v.inv_view_proj = glm::inverse(v.view_proj);
    const float rsm_texel = 2.0f * half / float(rsm_size * supersample);
    v.texel_area = rsm_texel * rsm_texel;
    return v;
}

PropagationBox propagation_box(const CascadeGrid& cascade, const eng::scene::Bounds& scene) {
    const int n = int(cascade.n);
    const auto cell_of = [&](const glm::vec3& p) {
        // In doubles: a far scene's coordinates over a small cell stay exact enough to floor.
        const glm::dvec3 q =
            (glm::dvec3(p) - glm::dvec3(cascade.origin)) / double(cascade.cell_size);
        return glm::clamp(glm::floor(q), glm::dvec3(-2.0), glm::dvec3(double(n) + 1.0));
    };
    PropagationBox box;
    box.first = glm::max(glm::ivec3(cell_of(scene.min)) - 1, glm::ivec3(0));
    box.last = glm::min(glm::ivec3(cell_of(scene.max)) + 1, glm::ivec3(n - 1));
    return box;
}

namespace {

// One tile per distinct view among the first `cascades` cascades: cascade c reads the tile of
// the first cascade e < c with same(e, c), else renders one of its own. For the RSM's tiles, the
// voxelization's and the sky's rows (assign_rsm_tiles, assign_voxel_tiles, assign_sky_tiles).
struct Tiles {
    std::vector<uint32_t> of_cascade;  // the tile each cascade reads
    std::vector<uint32_t> cascade_of;  // per tile, the cascade whose view it renders
};
template <typename Same>
Tiles assign_tiles(const char* what, uint32_t cascades, const Same& same) {
    if (cascades > uint32_t(kMaxCascades)) {
        eng::fail("{}: {} cascades, at most {}", what, cascades, kMaxCascades);
    }
    Tiles t;
    for (uint32_t c = 0; c < cascades; ++c) {
        uint32_t tile = uint32_t(t.cascade_of.size());
        for (uint32_t e = 0; e < c; ++e) {
            if (same(e, c)) {
                tile = t.of_cascade[e];
                break;
            }
        }
        if (tile == t.cascade_of.size()) t.cascade_of.push_back(c);
        t.of_cascade.push_back(tile);
    }
    return t;
}

}  // namespace

uint32_t assign_rsm_tiles(Uniforms& u, uint32_t cascades, bool share) {
    // Bit-identical views render bit-identical tiles (the texel area follows the view).
    const Tiles t = assign_tiles("assign_rsm_tiles", cascades, [&](uint32_t e, uint32_t c) {
        return share && u.cascade[e].rsm_view_proj == u.cascade[c].rsm_view_proj;
    });
    const float tiles = float(t.cascade_of.size());
    for (size_t k = 0; k < t.cascade_of.size(); ++k) u.cascade[k].rsm.z = float(t.cascade_of[k]);
    for (uint32_t c = 0; c < cascades; ++c) {
        u.cascade[c].rsm.y = float(t.of_cascade[c]);
        u.cascade[c].rsm.w = tiles;
    }
    return uint32_t(t.cascade_of.size());
}

namespace {

bool holds_scene(const CascadeGrid& g, const eng::scene::Bounds& scene) {
    return glm::all(glm::greaterThanEqual(scene.min, g.origin)) &&
           glm::all(glm::lessThanEqual(scene.max, g.origin + g.extent()));
}

// The cascade of the finest cells among those that hold the whole scene; -1 if none does.
int finest_holding_scene(const std::vector<CascadeGrid>& cascades,
                         const eng::scene::Bounds& scene) {
    int finest = -1;
    for (size_t c = 0; c < cascades.size(); ++c) {
        if (holds_scene(cascades[c], scene) &&
            (finest < 0 || cascades[c].cell_size < cascades[size_t(finest)].cell_size)) {
            finest = int(c);
        }
    }
    return finest;
}

}  // namespace

std::vector<glm::vec4> voxel_grids(const std::vector<CascadeGrid>& cascades,
                                   const eng::scene::Bounds& scene) {
    std::vector<glm::vec4> grids;
    for (const CascadeGrid& g : cascades) {
        grids.push_back(glm::vec4(g.origin, g.cell_size / float(kVoxelSamples)));
    }
    const int finest = finest_holding_scene(cascades, scene);
    if (finest < 0) return grids;
    const CascadeGrid& g = cascades[size_t(finest)];
    const float pixel = g.cell_size / float(kVoxelSamples);
    // In doubles: a far scene's coordinates over a small pixel stay exact enough to floor.
    const glm::vec3 corner(glm::floor(glm::dvec3(scene.min) / double(pixel)) * double(pixel));
    glm::vec4 shared(corner, pixel);
    if (!glm::all(glm::lessThanEqual(scene.max, corner + g.extent())))
        shared = grids[size_t(finest)];
    for (size_t c = 0; c < cascades.size(); ++c) {
        if (holds_scene(cascades[c], scene) &&
            cascades[c].cell_size <= kMaxSharedVoxelCellRatio * g.cell_size) {
            grids[c] = shared;
        }
    }
    return grids;
}

uint32_t assign_voxel_tiles(Uniforms& u, uint32_t cascades) {
    const Tiles t = assign_tiles("assign_voxel_tiles", cascades, [&](uint32_t e, uint32_t c) {
        return u.cascade[e].voxel_grid == u.cascade[c].voxel_grid;
    });
    for (size_t k = 0; k < t.cascade_of.size(); ++k) u.cascade[k].voxel.y = int(t.cascade_of[k]);
    for (uint32_t c = 0; c < cascades; ++c) {
        u.cascade[c].voxel.x = int(t.of_cascade[c]);
        u.cascade[c].voxel.z = int(t.cascade_of.size());
    }
    return uint32_t(t.cascade_of.size());
}

std::vector<glm::vec3> sky_directions() {
    std::vector<glm::vec3> d;
    const float golden = 3.14159265f * (3.0f - std::sqrt(5.0f));
    for (int i = 0; i < kSkyDirections; ++i) {
        const float y = 1.0f - (float(i) + 0.5f) / float(kSkyDirections);  // cos(zenith)
        const float r = std::sqrt(std::max(0.0f, 1.0f - y * y)), phi = golden * float(i);
        d.push_back(glm::vec3(r * std::cos(phi), y, r * std::sin(phi)));
    }
    return d;
}

SkyUniforms sky_uniforms(const std::vector<CascadeGrid>& cascades, const eng::scene::Bounds& scene,
                         uint32_t grid) {
    if (cascades.size() > size_t(kMaxCascades)) {
        eng::fail("LPV sky light: {} cascades, at most {}", cascades.size(), kMaxCascades);
    }
    SkyUniforms u;
    const glm::vec3 scene_centre = 0.5f * (scene.min + scene.max);
    const float scene_radius = 0.5f * glm::length(scene.max - scene.min);
    // The view of the cascades that hold the whole scene: the scene's sphere, wide enough for
    // the cells within one of the finest of their cells beyond it (the propagation box, what the
    // resolve reads; lpv.sky fills no others), whose centres the view must see.
    const int finest = finest_holding_scene(cascades, scene);
    const float margin =
        finest < 0 ? 0.0f : 2.0f * std::sqrt(3.0f) * cascades[size_t(finest)].cell_size;
    for (size_t c = 0; c < cascades.size(); ++c) {
        glm::vec3 centre = cascades[c].centre();
        float radius = 0.5f * glm::length(cascades[c].extent());
        if (holds_scene(cascades[c], scene)) {
            centre = scene_centre;
            radius = scene_radius + margin;
        }
        u.cascade[c] = glm::vec4(centre, radius);
        // Every occluder between a cell and the sky lies within this distance towards the sky.
        u.reach[c] = glm::vec4(radius + glm::distance(centre, scene_centre) + scene_radius, 0.0f,
                               0.0f, 0.0f);
    }
    const std::vector<glm::vec3> d = sky_directions();
    for (int k = 0; k < kSkyDirections; ++k) {
        u.direction[k] = glm::vec4(d[size_t(k)], 2.0f * 3.14159265f / float(kSkyDirections));
    }
    // About two texels per cell across a view (its width is the cube's diagonal).
    u.dims = glm::uvec4(kSkyDirections, uint32_t(cascades.size()), 2 * grid, grid);
    assign_sky_tiles(u, uint32_t(cascades.size()));
    return u;
}

uint32_t assign_sky_tiles(SkyUniforms& u, uint32_t cascades) {
    const Tiles t = assign_tiles("assign_sky_tiles", cascades, [&](uint32_t e, uint32_t c) {
        return u.cascade[e] == u.cascade[c] && u.reach[e].x == u.reach[c].x;
    });
    for (size_t k = 0; k < t.cascade_of.size(); ++k) u.reach[k].z = float(t.cascade_of[k]);
    for (uint32_t c = 0; c < cascades; ++c) {
        u.reach[c].y = float(t.of_cascade[c]);
        u.reach[c].w = float(t.cascade_of.size());
    }
    return uint32_t(t.cascade_of.size());
}

}  // namespace lpv
