#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_atomic_float : enable
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
// Compute injection: one thread per RSM texel. The VPL goes, as coefficients sh_cos(n) F / pi
// and its emitter mask (n L, L), L its luminance flux (lpv_math.h), into the cell containing
// p + s/2 n (atomic adds: float atomics, or fixed point with the INTEGER_ATOMICS variant). The
// geometry volume comes from voxelize.frag, not from the RSM.

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 1) uniform sampler2D rsm_flux;
layout(binding = 2) uniform sampler2D rsm_normal;
layout(binding = 3) uniform sampler2D rsm_depth;
#ifdef INTEGER_ATOMICS
layout(binding = 4, std430) buffer Sh { int sh[]; };
#else
layout(binding = 4, std430) buffer Sh { float sh[]; };
#endif
void add(int at, float value) {
#ifdef INTEGER_ATOMICS
    atomicAdd(sh[at], int(round(value * lpv.params.w)));
#else
    atomicAdd(sh[at], value);
#endif
}



void main() {
    int rsm = int(lpv.dims.z);
    ivec2 t = ivec2(gl_GlobalInvocationID.xy);
    if (t.x >= rsm * lpv_cascades() || t.y >= rsm) return;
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
    if (lpv_inside(cell) && any(greaterThan(flux, vec3(0.0)))) {
        int base = lpv_index(c, cell) * LPV_CELL_FLOATS;
        vec4 lobe = sh_cos(n) * LPV_INV_PI;
        vec4 mask = vpl_mask(n, luminance_of(flux));
        for (int k = 0; k < 4; ++k) {
            add(base + k, lobe[k] * flux.r);
            add(base + 4 + k, lobe[k] * flux.g);
            add(base + 8 + k, lobe[k] * flux.b);
            add(base + 12 + k, mask[k]);
        }
    }
}
