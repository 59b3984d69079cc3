// Graphics injection of one RSM texel (point i = texel (i mod rsm * cascades, i / (rsm *
// cascades))), with the position, cells and values of inject_rsm.comp: a VPL point into the cell
// containing p + s/2 n, carrying sh_cos(n) F / pi to the SH targets and its emitter mask to the
// mask target. Shared by the geometry-shader form (inject_rsm.geom) and the vertex-shader form
// (inject_points_layer.vert, where the device can write gl_Layer from a vertex shader). Needs
// lpv/frame.glsl, lpv/lpv_math.h and the samplers rsm_flux, rsm_normal, rsm_depth.
#ifndef LPV_INJECT_POINT_GLSL
#define LPV_INJECT_POINT_GLSL

#include "lpv/layered.glsl"

struct InjectedPoint {
    ivec3 texel;
    vec4 r, g, b, m;
};

// False where the texel holds no VPL (nothing drawn, no flux, outside the cascade).
bool lpv_inject_point(int index, out InjectedPoint point) {
    int rsm = int(lpv.dims.z);
    int width = rsm * lpv_cascades();
    ivec2 t = ivec2(index % width, index / width);
    float depth = texelFetch(rsm_depth, t, 0).r;
    if (depth >= 1.0) return false;  // nothing there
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
    if (!lpv_inside(cell) || !any(greaterThan(flux, vec3(0.0)))) return false;
    point.texel = lpv_texel(c, cell);
    vec4 lobe = sh_cos(n) * LPV_INV_PI;
    point.r = lobe * flux.r;
    point.g = lobe * flux.g;
    point.b = lobe * flux.b;
    point.m = vpl_mask(n, luminance_of(flux));
    return true;
}

#endif
