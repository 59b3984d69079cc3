#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
// Scatter without atomics, second half: each cell adds the slots its 6 neighbours wrote for it
// (source = cell - d(i); slot (i, coefficient, source), see scatter_slots.comp) into the next
// volume.

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(binding = 1, std430) readonly buffer Slots { float slots[]; };
layout(binding = 2, std430) writeonly buffer Next { float next[]; };

void main() {
    ivec3 t = ivec3(gl_GlobalInvocationID);
    if (t.x >= lpv_n() * lpv_cascades() || t.y >= lpv_n() || t.z >= lpv_n()) return;
    int c = lpv_cascade_of(t);
    ivec3 cell = lpv_cell_of(t);
    float sum[LPV_CELL_FLOATS];
    for (int k = 0; k < LPV_CELL_FLOATS; ++k) sum[k] = 0.0;
    for (int nb = 0; nb < LPV_NEIGHBOUR_COUNT; ++nb) {
        ivec3 source = cell - neighbour_offset(nb);
        if (!lpv_inside(source)) continue;
        int cells = lpv_n() * lpv_n() * lpv_n() * lpv_cascades();
        int s = nb * LPV_CELL_FLOATS * cells + lpv_index(c, source);
        for (int k = 0; k < LPV_CELL_FLOATS; ++k) sum[k] += slots[s + k * cells];
    }
    int d = lpv_index(c, cell) * LPV_CELL_FLOATS;
    bool kept = lpv_propagates(c, cell);  // nothing outside the propagation box
    for (int k = 0; k < LPV_CELL_FLOATS; ++k) next[d + k] = kept ? sum[k] : 0.0;
}
