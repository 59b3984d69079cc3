#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
// Graphics scatter: a source cell emits one point per neighbour inside its cascade, at the
// neighbour's pixel in layer z, carrying what it sends there (lpv/propagate.glsl, shared with
// propagate_scatter.comp); the fragment adds it into the next volume and
// the accumulation. The first iteration also emits a point at the source itself carrying the
// injected light into the accumulation only. Empty sources emit nothing.
// gl_PointSize is not written: without shaderTessellationAndGeometryPointSize it must not be, and
// the default size 1 covers exactly the target pixel.

layout(points) in;
layout(points, max_vertices = 7) out;

layout(binding = 4) uniform sampler3D gv;
layout(push_constant) uniform Push {
    uint first;  // the first iteration puts the injected volume into the accumulation
} push;

layout(location = 0) in flat ivec3 v_texel[];
layout(location = 1) in flat vec4 v_r[];
layout(location = 2) in flat vec4 v_g[];
layout(location = 3) in flat vec4 v_b[];
layout(location = 0) out flat vec4 g_r;
layout(location = 1) out flat vec4 g_g;
layout(location = 2) out flat vec4 g_b;
layout(location = 3) out flat float g_to_next;  // 0: accumulation only

vec4 gv_load(ivec3 texel) { return texelFetch(gv, texel, 0); }
#include "lpv/layered.glsl"
#include "lpv/propagate.glsl"

void emit(ivec3 texel, vec4 r, vec4 g, vec4 b, float to_next) {
    gl_Position = lpv_point_position(texel);
    gl_Layer = texel.z;
    g_r = r;
    g_g = g;
    g_b = b;
    g_to_next = to_next;
    EmitVertex();
    EndPrimitive();
}

void main() {
    vec4 r = v_r[0], g = v_g[0], b = v_b[0];
    if (all(equal(r, vec4(0.0))) && all(equal(g, vec4(0.0))) && all(equal(b, vec4(0.0)))) return;
    ivec3 t = v_texel[0];
    if (push.first != 0u) emit(t, r, g, b, 0.0);
    int c = lpv_cascade_of(t);
    ivec3 cell = lpv_cell_of(t);
    bool occlusion = (lpv.dims.w & LPV_FLAG_OCCLUSION) != 0u;
    CellCorners k = cell_corners(c, cell, occlusion);
    for (int nb = 0; nb < LPV_NEIGHBOUR_COUNT; ++nb) {
        ivec3 dst = cell + neighbour_offset(nb);
        if (!lpv_inside(dst)) continue;
        ShRgb o = scatter_to(k, nb, r, g, b);
        emit(lpv_texel(c, dst), o.r, o.g, o.b, 1.0);
    }
}
