#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
// Graphics injection of one RSM texel (point i = texel (i mod rsm * cascades, i / (rsm *
// cascades))), with the position, cells and values of inject_rsm.comp: a VPL point into the cell
// containing p + s/2 n, carrying sh_cos(n) F / pi to the SH targets and LPV_GV_EMPTY (the identity
// of the GV target's MAX blending) to the GV; a surfel point into its GV cell (the nearest LPV
// cell corner) carrying 0 to the SH targets and its blocking potential to the GV.

layout(points) in;
layout(points, max_vertices = 2) out;

layout(binding = 1) uniform sampler2D rsm_flux;
layout(binding = 2) uniform sampler2D rsm_normal;
layout(binding = 3) uniform sampler2D rsm_depth;

layout(location = 0) in flat int v_index[];
layout(location = 0) out flat vec4 g_r;
layout(location = 1) out flat vec4 g_g;
layout(location = 2) out flat vec4 g_b;
layout(location = 3) out flat vec4 g_gv;

#include "lpv/layered.glsl"

void emit(ivec3 texel, vec4 r, vec4 g, vec4 b, vec4 gv) {
    gl_Position = lpv_point_position(texel);
    gl_Layer = texel.z;
    g_r = r;
    g_g = g;
    g_b = b;
    g_gv = gv;
    EmitVertex();
    EndPrimitive();
}

void main() {
    int rsm = int(lpv.dims.z);
    int width = rsm * lpv_cascades();
    ivec2 t = ivec2(v_index[0] % width, v_index[0] / width);
    float depth = texelFetch(rsm_depth, t, 0).r;
    if (depth >= 1.0) return;  // nothing there
    int c = t.x / rsm;
    vec2 uv = (vec2(t.x - c * rsm, t.y) + 0.5) / float(rsm);
    vec4 world = lpv.cascade[c].rsm_inv_view_proj * vec4(uv * 2.0 - 1.0, depth, 1.0);
    vec3 p = world.xyz / world.w;
    vec3 n = normalize(texelFetch(rsm_normal, t, 0).xyz);
    vec3 flux = texelFetch(rsm_flux, t, 0).rgb;
    vec3 origin = lpv.cascade[c].origin_cell.xyz;
    float s = lpv.cascade[c].origin_cell.w;

    ivec3 cell = ivec3(floor((p + 0.5 * s * n - origin) / s));
    if (lpv_inside(cell) && any(greaterThan(flux, vec3(0.0)))) {
        vec4 lobe = sh_cos(n) * LPV_INV_PI;
        emit(lpv_texel(c, cell), lobe * flux.r, lobe * flux.g, lobe * flux.b,
             vec4(LPV_GV_EMPTY));
    }
    // The surfel's area: the texel's cross-section divided by the cosine to the light.
    float cos_l = max(abs(dot(n, lpv.sun_direction.xyz)), 0.2);
    ivec3 g = ivec3(floor((p - origin) / s + 0.5));
    if (lpv_inside(g)) {
        emit(lpv_texel(c, g), vec4(0.0), vec4(0.0), vec4(0.0),
             blocking_coeffs(n, lpv.cascade[c].rsm.x / cos_l, s));
    }
}
