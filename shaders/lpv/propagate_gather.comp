#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
// One propagation iteration, gather form: every cell of every cascade (one dispatch) sums what
// its 6 neighbours send through its faces (lpv/propagate.glsl), writes the result into the next
// volume (precompensated) and adds it to the accumulation. No two threads write the same texel:
// no atomics.
// Four volumes per light volume: the R, G, B coefficients and the emitter mask (lpv_math.h).
//
// Active tiles: a workgroup's 8x8x1 cells are a tile, and `lit` holds one flag per tile per
// iteration (layer k: some cell of the tile sent light out of iteration k - 1; layer 0, the
// injected volume: every tile). A tile whose own and 6 face-neighbouring tiles are all dark in the
// sources receives nothing: its accumulation stays as it is, and its next volume is already dark
// unless it held light two iterations ago (the same image), so the tile stops after reading 7
// flags. Light spreads one cell per iteration, so in the early iterations most tiles stop there.
// Exact: the cells it skips would have summed to zero.

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(binding = 1, LPV_FORMAT) uniform readonly image3D src_r;
layout(binding = 2, LPV_FORMAT) uniform readonly image3D src_g;
layout(binding = 3, LPV_FORMAT) uniform readonly image3D src_b;
layout(binding = 4, LPV_FORMAT) uniform readonly image3D src_m;
layout(binding = 5, LPV_FORMAT) uniform readonly image3D gv;
layout(binding = 6, LPV_FORMAT) uniform writeonly image3D dst_r;
layout(binding = 7, LPV_FORMAT) uniform writeonly image3D dst_g;
layout(binding = 8, LPV_FORMAT) uniform writeonly image3D dst_b;
layout(binding = 9, LPV_FORMAT) uniform writeonly image3D dst_m;
layout(binding = 10, LPV_FORMAT) uniform image3D acc_r;
layout(binding = 11, LPV_FORMAT) uniform image3D acc_g;
layout(binding = 12, LPV_FORMAT) uniform image3D acc_b;
layout(binding = 13, LPV_FORMAT) uniform image3D acc_m;
layout(binding = 14, std430) buffer Lit {
    uint lit[];  // (iterations + 1) layers of one flag per tile (workgroup)
};
layout(push_constant) uniform Push {
    uint iteration;  // 0: the sources are the injected volume, which starts the accumulation
    uint last;       // the last iteration: nothing reads its next volume
} push;

// The flag of tile (workgroup) g in layer `layer`.
uint lit_slot(uint layer, uvec3 g) {
    uvec3 n = gl_NumWorkGroups;
    return (layer * n.z + g.z) * n.x * n.y + g.y * n.x + g.x;
}
bool tile_lit(uint layer, ivec3 tile) {
    if (any(lessThan(tile, ivec3(0))) || any(greaterThanEqual(tile, ivec3(gl_NumWorkGroups))))
        return false;
    return lit[lit_slot(layer, uvec3(tile))] != 0u;
}
bool sources_lit(uint layer, ivec3 tile) {
    bool any_lit = tile_lit(layer, tile);
    for (int i = 0; i < LPV_NEIGHBOUR_COUNT; ++i)
        any_lit = any_lit || tile_lit(layer, tile + neighbour_offset(i));
    return any_lit;
}

vec4 gv_load(ivec3 texel) { return imageLoad(gv, texel); }
LpvCell src_load(ivec3 texel) {
    LpvCell s;
    s.r = imageLoad(src_r, texel);
    s.g = imageLoad(src_g, texel);
    s.b = imageLoad(src_b, texel);
    s.m = imageLoad(src_m, texel);
    return s;
}
#define LPV_GATHER
#include "lpv/propagate.glsl"

void main() {
    ivec3 t = ivec3(gl_GlobalInvocationID);
    if (t.x >= lpv_n() * lpv_cascades() || t.y >= lpv_n() || t.z >= lpv_n()) return;
    const uint k = push.iteration;
    const ivec3 tile = ivec3(gl_WorkGroupID);
    if (!sources_lit(k, tile)) {
        // The next volume's image held iteration k - 2's light (undefined before k = 2).
        if (push.last == 0u && (k < 2u || tile_lit(k - 1u, tile))) {
            imageStore(dst_r, t, vec4(0.0));
            imageStore(dst_g, t, vec4(0.0));
            imageStore(dst_b, t, vec4(0.0));
            imageStore(dst_m, t, vec4(0.0));
        }
        return;
    }
    LpvCell sum = gather_cell(lpv_cascade_of(t), lpv_cell_of(t), k != 0u);
    if (!cell_is_dark(sum)) lit[lit_slot(k + 1u, gl_WorkGroupID)] = 1u;  // same value: no race
    if (push.last == 0u) {
        LpvCell next = precompensated(sum, lpv_propagation_mode());
        imageStore(dst_r, t, next.r);
        imageStore(dst_g, t, next.g);
        imageStore(dst_b, t, next.b);
        imageStore(dst_m, t, next.m);
    }
    LpvCell before;
    if (k == 0u) {
        before = src_load(t);
    } else {
        before.r = imageLoad(acc_r, t);
        before.g = imageLoad(acc_g, t);
        before.b = imageLoad(acc_b, t);
        before.m = imageLoad(acc_m, t);
    }
    imageStore(acc_r, t, before.r + sum.r);
    imageStore(acc_g, t, before.g + sum.g);
    imageStore(acc_b, t, before.b + sum.b);
    imageStore(acc_m, t, before.m + sum.m);
}
