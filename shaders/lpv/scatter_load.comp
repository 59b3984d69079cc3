#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
// Compute scatter, start: the injected volumes (R, G, B, mask) into the "current" buffer (float, or fixed point
// with INTEGER_ATOMICS); the accumulation buffer starts at zero.

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(binding = 1, LPV_FORMAT) uniform readonly image3D in_r;
layout(binding = 2, LPV_FORMAT) uniform readonly image3D in_g;
layout(binding = 3, LPV_FORMAT) uniform readonly image3D in_b;
layout(binding = 4, LPV_FORMAT) uniform readonly image3D in_m;
#ifdef INTEGER_ATOMICS
layout(binding = 5, std430) writeonly buffer Cur { int cur[]; };
#else
layout(binding = 5, std430) writeonly buffer Cur { float cur[]; };
#endif
layout(binding = 6, std430) writeonly buffer Acc { float acc[]; };

void store(int at, float v) {
#ifdef INTEGER_ATOMICS
    cur[at] = int(round(v * lpv.params.w));
#else
    cur[at] = v;
#endif
}

void main() {
    ivec3 t = ivec3(gl_GlobalInvocationID);
    if (t.x >= lpv_n() * lpv_cascades() || t.y >= lpv_n() || t.z >= lpv_n()) return;
    int i = lpv_index(lpv_cascade_of(t), lpv_cell_of(t)) * LPV_CELL_FLOATS;
    vec4 r = imageLoad(in_r, t), g = imageLoad(in_g, t), b = imageLoad(in_b, t);
    vec4 m = imageLoad(in_m, t);
    for (int k = 0; k < 4; ++k) {
        store(i + k, r[k]);
        store(i + 4 + k, g[k]);
        store(i + 8 + k, b[k]);
        store(i + 12 + k, m[k]);
    }
    for (int k = 0; k < LPV_CELL_FLOATS; ++k) acc[i + k] = 0.0;
}
