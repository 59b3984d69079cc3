#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
// One propagation iteration, gather form: every cell of every cascade (one dispatch) sums what
// its 6 neighbours send through its faces (lpv/propagate.glsl), writes the result into the next
// volume (precompensated) and adds it to the accumulation. No two threads write the same texel:
// no atomics.
// Four volumes per light volume: the R, G, B coefficients and the emitter mask (lpv_math.h).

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
layout(push_constant) uniform Push {
    uint first;  // the first iteration starts the accumulation from the injected volume
} push;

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
    LpvCell sum = gather_cell(lpv_cascade_of(t), lpv_cell_of(t), push.first == 0u);
    LpvCell next = precompensated(sum, lpv_propagation_mode());
    imageStore(dst_r, t, next.r);
    imageStore(dst_g, t, next.g);
    imageStore(dst_b, t, next.b);
    imageStore(dst_m, t, next.m);
    LpvCell before;
    if (push.first != 0u) {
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
