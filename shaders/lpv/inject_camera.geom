#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
// Graphics injection of the camera's G-buffer surfels, as inject_camera.comp: point i is pixel
// (i mod cols, i / cols) * stride (cols = ceil(width / stride)); its surfel (area: the footprint
// of stride^2 pixels at its depth over the viewing cosine) goes into the GV cell of every cascade
// that contains it, carrying 0 to the SH targets.

layout(points) in;
layout(points, max_vertices = LPV_MAX_CASCADES) out;

layout(binding = 1) uniform sampler2D gbuffer_normal;
layout(binding = 2) uniform sampler2D gbuffer_depth;

layout(location = 0) in flat int v_index[];
layout(location = 0) out flat vec4 g_r;
layout(location = 1) out flat vec4 g_g;
layout(location = 2) out flat vec4 g_b;
layout(location = 3) out flat vec4 g_gv;

#include "lpv/layered.glsl"

void main() {
    int stride = int(lpv.params.y);
    int cols = (int(lpv.resolution.x) + stride - 1) / stride;
    ivec2 p = ivec2(v_index[0] % cols, v_index[0] / cols) * stride;
    if (any(greaterThanEqual(p, ivec2(lpv.resolution.xy)))) return;
    float depth = texelFetch(gbuffer_depth, p, 0).r;
    if (depth >= 1.0) return;
    vec2 uv = (vec2(p) + 0.5) / vec2(lpv.resolution.xy);
    vec4 w = lpv.camera_inv_view_proj * vec4(uv * 2.0 - 1.0, depth, 1.0);
    vec3 world = w.xyz / w.w;
    vec3 n = normalize(texelFetch(gbuffer_normal, p, 0).xyz);
    vec3 to_eye = lpv.camera_position.xyz - world;
    float distance = length(to_eye);
    float side = lpv.params.z * distance * float(stride);
    float area = side * side / max(abs(dot(n, to_eye / distance)), 0.2);
    for (int c = 0; c < lpv_cascades(); ++c) {
        vec3 origin = lpv.cascade[c].origin_cell.xyz;
        float s = lpv.cascade[c].origin_cell.w;
        ivec3 g = ivec3(floor((world - origin) / s + 0.5));
        if (!lpv_inside(g)) continue;
        gl_Position = lpv_point_position(lpv_texel(c, g));
        gl_Layer = g.z;
        g_r = vec4(0.0);
        g_g = vec4(0.0);
        g_b = vec4(0.0);
        g_gv = blocking_coeffs(n, area, s);
        EmitVertex();
        EndPrimitive();
    }
}
