#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
// One propagation iteration, graphics gather form ("GS" in the paper): every fragment of the
// layered pass is one cell (pixel = texel.xy, layer = texel.z) of a tile in the iteration's list
// (propagate_tile.vert) and sums what its 6 neighbours send through its faces (lpv/propagate.glsl:
// the maths of propagate_gather.comp); a cell that receives light flags its tile for the next
// iteration's list, as propagate_gather.comp does.
// Targets 0-3: the next volume's R, G, B and mask (overwritten); 4-7: the accumulation, blended
// additively (the first iteration clears it and writes injected + step: a build of its own,
// LPV_FIRST_ITERATION, like propagate_gather.comp's, since llvmpipe runs both sides of a branch).
//
// The sources and the GV are read as storage images (imageLoad), in a build per volume format
// (LPV_FORMAT), not through samplers: llvmpipe's texelFetch goes through its whole sampling path,
// and the 28 fetches per cell made it 1.75x the time of an iteration over every tile on the
// atrium (33 against 19 ms; 8 iterations 139 against 99 ms).

layout(binding = 1, LPV_FORMAT) uniform readonly image3D src_r;
layout(binding = 2, LPV_FORMAT) uniform readonly image3D src_g;
layout(binding = 3, LPV_FORMAT) uniform readonly image3D src_b;
layout(binding = 4, LPV_FORMAT) uniform readonly image3D src_m;
layout(binding = 5, LPV_FORMAT) uniform readonly image3D gv;
layout(binding = 6, std430) buffer Lit {
    uint lit[];  // (iterations + 1) layers of one flag per tile
};
layout(push_constant) uniform Push {
    uint iteration;
} push;

layout(location = 0) in flat int g_layer;
layout(location = 0) out vec4 dst_r;
layout(location = 1) out vec4 dst_g;
layout(location = 2) out vec4 dst_b;
layout(location = 3) out vec4 dst_m;
layout(location = 4) out vec4 acc_r;
layout(location = 5) out vec4 acc_g;
layout(location = 6) out vec4 acc_b;
layout(location = 7) out vec4 acc_m;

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
#include "lpv/tiles.glsl"

#ifdef LPV_FIRST_ITERATION
const bool first = true;
#else
const bool first = false;
#endif

void main() {
    ivec3 t = ivec3(ivec2(gl_FragCoord.xy), g_layer);
    LpvCell sum = gather_cell(lpv_cascade_of(t), lpv_cell_of(t), !first);
    if (!cell_is_dark(sum)) lit[lit_slot(push.iteration + 1u, lpv_tile_of_texel(t))] = 1u;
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
