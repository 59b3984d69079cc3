#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
// One propagation iteration, gather form: every cell of every cascade (one dispatch) sums what
// its 6 neighbours send through its faces, writes the result into the next volume and adds it to
// the accumulation. No two threads write the same texel: no atomics.

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(binding = 1, LPV_FORMAT) uniform readonly image3D src_r;
layout(binding = 2, LPV_FORMAT) uniform readonly image3D src_g;
layout(binding = 3, LPV_FORMAT) uniform readonly image3D src_b;
layout(binding = 4, LPV_FORMAT) uniform readonly image3D gv;
layout(binding = 5, LPV_FORMAT) uniform writeonly image3D dst_r;
layout(binding = 6, LPV_FORMAT) uniform writeonly image3D dst_g;
layout(binding = 7, LPV_FORMAT) uniform writeonly image3D dst_b;
layout(binding = 8, LPV_FORMAT) uniform image3D acc_r;
layout(binding = 9, LPV_FORMAT) uniform image3D acc_g;
layout(binding = 10, LPV_FORMAT) uniform image3D acc_b;
layout(push_constant) uniform Push {
    uint first;  // the first iteration starts the accumulation from the injected volume
} push;

vec4 gv_fetch(int c, ivec3 corner) {
    return lpv_inside(corner) ? lpv_gv_value(imageLoad(gv, lpv_texel(c, corner))) : vec4(0.0);
}

// The GV at the centre of the face between dst and its source dst - d: the average of the four
// GV cells (on LPV cell corners) around it.
vec4 gv_at_face(int c, ivec3 dst, int i) {
    int axis = i / 2;
    ivec3 corner = dst;
    corner[axis] += (i % 2 == 0) ? 0 : 1;
    ivec3 a1 = ivec3(0), a2 = ivec3(0);
    a1[(axis + 1) % 3] = 1;
    a2[(axis + 2) % 3] = 1;
    return 0.25 * (gv_fetch(c, corner) + gv_fetch(c, corner + a1) + gv_fetch(c, corner + a2) +
                   gv_fetch(c, corner + a1 + a2));
}

void main() {
    ivec3 t = ivec3(gl_GlobalInvocationID);
    if (t.x >= lpv_n() * lpv_cascades() || t.y >= lpv_n() || t.z >= lpv_n()) return;
    int c = lpv_cascade_of(t);
    ivec3 cell = lpv_cell_of(t);
    bool occlusion = (lpv.dims.w & LPV_FLAG_OCCLUSION) != 0u;
    vec4 sum_r = vec4(0.0), sum_g = vec4(0.0), sum_b = vec4(0.0);
    for (int i = 0; i < LPV_NEIGHBOUR_COUNT; ++i) {
        ivec3 source = cell - neighbour_offset(i);
        if (!lpv_inside(source)) continue;
        ivec3 st = lpv_texel(c, source);
        vec4 face_gv = occlusion ? gv_at_face(c, cell, i) : vec4(0.0);
        ShRgb o = propagate_neighbour(i, imageLoad(src_r, st), imageLoad(src_g, st),
                                      imageLoad(src_b, st), face_gv);
        sum_r += o.r;
        sum_g += o.g;
        sum_b += o.b;
    }
    imageStore(dst_r, t, sum_r);
    imageStore(dst_g, t, sum_g);
    imageStore(dst_b, t, sum_b);
    if (push.first != 0u) {
        imageStore(acc_r, t, imageLoad(src_r, t) + sum_r);
        imageStore(acc_g, t, imageLoad(src_g, t) + sum_g);
        imageStore(acc_b, t, imageLoad(src_b, t) + sum_b);
    } else {
        imageStore(acc_r, t, imageLoad(acc_r, t) + sum_r);
        imageStore(acc_g, t, imageLoad(acc_g, t) + sum_g);
        imageStore(acc_b, t, imageLoad(acc_b, t) + sum_b);
    }
}
