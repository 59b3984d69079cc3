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
layout(location = 4) in flat float g_to_next;
layout(location = 5) in flat ivec3 g_texel;
layout(location = 0) out vec4 next_r;
layout(location = 1) out vec4 next_g;
layout(location = 2) out vec4 next_b;
layout(location = 3) out vec4 next_m;
layout(location = 4) out vec4 acc_r;
layout(location = 5) out vec4 acc_g;
layout(location = 6) out vec4 acc_b;
layout(location = 7) out vec4 acc_m;

void main() {
    bool to_next = g_to_next != 0.0;
    bool lit_cell = any(notEqual(g_r, vec4(0.0))) || any(notEqual(g_g, vec4(0.0))) ||
                    any(notEqual(g_b, vec4(0.0)));
    if (to_next && lit_cell) lit[lit_slot(push.iteration + 1u, lpv_tile_of_texel(g_texel))] = 1u;
    next_r = to_next ? g_r : vec4(0.0);
    next_g = to_next ? g_g : vec4(0.0);
    next_b = to_next ? g_b : vec4(0.0);
    next_m = to_next ? g_m : vec4(0.0);
    acc_r = g_r;
    acc_g = g_g;
    acc_b = g_b;
    acc_m = g_m;
}
