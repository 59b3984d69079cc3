// Injection of one VPL (compute: inject_rsm.comp; graphics: inject_rsm.geom and
// inject_points_layer.vert). Point i < texels (texels = rsm * cascades x rows, rows = rsm per
// VPL slot) is texel (i mod rsm * cascades, i / (rsm * cascades)) of lpv.rsm.vpl
// (Names::vpl_flux; p from its depth at its block's centre moved by the offset in the alphas of
// its flux and normal, rsm_vpls.comp): its VPL goes into the cell containing p + s/2 n,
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

// The VPL images' rows per cascade tile: rsm per slot (lpv.rsm.vpls: up to lpv::rsm_vpl_slots
// VPLs per block of rendered texels, one per cell; 1 slot where the rendered RSM is the VPLs).
int lpv_vpl_rows() { return textureSize(rsm_depth, 0).y; }

// How many points the RSM's VPLs make: one per VPL texel, two with translucency.
int lpv_rsm_points() {
    int texels = int(lpv.dims.z) * lpv_vpl_rows() * lpv_cascades();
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
// falls outside the cascade or carries nothing, or faces up in the floors' volumes.
bool lpv_vpl_point(int c, vec3 p, vec3 n, vec3 flux, out InjectedPoint point) {
    // The floors' volumes (Settings::floor_volumes) hold no emitter facing up.
    if ((lpv.dims.w & LPV_FLAG_FLOOR_VOLUMES) != 0u && faces_up(n)) return false;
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

// Whether VPL texel `index` (< the front points' count) holds nothing: no surface, or a merged
// block's unused slot.
bool lpv_vpl_empty(int index) {
    int width = int(lpv.dims.z) * lpv_cascades();
    return texel_at(rsm_depth, ivec2(index % width, index / width)).r >= 1.0;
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
    int texels = width * lpv_vpl_rows();
    bool back = index >= texels;
    index -= back ? texels : 0;
    ivec2 t = ivec2(index % width, index / width);
    float depth = texel_at(rsm_depth, t).r;
    if (depth >= 1.0) return false;  // nothing there
    int c = t.x / rsm;
    vec4 front = texel_at(rsm_flux, t);
    vec4 normal = texel_at(rsm_normal, t);
    // Alpha: the VPL's offset from its block's centre, in VPL texels (rsm_vpls.comp).
    vec2 uv = (vec2(t.x - c * rsm, t.y % rsm) + 0.5 + vec2(front.a, normal.a)) / float(rsm);
    vec4 world = lpv.cascade[c].rsm_inv_view_proj * vec4(uv * 2.0 - 1.0, depth, 1.0);
    // Not normalised: a merged VPL's is its texels' mean normal, whose lobe and mask are the
    // sum of theirs (rsm_vpls.comp); a rendered texel's is a unit normal (rsm.frag).
    vec3 n = normal.xyz;
#ifdef LPV_TRANSLUCENCY
    vec3 flux = back ? texel_at(rsm_transmitted, t).rgb : front.rgb;
    if (back) n = -n;
#else
    vec3 flux = front.rgb;
#endif
    return lpv_vpl_point(c, world.xyz / world.w, n, flux, point);
}

#endif
