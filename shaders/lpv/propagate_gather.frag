#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
// One propagation iteration, graphics gather form ("GS" in the paper): every fragment of the
// layered full-screen pass is one cell (pixel = texel.xy, layer = texel.z) and sums what its 6
// neighbours send through its faces (lpv/propagate.glsl: the maths of propagate_gather.comp).
// Targets 0-2: the next volume (overwritten); 3-5: the accumulation, blended additively (the
// first iteration clears it and writes injected + step, like the compute shader's `first`).

layout(binding = 1) uniform sampler3D src_r;
layout(binding = 2) uniform sampler3D src_g;
layout(binding = 3) uniform sampler3D src_b;
layout(binding = 4) uniform sampler3D gv;
layout(push_constant) uniform Push {
    uint first;  // the first iteration starts the accumulation from the injected volume
} push;

layout(location = 0) in flat int g_layer;
layout(location = 0) out vec4 dst_r;
layout(location = 1) out vec4 dst_g;
layout(location = 2) out vec4 dst_b;
layout(location = 3) out vec4 acc_r;
layout(location = 4) out vec4 acc_g;
layout(location = 5) out vec4 acc_b;

vec4 gv_load(ivec3 texel) { return texelFetch(gv, texel, 0); }
ShRgb src_load(ivec3 texel) {
    ShRgb s;
    s.r = texelFetch(src_r, texel, 0);
    s.g = texelFetch(src_g, texel, 0);
    s.b = texelFetch(src_b, texel, 0);
    return s;
}
#define LPV_GATHER
#include "lpv/propagate.glsl"

void main() {
    ivec3 t = ivec3(ivec2(gl_FragCoord.xy), g_layer);
    ShRgb sum = gather_cell(lpv_cascade_of(t), lpv_cell_of(t));
    dst_r = sum.r;
    dst_g = sum.g;
    dst_b = sum.b;
    if (push.first != 0u) {
        ShRgb injected = src_load(t);
        acc_r = injected.r + sum.r;
        acc_g = injected.g + sum.g;
        acc_b = injected.b + sum.b;
    } else {
        acc_r = sum.r;
        acc_g = sum.g;
        acc_b = sum.b;
    }
}
