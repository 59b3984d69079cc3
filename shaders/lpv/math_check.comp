#version 460
#extension GL_GOOGLE_include_directive : require
// Build-time check that the shared LPV maths header (also compiled as C++) is valid GLSL: calls
// every function of lpv/lpv_math.h and writes the results, so none is optimised away unchecked.
#include "lpv/lpv_math.h"

layout(local_size_x = 1) in;
layout(binding = 0, std430) writeonly buffer Out { vec4 result[]; };

void main() {
    int i = int(gl_GlobalInvocationID.x) % LPV_NEIGHBOUR_COUNT;
    int f = int(gl_GlobalInvocationID.y) % LPV_FACE_COUNT;
    vec3 n = normalize(vec3(0.3, -0.5, 0.8));
    vec4 c = vpl_coeffs(n, 2.0) + sh_dir(n);
    vec4 gv = blocking_coeffs(-n, 0.5, 1.0);
    ShRgb o = propagate_neighbour(i, c, 0.5 * c, sh_cos(n), gv);
    vec3 tc = gv_face_texcoord(ivec3(gl_GlobalInvocationID) + neighbour_offset(i), i, 32);
    vec3 basis = neighbour_u(i) + neighbour_v(i) + side_tangent(i, 1 + f % 4);
    float s = face_flux(c, i, f) + face_solid_angle(f) + gv_visibility(gv, face_dir(i, f)) +
              dot(face_normal(i, f), neighbour_dir(i)) + irradiance(c, n) + cell_flux(c) +
              propagate_channel(c, gv, i).x;
    uint base = gl_GlobalInvocationID.x * 4u;
    result[base + 0u] = o.r;
    result[base + 1u] = o.g;
    result[base + 2u] = o.b;
    result[base + 3u] = vec4(tc + basis, s);
}
