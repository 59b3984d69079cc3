#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_atomic_float : enable
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
// One propagation iteration, scatter form: every source cell (one dispatch over all cascades)
// adds what it sends through its 6 neighbours' faces into them with atomics (float atomics, or
// fixed point with INTEGER_ATOMICS where the device has no float atomics), and adds itself to
// the accumulation (its own cell: no atomics).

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

void main() {
    ivec3 t = ivec3(gl_GlobalInvocationID);
    if (t.x >= lpv_n() * lpv_cascades() || t.y >= lpv_n() || t.z >= lpv_n()) return;
    int c = lpv_cascade_of(t);
    ivec3 cell = lpv_cell_of(t);
    int i = lpv_index(c, cell) * 12;
    vec4 r, g, b;
    for (int k = 0; k < 4; ++k) {
        r[k] = load(i + k);
        g[k] = load(i + 4 + k);
        b[k] = load(i + 8 + k);
        acc[i + k] += r[k];
        acc[i + 4 + k] += g[k];
        acc[i + 8 + k] += b[k];
    }
    if (all(equal(r, vec4(0.0))) && all(equal(g, vec4(0.0))) && all(equal(b, vec4(0.0)))) return;
    bool occlusion = (lpv.dims.w & LPV_FLAG_OCCLUSION) != 0u;
    CellCorners k = cell_corners(c, cell, occlusion);
    for (int nb = 0; nb < LPV_NEIGHBOUR_COUNT; ++nb) {
        ivec3 dst = cell + neighbour_offset(nb);
        if (!lpv_inside(dst)) continue;
        ShRgb o = scatter_to(k, nb, r, g, b);
        int d = lpv_index(c, dst) * 12;
        for (int q = 0; q < 4; ++q) {
            add(d + q, o.r[q]);
            add(d + 4 + q, o.g[q]);
            add(d + 8 + q, o.b[q]);
        }
    }
}
