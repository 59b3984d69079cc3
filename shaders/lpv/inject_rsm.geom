#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
// Graphics injection, geometry-shader form (the paper's): the vertex shader passes the point's
// index, this places it in its cell's layer (lpv/inject_point.glsl).

layout(points) in;
layout(points, max_vertices = 1) out;

layout(binding = 1) uniform sampler2D rsm_flux;
layout(binding = 2) uniform sampler2D rsm_normal;
layout(binding = 3) uniform sampler2D rsm_depth;
#ifdef LPV_TRANSLUCENCY
layout(binding = 4) uniform sampler2D rsm_transmitted;
#endif
#ifdef LPV_EMISSION
layout(binding = 5, std430) readonly buffer Emitters { vec4 emitters[]; };
#endif

layout(location = 0) in flat int v_index[];
layout(location = 0) out flat vec4 g_r;
layout(location = 1) out flat vec4 g_g;
layout(location = 2) out flat vec4 g_b;
layout(location = 3) out flat vec4 g_m;

#include "lpv/inject_point.glsl"
#include "lpv/layered.glsl"

void main() {
    InjectedPoint point;
    if (!lpv_inject_point(v_index[0], point)) return;
    gl_Position = lpv_point_position(point.texel);
    gl_Layer = point.texel.z;
    g_r = point.r;
    g_g = point.g;
    g_b = point.b;
    g_m = point.m;
    EmitVertex();
    EndPrimitive();
}
