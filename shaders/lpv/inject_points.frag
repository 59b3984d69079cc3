#version 460
// Graphics injection: a VPL point's values into the SH and mask targets (0-3), blended
// additively.
layout(location = 0) in flat vec4 g_r;
layout(location = 1) in flat vec4 g_g;
layout(location = 2) in flat vec4 g_b;
layout(location = 3) in flat vec4 g_m;
layout(location = 0) out vec4 out_r;
layout(location = 1) out vec4 out_g;
layout(location = 2) out vec4 out_b;
layout(location = 3) out vec4 out_m;

void main() {
    out_r = g_r;
    out_g = g_g;
    out_b = g_b;
    out_m = g_m;
}
