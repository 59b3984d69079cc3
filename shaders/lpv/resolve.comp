#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
// Resolve: indirect diffuse light at every pixel. The accumulated LPV is sampled trilinearly at
// the surface (in the finest cascade that holds it, blended into the next near its border),
// evaluated against the clamped cosine lobe of the reversed normal and divided by the cell's
// cross-section s^2 (intensity per cell -> irradiance, independent of the cell size); optionally
// damped where the light grows against the normal (light bleeding through thin walls).

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 1) uniform sampler2D gbuffer_albedo;
layout(binding = 2) uniform sampler2D gbuffer_normal;
layout(binding = 3) uniform sampler2D gbuffer_depth;
layout(binding = 4) uniform sampler3D acc_r;
layout(binding = 5) uniform sampler3D acc_g;
layout(binding = 6) uniform sampler3D acc_b;
layout(binding = 7, rgba16f) uniform writeonly image2D out_indirect;

// Irradiance (W/m^2 per channel) from cascade c at world position p for normal n.
vec3 cascade_irradiance(int c, vec3 p, vec3 n) {
    int count = lpv_cascades();
    float size = float(lpv_n());
    vec3 origin = lpv.cascade[c].origin_cell.xyz;
    float s = lpv.cascade[c].origin_cell.w;
    // Cell units: cell k spans [k, k + 1) and its centre is texel k's centre.
    vec3 q = clamp((p - origin) / s, vec3(0.5), vec3(size - 0.5));
    vec3 uvw = vec3((float(c) * size + q.x) / (size * float(count)), q.y / size, q.z / size);
    vec3 e = vec3(irradiance(texture(acc_r, uvw), n), irradiance(texture(acc_g, uvw), n),
                  irradiance(texture(acc_b, uvw), n));
    return e / (s * s);
}

// How far p is inside cascade c, in cells from its nearest face (negative: outside).
float inside_cells(int c, vec3 p) {
    vec3 q = (p - lpv.cascade[c].origin_cell.xyz) / lpv.cascade[c].origin_cell.w;
    vec3 d = min(q, vec3(float(lpv_n())) - q);
    return min(d.x, min(d.y, d.z));
}

vec3 lpv_irradiance(vec3 p, vec3 n) {
    int count = lpv_cascades();
    for (int c = 0; c < count; ++c) {
        float inside = inside_cells(c, p);
        if (inside < 1.0) continue;  // too close to the border for the trilinear footprint
        vec3 e = cascade_irradiance(c, p, n);
        // Blend into the next cascade over the last 2 cells before the border.
        if (c + 1 < count && inside < 3.0) {
            float w = (inside - 1.0) / 2.0;
            e = mix(cascade_irradiance(c + 1, p, n), e, w);
        }
        return e;
    }
    return vec3(0.0);
}

void main() {
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(px, ivec2(lpv.resolution.xy)))) return;
    float depth = texelFetch(gbuffer_depth, px, 0).r;
    if (depth >= 1.0) {
        imageStore(out_indirect, px, vec4(0.0, 0.0, 0.0, 1.0));
        return;
    }
    vec2 uv = (vec2(px) + 0.5) / vec2(lpv.resolution.xy);
    vec4 w = lpv.camera_inv_view_proj * vec4(uv * 2.0 - 1.0, depth, 1.0);
    vec3 p = w.xyz / w.w;
    vec3 n = normalize(texelFetch(gbuffer_normal, px, 0).xyz);
    vec4 albedo = texelFetch(gbuffer_albedo, px, 0);
    vec3 e = lpv_irradiance(p, n);
    if ((lpv.dims.w & LPV_FLAG_DAMPING) != 0u) {
        // Half a cell in front of the surface the light arriving at it should be at least as
        // strong as at the surface; if it is weaker, part of what we see leaked from behind.
        float s = lpv.cascade[0].origin_cell.w;
        for (int c = 0; c < lpv_cascades(); ++c) {
            if (inside_cells(c, p) >= 1.0) {
                s = lpv.cascade[c].origin_cell.w;
                break;
            }
        }
        vec3 ahead = lpv_irradiance(p + 0.5 * s * n, n);
        vec3 ratio = clamp(ahead / max(e, vec3(1e-12)), vec3(0.0), vec3(1.0));
        e *= ratio;
    }
    vec3 indirect = albedo.rgb * (1.0 - albedo.a) * LPV_INV_PI * e * lpv.params.x;
    imageStore(out_indirect, px, vec4(indirect, 1.0));
}
