#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
// Graphics scatter: a point's contribution into the next volume (targets 0-3: R, G, B, mask) and
// the accumulation (targets 4-7); every target blends additively. Light sent into a cell flags
// the cell's tile for the next iteration's list (lpv/tiles.glsl), as propagate_scatter.comp does.
layout(binding = 6, std430) buffer Lit {
    uint lit[];  // (iterations + 1) layers of one flag per tile
};
layout(push_constant) uniform Push {
    uint iteration;
} push;
#include "lpv/tiles.glsl"

layout(location = 0) in flat vec4 g_r;
layout(location = 1) in flat vec4 g_g;
layout(location = 2) in flat vec4 g_b;
layout(location = 3) in flat vec4 g_m;
layout(location = 0) out vec4 next_r;
layout(location = 1) out vec4 next_g;
layout(location = 2) out vec4 next_b;
layout(location = 3) out vec4 next_m;
layout(location = 4) out vec4 acc_r;
layout(location = 5) out vec4 acc_g;
layout(location = 6) out vec4 acc_b;
layout(location = 7) out vec4 acc_m;

void main() {
    bool lit_cell = any(notEqual(g_r, vec4(0.0))) || any(notEqual(g_g, vec4(0.0))) ||
                    any(notEqual(g_b, vec4(0.0)));
    ivec3 texel = ivec3(ivec2(gl_FragCoord.xy), gl_Layer);
    if (lit_cell) lit[lit_slot(push.iteration + 1u, lpv_tile_of_texel(texel))] = 1u;
    next_r = g_r;
    next_g = g_g;
    next_b = g_b;
    next_m = g_m;
    acc_r = g_r;
    acc_g = g_g;
    acc_b = g_b;
    acc_m = g_m;
}
