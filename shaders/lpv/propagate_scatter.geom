#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
// Graphics scatter: a source cell emits one point per neighbour inside its cascade, at the
// neighbour's pixel in layer z, carrying what it sends there (lpv/propagate.glsl, shared with
// propagate_scatter.comp); the fragment adds it into the next volume and
// the accumulation (which starts as a copy of the injected light). Empty sources emit nothing,
// nor does a source to a neighbour it sends nothing (behind its light, or through a covered face):
// llvmpipe pays per point, and skipping those took the node to 0.93x (atrium, 8 propagations,
// 8 interleaved runs).
// Four outputs, the least a point can carry: llvmpipe's cost here grows with every emitted vertex
// and output. The fragment finds its texel itself, and the injected light is no longer a point
// of the first iteration with a flag that every point carried: the node took 0.95x of its time
// with those two outputs (atrium at 1024x600, 8 propagations, 5 interleaved runs).
// gl_PointSize is not written: without shaderTessellationAndGeometryPointSize it must not be, and
// the default size 1 covers exactly the target pixel.

layout(points) in;
layout(points, max_vertices = 6) out;

layout(binding = 5, LPV_FORMAT) uniform readonly image3D gv;

layout(location = 0) in flat ivec3 v_texel[];
layout(location = 1) in flat vec4 v_r[];
layout(location = 2) in flat vec4 v_g[];
layout(location = 3) in flat vec4 v_b[];
layout(location = 4) in flat vec4 v_m[];
layout(location = 0) out flat vec4 g_r;
layout(location = 1) out flat vec4 g_g;
layout(location = 2) out flat vec4 g_b;
layout(location = 3) out flat vec4 g_m;

vec4 gv_load(ivec3 texel) { return imageLoad(gv, texel); }
#include "lpv/layered.glsl"
#include "lpv/propagate.glsl"

void emit(ivec3 texel, LpvCell v) {
    gl_Position = lpv_point_position(texel);
    gl_Layer = texel.z;
    g_r = v.r;
    g_g = v.g;
    g_b = v.b;
    g_m = v.m;
    EmitVertex();
    EndPrimitive();
}

void main() {
    LpvCell s;
    s.r = v_r[0];
    s.g = v_g[0];
    s.b = v_b[0];
    s.m = v_m[0];
    if (cell_is_dark(s)) return;
    ivec3 t = v_texel[0];
    int c = lpv_cascade_of(t);
    ivec3 cell = lpv_cell_of(t);
    bool occlusion = (lpv.dims.w & LPV_FLAG_OCCLUSION) != 0u;
    CellFaces k = cell_faces(c, cell, occlusion);
    // The cascade's propagation box, read once (lpv_propagates).
    ivec3 box_min = lpv.cascade[c].box_min.xyz, box_max = lpv.cascade[c].box_max.xyz;
    for (int nb = 0; nb < LPV_NEIGHBOUR_COUNT; ++nb) {
        ivec3 dst = cell + neighbour_offset(nb);
        if (!lpv_box_holds(box_min, box_max, dst)) continue;
        LpvCell o = scatter_to(k, nb, s);
        if (!cell_is_dark(o)) emit(lpv_texel(c, dst), o);
    }
}
