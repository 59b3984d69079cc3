#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
// Graphics injection of one RSM texel (point i = texel (i mod rsm * cascades, i / (rsm *
// cascades))), with the position, cells and values of inject_rsm.comp: a VPL point into the cell
// containing p + s/2 n, carrying sh_cos(n) F / pi to the SH targets and its emitter mask to the
// mask target.

layout(points) in;
layout(points, max_vertices = 1) out;

layout(binding = 1) uniform sampler2D rsm_flux;
layout(binding = 2) uniform sampler2D rsm_normal;
layout(binding = 3) uniform sampler2D rsm_depth;

layout(location = 0) in flat int v_index[];
layout(location = 0) out flat vec4 g_r;
layout(location = 1) out flat vec4 g_g;
layout(location = 2) out flat vec4 g_b;
layout(location = 3) out flat vec4 g_m;

#include "lpv/layered.glsl"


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
    vec3 origin = lpv.cascade[c].origin_cell.xyz;
    float s = lpv.cascade[c].origin_cell.w;
    // The volumes hold intensity per unit of the cell's cross-section (lpv_math.h, units).
    vec3 flux = texelFetch(rsm_flux, t, 0).rgb / (s * s);

    ivec3 cell = ivec3(floor((p + 0.5 * s * n - origin) / s));
    if (!lpv_inside(cell) || !any(greaterThan(flux, vec3(0.0)))) return;
    ivec3 texel = lpv_texel(c, cell);
    gl_Position = lpv_point_position(texel);
    gl_Layer = texel.z;
    vec4 lobe = sh_cos(n) * LPV_INV_PI;
    g_r = lobe * flux.r;
    g_g = lobe * flux.g;
    g_b = lobe * flux.b;
    g_m = vpl_mask(n, luminance_of(flux));
    EmitVertex();
    EndPrimitive();
}
