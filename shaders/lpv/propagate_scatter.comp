#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_atomic_float : enable
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
// One propagation iteration, scatter form: every source cell (one dispatch over all cascades)
// adds what it sends through its 6 neighbours' faces into them with atomics (float atomics, or
// fixed point with INTEGER_ATOMICS where the device has no float atomics), and adds itself to
// the accumulation (its own cell: no atomics).
// Each workgroup is one tile of the iteration's list of lit tiles (propagate_tiles.comp's scatter
// build, lpv/tiles.glsl), dispatched indirectly: dark tiles send nothing and add nothing. A
// source that sends light into a cell flags that cell's tile for the next iteration; where it
// sends nothing (behind its light, or through a covered face) it makes no atomics.

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(binding = 1, LPV_FORMAT) uniform readonly image3D gv;
#ifdef INTEGER_ATOMICS
layout(binding = 2, std430) readonly buffer Cur { int cur[]; };
layout(binding = 3, std430) buffer Next { int next[]; };
#else
layout(binding = 2, std430) readonly buffer Cur { float cur[]; };
layout(binding = 3, std430) buffer Next { float next[]; };
#endif
layout(binding = 4, std430) buffer Acc { float acc[]; };
layout(binding = 5, std430) buffer Lit { uint lit[]; };
layout(binding = 6, std430) readonly buffer Tiles { uint tiles[]; };
layout(binding = 7, std430) readonly buffer Dispatch { uvec4 dispatch[]; };  // w: list length
layout(push_constant) uniform Push {
    uint iteration;
} push;

float load(int at) {
#ifdef INTEGER_ATOMICS
    return float(cur[at]) / lpv.params.w;
#else
    return cur[at];
#endif
}

void add(int at, float v) {
#ifdef INTEGER_ATOMICS
    atomicAdd(next[at], int(round(v * lpv.params.w)));
#else
    atomicAdd(next[at], v);
#endif
}

vec4 gv_load(ivec3 texel) { return imageLoad(gv, texel); }
#include "lpv/propagate.glsl"
#define LPV_TILE_LIST
#include "lpv/tiles.glsl"

void main() {
    uvec3 tile;
    ivec3 t;
    if (!lpv_listed_texel(dispatch[push.iteration].w, tile, t)) return;
    int c = lpv_cascade_of(t);
    ivec3 cell = lpv_cell_of(t);
    int i = lpv_index(c, cell) * LPV_CELL_FLOATS;
    LpvCell s;
    for (int k = 0; k < 4; ++k) {
        s.r[k] = load(i + k);
        s.g[k] = load(i + 4 + k);
        s.b[k] = load(i + 8 + k);
        s.m[k] = load(i + 12 + k);
    }
    for (int k = 0; k < LPV_CELL_FLOATS; ++k) acc[i + k] += load(i + k);
    if (cell_is_dark(s)) return;
    bool occlusion = (lpv.dims.w & LPV_FLAG_OCCLUSION) != 0u;
    CellFaces k = cell_faces(c, cell, occlusion);
    // The cascade's propagation box, read once (lpv_propagates).
    ivec3 box_min = lpv.cascade[c].box_min.xyz, box_max = lpv.cascade[c].box_max.xyz;
    for (int nb = 0; nb < LPV_NEIGHBOUR_COUNT; ++nb) {
        ivec3 dst = cell + neighbour_offset(nb);
        if (!lpv_box_holds(box_min, box_max, dst)) continue;
        LpvCell o = scatter_to(k, nb, s);
        if (cell_is_dark(o)) continue;
        lit[lit_slot(push.iteration + 1u, lpv_tile_of_texel(lpv_texel(c, dst)))] = 1u;
        int d = lpv_index(c, dst) * LPV_CELL_FLOATS;
        for (int q = 0; q < 4; ++q) {
            add(d + q, o.r[q]);
            add(d + 4 + q, o.g[q]);
            add(d + 8 + q, o.b[q]);
            add(d + 12 + q, o.m[q]);
        }
    }
}
