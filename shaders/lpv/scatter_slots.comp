#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
// One propagation iteration, scatter form without atomics (Settings::scatter_slots): every
// source cell writes what it sends to each of its 6 neighbours into a slot of its own
// (neighbour, coefficient, cell), which no other source writes; lpv/scatter_sum.comp then adds
// the 6 slots addressed to each cell. Slots are laid out coefficient-major, cell fastest, so that
// neighbouring threads write neighbouring floats. Like propagate_scatter.comp it adds the source to the
// accumulation (its own cell).

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(binding = 1, LPV_FORMAT) uniform readonly image3D gv;
layout(binding = 2, std430) readonly buffer Cur { float cur[]; };
layout(binding = 3, std430) writeonly buffer Slots { float slots[]; };
layout(binding = 4, std430) buffer Acc { float acc[]; };

vec4 gv_load(ivec3 texel) { return imageLoad(gv, texel); }
#include "lpv/propagate.glsl"

void main() {
    ivec3 t = ivec3(gl_GlobalInvocationID);
    if (t.x >= lpv_n() * lpv_cascades() || t.y >= lpv_n() || t.z >= lpv_n()) return;
    int c = lpv_cascade_of(t);
    ivec3 cell = lpv_cell_of(t);
    int cell_index = lpv_index(c, cell);
    int i = cell_index * LPV_CELL_FLOATS;
    LpvCell s;
    for (int k = 0; k < 4; ++k) {
        s.r[k] = cur[i + k];
        s.g[k] = cur[i + 4 + k];
        s.b[k] = cur[i + 8 + k];
        s.m[k] = cur[i + 12 + k];
    }
    for (int k = 0; k < LPV_CELL_FLOATS; ++k) acc[i + k] += cur[i + k];
    bool empty = cell_is_dark(s);
    bool occlusion = (lpv.dims.w & LPV_FLAG_OCCLUSION) != 0u;
    CellFaces corners = cell_faces(c, cell, occlusion && !empty);
    for (int nb = 0; nb < LPV_NEIGHBOUR_COUNT; ++nb) {
        if (!lpv_inside(cell + neighbour_offset(nb))) continue;  // nobody reads that slot
        LpvCell o;
        if (empty) {
            o.r = o.g = o.b = o.m = vec4(0.0);
        } else {
            o = scatter_to(corners, nb, s);
        }
        int cells = lpv_n() * lpv_n() * lpv_n() * lpv_cascades();
        int at = nb * LPV_CELL_FLOATS * cells + cell_index;
        for (int k = 0; k < 4; ++k) {
            slots[at + k * cells] = o.r[k];
            slots[at + (4 + k) * cells] = o.g[k];
            slots[at + (8 + k) * cells] = o.b[k];
            slots[at + (12 + k) * cells] = o.m[k];
        }
    }
}
