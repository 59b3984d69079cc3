#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_shader_viewport_layer_array : require
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
// Graphics injection, vertex-shader form: where the device can write gl_Layer from a vertex
// shader (shaderOutputLayer), each point is placed in its cell's layer here, with no geometry
// shader (lpv/inject_point.glsl). A texel without a VPL becomes a point outside the clip volume.

layout(binding = 1) uniform sampler2D rsm_flux;
layout(binding = 2) uniform sampler2D rsm_normal;
layout(binding = 3) uniform sampler2D rsm_depth;
#ifdef LPV_TRANSLUCENCY
layout(binding = 4) uniform sampler2D rsm_transmitted;
#endif
#ifdef LPV_EMISSION
layout(binding = 5, std430) readonly buffer Emitters { vec4 emitters[]; };
#endif

layout(location = 0) out flat vec4 g_r;
layout(location = 1) out flat vec4 g_g;
layout(location = 2) out flat vec4 g_b;
layout(location = 3) out flat vec4 g_m;

#include "lpv/inject_point.glsl"
#include "lpv/layered.glsl"

void main() {
    gl_PointSize = 1.0;
    InjectedPoint point;
    if (!lpv_inject_point(gl_VertexIndex, point)) {
        gl_Position = vec4(0.0, 0.0, -2.0, 1.0);  // clipped
        gl_Layer = 0;
        return;
    }
    gl_Position = lpv_point_position(point.texel);
    gl_Layer = point.texel.z;
    g_r = point.r;
    g_g = point.g;
    g_b = point.b;
    g_m = point.m;
}
