#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_atomic_float : enable
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
// Compute injection: one thread per RSM texel. The VPL goes, as coefficients sh_cos(n) F / pi,
// into the cell containing p + s/2 n (atomic adds: float atomics, or fixed point with the
// INTEGER_ATOMICS variant); the texel is also a surfel of the geometry volume (atomic max of the
// blocking potential, floats mapped to ordered uints).

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 1) uniform sampler2D rsm_flux;
layout(binding = 2) uniform sampler2D rsm_normal;
layout(binding = 3) uniform sampler2D rsm_depth;
#ifdef INTEGER_ATOMICS
layout(binding = 4, std430) buffer Sh { int sh[]; };
#else
layout(binding = 4, std430) buffer Sh { float sh[]; };
#endif
layout(binding = 5, std430) buffer Gv { uint gv[]; };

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
    vec3 flux = texelFetch(rsm_flux, t, 0).rgb;
    vec3 origin = lpv.cascade[c].origin_cell.xyz;
    float s = lpv.cascade[c].origin_cell.w;

    ivec3 cell = ivec3(floor((p + 0.5 * s * n - origin) / s));
    if (lpv_inside(cell) && any(greaterThan(flux, vec3(0.0)))) {
        int base = lpv_index(c, cell) * 12;
        vec4 lobe = sh_cos(n) * LPV_INV_PI;
        for (int k = 0; k < 4; ++k) {
            add(base + k, lobe[k] * flux.r);
            add(base + 4 + k, lobe[k] * flux.g);
            add(base + 8 + k, lobe[k] * flux.b);
        }
    }
    // The surfel's area: the texel's cross-section divided by the cosine to the light.
    float cos_l = max(abs(dot(n, lpv.sun_direction.xyz)), 0.2);
    ivec3 g = ivec3(floor((p - origin) / s + 0.5));
    if (lpv_inside(g)) {
        vec4 b = blocking_coeffs(n, lpv.cascade[c].rsm.x / cos_l, s);
        int base = lpv_index(c, g) * 4;
        for (int k = 0; k < 4; ++k) atomicMax(gv[base + k], lpv_ordered(b[k]));
    }
}
