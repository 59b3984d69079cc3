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
    int mode = int(gl_GlobalInvocationID.z) % 2;
    vec3 n = normalize(vec3(0.3, -0.5, 0.8));
    vec4 c = vpl_coeffs(n, 2.0) + sh_dir(n);
    vec3 coverage = surfel_coverage(-n, 0.5, 1.0);
    float gv = gv_visibility(coverage[face_texel(coverage + 0.5, i % 3).x % 3]);
    LpvCell src;
    src.r = c;
    src.g = 0.5 * c;
    src.b = sh_cos(n);
    src.m = vpl_mask(n, luminance_of(vec3(1.0, 0.5, 0.25)));
    LpvCell o = propagate_neighbour(i, src, gv, mode);
    vec3 tc = resolve_cell_coordinate(n, n, vec3(0.0), 1.0, 32) + vec3(neighbour_offset(i)) +
              resolve_block_coordinate(resolve_block(n, -n, vec3(0.0), 1.0, 32), coverage, n) +
              face_offset(n, i % 3) +
              resolve_face_cell(resolve_block(n, n, vec3(0.0), 0.5, 32));
    vec3 basis = neighbour_u(i) + neighbour_v(i) + side_tangent(i, 1 + f % 4) +
                 reprojection_vector(i, f, mode) + face_pencil(i, f) + face_sample_dir(i, f, mode) +
                 reprojected_lobe(i, f, mode).yzw + cell_irradiance(o, n, mode == 1);
    float s = face_flux(c, i, f, clamp_compensation(c, mode), mode) + face_solid_angle(f) +
              gv + dot(face_normal(i, f), neighbour_dir(i)) +
              irradiance(c, n) + masked_irradiance(c, n, o.m) + cell_flux(c) +
              propagate_channel(c, gv, i, mode).x + resolve_plane_weight(o.m.w);
    uint base = gl_GlobalInvocationID.x * 5u;
    result[base + 0u] = o.r;
    result[base + 1u] = o.g;
    result[base + 2u] = o.b;
    result[base + 3u] = o.m + mask_carry(src.m, 0.5);
    result[base + 4u] = vec4(tc + basis, s);
}
