#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
// Compute scatter, end: accumulation + the last iteration's volume into the accumulated images.

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
#ifdef INTEGER_ATOMICS
layout(binding = 1, std430) readonly buffer Cur { int cur[]; };
#else
layout(binding = 1, std430) readonly buffer Cur { float cur[]; };
#endif
layout(binding = 2, std430) readonly buffer Acc { float acc[]; };
layout(binding = 3, LPV_FORMAT) uniform writeonly image3D out_r;
layout(binding = 4, LPV_FORMAT) uniform writeonly image3D out_g;
layout(binding = 5, LPV_FORMAT) uniform writeonly image3D out_b;
layout(binding = 6, LPV_FORMAT) uniform writeonly image3D out_m;

float load(int at) {
#ifdef INTEGER_ATOMICS
    return float(cur[at]) / lpv.params.w;
#else
    return cur[at];
#endif
}

void main() {
    ivec3 t = ivec3(gl_GlobalInvocationID);
    if (t.x >= lpv_n() * lpv_cascades() || t.y >= lpv_n() || t.z >= lpv_n()) return;
    int i = lpv_index(lpv_cascade_of(t), lpv_cell_of(t)) * LPV_CELL_FLOATS;
    vec4 r, g, b, m;
    for (int k = 0; k < 4; ++k) {
        r[k] = acc[i + k] + load(i + k);
        g[k] = acc[i + 4 + k] + load(i + 4 + k);
        b[k] = acc[i + 8 + k] + load(i + 8 + k);
        m[k] = acc[i + 12 + k] + load(i + 12 + k);
    }
    imageStore(out_r, t, r);
    imageStore(out_g, t, g);
    imageStore(out_b, t, b);
    imageStore(out_m, t, m);
}
