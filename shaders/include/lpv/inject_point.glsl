// Injection of one VPL (compute: inject_rsm.comp; graphics: inject_rsm.geom and
// inject_points_layer.vert). Point i < texels (texels = rsm * rsm * cascades) is RSM texel
// (i mod rsm * cascades, i / (rsm * cascades)): its VPL goes into the cell containing p + s/2 n,
// carrying sh_cos(n) F / pi and its emitter mask. With LPV_TRANSLUCENCY (Settings::translucency)
// point texels + i is the same texel's other side: the flux its translucent sheet passes
// (rsm_transmitted), facing away from the sun, into the cell containing p - s/2 n. With
// LPV_EMISSION the points after those are the emitters' (lpv/emitters.hpp), cascade by cascade,
// each cascade's sampled at half its cell (lpv.emitters), VPLs like the RSM's of flux pi L A.
// Needs lpv/frame.glsl, lpv/lpv_math.h and the samplers rsm_flux, rsm_normal, rsm_depth (and
// rsm_transmitted; with LPV_EMISSION the buffer `emitters`: three vec4 per point, its position,
// normal and flux in W).
#ifndef LPV_INJECT_POINT_GLSL
#define LPV_INJECT_POINT_GLSL
#include "common/texel.glsl"

struct InjectedPoint {
    ivec3 texel;  // of the whole volume
    vec4 r, g, b, m;
};

// How many points the RSM's texels make: one per texel, two with translucency.
int lpv_rsm_points() {
    int texels = int(lpv.dims.z) * int(lpv.dims.z) * lpv_cascades();
#ifdef LPV_TRANSLUCENCY
    return 2 * texels;
#else
    return texels;
#endif
}

// Every point to inject: the RSM's, then with LPV_EMISSION each cascade's emitter points.
int lpv_inject_points() {
#ifdef LPV_EMISSION
    return lpv_rsm_points() + int(lpv.emission.x);
#else
    return lpv_rsm_points();
#endif
}

// The VPL at p of unit normal n and flux F (W, relative to the volume scale) in cascade c: the
// cell containing p + s/2 n, carrying sh_cos(n) F / (pi s^2) and its emitter mask. False where it
// falls outside the cascade or carries nothing.
bool lpv_vpl_point(int c, vec3 p, vec3 n, vec3 flux, out InjectedPoint point) {
    vec3 origin = lpv.cascade[c].origin_cell.xyz;
    float s = lpv.cascade[c].origin_cell.w;
    // The volumes hold intensity per unit of the cell's cross-section (lpv_math.h, units).
    flux /= s * s;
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

// False where the point holds no VPL (nothing drawn, no flux, outside the cascade).
bool lpv_inject_point(int index, out InjectedPoint point) {
#ifdef LPV_EMISSION
    int emitter = index - lpv_rsm_points();
    if (emitter >= 0) {
        // The cascade whose points hold it: the sets follow each other in cascade order.
        int c = 0;
        uvec2 range = lpv.emitters[0].xy;
        while (emitter >= int(range.y) && c + 1 < lpv_cascades()) {
            emitter -= int(range.y);
            ++c;
            range = (c & 1) == 0 ? lpv.emitters[c / 2].xy : lpv.emitters[c / 2].zw;
        }
        int k = int(range.x) + emitter;
        return lpv_vpl_point(c, emitters[3 * k].xyz, emitters[3 * k + 1].xyz,
                             emitters[3 * k + 2].rgb * lpv.emission.y, point);
    }
#endif
    int rsm = int(lpv.dims.z);
    int width = rsm * lpv_cascades();
    int texels = width * rsm;
    bool back = index >= texels;
    index -= back ? texels : 0;
    ivec2 t = ivec2(index % width, index / width);
    float depth = texel_at(rsm_depth, t).r;
    if (depth >= 1.0) return false;  // nothing there
    int c = t.x / rsm;
    vec2 uv = (vec2(t.x - c * rsm, t.y) + 0.5) / float(rsm);
    vec4 world = lpv.cascade[c].rsm_inv_view_proj * vec4(uv * 2.0 - 1.0, depth, 1.0);
    vec3 n = normalize(texel_at(rsm_normal, t).xyz);
#ifdef LPV_TRANSLUCENCY
    vec3 flux = back ? texel_at(rsm_transmitted, t).rgb : texel_at(rsm_flux, t).rgb;
    if (back) n = -n;
#else
    vec3 flux = texel_at(rsm_flux, t).rgb;
#endif
    return lpv_vpl_point(c, world.xyz / world.w, n, flux, point);
}

#endif
