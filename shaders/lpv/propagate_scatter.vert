#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
// One propagation iteration, graphics scatter form: one point per source cell of every cascade
// (no vertex buffer: vertex i is texel (i mod W, (i / W) mod N, i / (W N)), W = N * cascades).
// Fetches the cell's three SH vectors and its mask for propagate_scatter.geom.

layout(binding = 1) uniform sampler3D src_r;
layout(binding = 2) uniform sampler3D src_g;
layout(binding = 3) uniform sampler3D src_b;
layout(binding = 4) uniform sampler3D src_m;

layout(location = 0) out flat ivec3 v_texel;
layout(location = 1) out flat vec4 v_r;
layout(location = 2) out flat vec4 v_g;
layout(location = 3) out flat vec4 v_b;
layout(location = 4) out flat vec4 v_m;

void main() {
    int n = lpv_n(), w = n * lpv_cascades();
    int i = gl_VertexIndex;
    ivec3 t = ivec3(i % w, (i / w) % n, i / (w * n));
    v_texel = t;
    v_r = texelFetch(src_r, t, 0);
    v_g = texelFetch(src_g, t, 0);
    v_b = texelFetch(src_b, t, 0);
    v_m = texelFetch(src_m, t, 0);
    gl_Position = vec4(0.0, 0.0, 0.0, 1.0);  // placed by the geometry shader
}
