#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
// One propagation iteration, graphics gather form ("GS" in the paper): every fragment of the
// layered full-screen pass is one cell (pixel = texel.xy, layer = texel.z) and sums what its 6
// neighbours send through its faces (lpv/propagate.glsl: the maths of propagate_gather.comp).
// Targets 0-3: the next volume's R, G, B and mask (overwritten); 4-7: the accumulation, blended
// additively (the first iteration clears it and writes injected + step: a build of its own,
// LPV_FIRST_ITERATION, like propagate_gather.comp's, since llvmpipe runs both sides of a branch).

layout(binding = 1) uniform sampler3D src_r;
layout(binding = 2) uniform sampler3D src_g;
layout(binding = 3) uniform sampler3D src_b;
layout(binding = 4) uniform sampler3D src_m;
layout(binding = 5) uniform sampler3D gv;

layout(location = 0) in flat int g_layer;
layout(location = 0) out vec4 dst_r;
layout(location = 1) out vec4 dst_g;
layout(location = 2) out vec4 dst_b;
layout(location = 3) out vec4 dst_m;
layout(location = 4) out vec4 acc_r;
layout(location = 5) out vec4 acc_g;
layout(location = 6) out vec4 acc_b;
layout(location = 7) out vec4 acc_m;

vec4 gv_load(ivec3 texel) { return texelFetch(gv, texel, 0); }
LpvCell src_load(ivec3 texel) {
    LpvCell s;
    s.r = texelFetch(src_r, texel, 0);
    s.g = texelFetch(src_g, texel, 0);
    s.b = texelFetch(src_b, texel, 0);
    s.m = texelFetch(src_m, texel, 0);
    return s;
}
#define LPV_GATHER
#include "lpv/propagate.glsl"

#ifdef LPV_FIRST_ITERATION
const bool first = true;
#else
const bool first = false;
#endif

void main() {
    ivec3 t = ivec3(ivec2(gl_FragCoord.xy), g_layer);
    LpvCell sum = gather_cell(lpv_cascade_of(t), lpv_cell_of(t), !first);
    LpvCell next = precompensated(sum, lpv_propagation_mode());
    dst_r = next.r;
    dst_g = next.g;
    dst_b = next.b;
    dst_m = next.m;
    LpvCell add = sum;
    if (first) {
        LpvCell injected = src_load(t);
        add.r += injected.r;
        add.g += injected.g;
        add.b += injected.b;
        add.m += injected.m;
    }
    acc_r = add.r;
    acc_g = add.g;
    acc_b = add.b;
    acc_m = add.m;
}
