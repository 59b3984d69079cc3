#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
// One propagation iteration, gather form: every cell of every cascade (one dispatch, of the
// active tiles) sums what its 6 neighbours send through its faces (lpv/propagate.glsl), writes the result into the next
// volume (precompensated) and adds it to the accumulation. No two threads write the same texel:
// no atomics.
// Four volumes per light volume: the R, G, B coefficients and the emitter mask (lpv_math.h).
//
// Each workgroup is one tile of the iteration's list of active tiles (propagate_tiles.comp,
// lpv/tiles.glsl), dispatched indirectly: tiles whose sources are all dark are not run at all.
// The first iteration is a build of its own (LPV_FIRST_ITERATION): its sources, the injected
// volume, are not precompensated, and it starts the accumulation from them; the other builds
// need neither (llvmpipe would run both sides of a branch on the iteration).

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
    uint lit[];  // (iterations + 1) layers of one flag per tile
};
layout(binding = 15, std430) readonly buffer Tiles {
    uint tiles[];  // this iteration's active tiles
};
layout(binding = 16, std430) readonly buffer Dispatch {
    uvec4 dispatch[];  // per iteration: its indirect dispatch, w: the list's length
};
layout(push_constant) uniform Push {
    uint iteration;
    uint last;  // the last iteration: nothing reads its next volume
} push;

#define LPV_TILE_LIST
#include "lpv/tiles.glsl"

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
    uvec3 tile;
    ivec3 t;
    if (!lpv_listed_texel(dispatch[push.iteration].w, tile, t)) return;
#ifdef LPV_FIRST_ITERATION
    const bool first = true;
#else
    const bool first = false;
#endif
    LpvCell sum = gather_cell(lpv_cascade_of(t), lpv_cell_of(t), !first);
    if (!cell_is_dark(sum)) lit[lit_slot(push.iteration + 1u, tile)] = 1u;  // same value: no race
    if (push.last == 0u) {
        LpvCell next = precompensated(sum, lpv_propagation_mode());
        imageStore(dst_r, t, next.r);
        imageStore(dst_g, t, next.g);
        imageStore(dst_b, t, next.b);
        imageStore(dst_m, t, next.m);
    }
    LpvCell before;
    if (first) {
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
