#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
// The compute injection's buffer as volumes: SH coefficients and emitter masks (float, or fixed
// point with INTEGER_ATOMICS) into the R, G, B and mask images.

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
#ifdef INTEGER_ATOMICS
layout(binding = 1, std430) readonly buffer Sh { int sh[]; };
#else
layout(binding = 1, std430) readonly buffer Sh { float sh[]; };
#endif
layout(binding = 2, LPV_FORMAT) uniform writeonly image3D out_r;
layout(binding = 3, LPV_FORMAT) uniform writeonly image3D out_g;
layout(binding = 4, LPV_FORMAT) uniform writeonly image3D out_b;
layout(binding = 5, LPV_FORMAT) uniform writeonly image3D out_m;

float value(int at) {
#ifdef INTEGER_ATOMICS
    return float(sh[at]) / lpv.params.w;
#else
    return sh[at];
#endif
}

void main() {
    ivec3 t = ivec3(gl_GlobalInvocationID);
    if (t.x >= lpv_n() * lpv_cascades() || t.y >= lpv_n() || t.z >= lpv_n()) return;
    // Nothing is injected beyond the propagation box (every VPL lies in the scene, and its cell
    // within half a cell of it): zero there without reading the sums (most of a cascade's cells
    // in a scene smaller than it; the propagation's partial tiles still read them).
    if (!lpv_propagates(lpv_cascade_of(t), lpv_cell_of(t))) {
        imageStore(out_r, t, vec4(0.0));
        imageStore(out_g, t, vec4(0.0));
        imageStore(out_b, t, vec4(0.0));
        imageStore(out_m, t, vec4(0.0));
        return;
    }
    int i = lpv_index(lpv_cascade_of(t), lpv_cell_of(t));
    vec4 r, g, b, m;
    for (int k = 0; k < 4; ++k) {
        r[k] = value(i * LPV_CELL_FLOATS + k);
        g[k] = value(i * LPV_CELL_FLOATS + 4 + k);
        b[k] = value(i * LPV_CELL_FLOATS + 8 + k);
        m[k] = value(i * LPV_CELL_FLOATS + 12 + k);
    }
    imageStore(out_r, t, r);
    imageStore(out_g, t, g);
    imageStore(out_b, t, b);
    imageStore(out_m, t, m);
}
