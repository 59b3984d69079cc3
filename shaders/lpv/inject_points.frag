#version 460
// Graphics injection: a point's values into the SH targets (0-2, additive blending) and the
// geometry volume (3, MAX blending; LPV_GV_EMPTY leaves it as it is).
layout(location = 0) in flat vec4 g_r;
layout(location = 1) in flat vec4 g_g;
layout(location = 2) in flat vec4 g_b;
layout(location = 3) in flat vec4 g_gv;
layout(location = 0) out vec4 out_r;
layout(location = 1) out vec4 out_g;
layout(location = 2) out vec4 out_b;
layout(location = 3) out vec4 out_gv;

void main() {
    out_r = g_r;
    out_g = g_g;
    out_b = g_b;
    out_gv = g_gv;
}
