#version 460
// Graphics scatter: a point's contribution into the next volume (targets 0-3: R, G, B, mask) and
// the accumulation (targets 4-7); every target blends additively.
layout(location = 0) in flat vec4 g_r;
layout(location = 1) in flat vec4 g_g;
layout(location = 2) in flat vec4 g_b;
layout(location = 3) in flat vec4 g_m;
layout(location = 4) in flat float g_to_next;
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
    next_r = to_next ? g_r : vec4(0.0);
    next_g = to_next ? g_g : vec4(0.0);
    next_b = to_next ? g_b : vec4(0.0);
    next_m = to_next ? g_m : vec4(0.0);
    acc_r = g_r;
    acc_g = g_g;
    acc_b = g_b;
    acc_m = g_m;
}
