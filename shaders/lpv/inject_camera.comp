#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
// The camera's G-buffer as surfels of the geometry volume (every `stride`-th pixel; a surfel's
// area is the pixel footprint at its depth, stride^2 pixels, divided by the viewing cosine).

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 1) uniform sampler2D gbuffer_normal;
layout(binding = 2) uniform sampler2D gbuffer_depth;
layout(binding = 3, std430) buffer Gv { uint gv[]; };

void main() {
    int stride = int(lpv.params.y);
    ivec2 p = ivec2(gl_GlobalInvocationID.xy) * stride;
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
        vec4 b = blocking_coeffs(n, area, s);
        int base = lpv_index(c, g) * 4;
        for (int k = 0; k < 4; ++k) atomicMax(gv[base + k], lpv_ordered(b[k]));
    }
}
