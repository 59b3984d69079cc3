#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
#include "common/texel.glsl"
// Settings::bounces: the next bounce's injected light, per cell. The last bounce's accumulation
// is all the light that was in the cell, step after step, and each step it all leaves through
// the cell's six faces (lpv_math.h, cell_face_kernel: the flux through one face). A face that the
// geometry volume covers blocks that share of it; the surface there reflects albedo x coverage x
// it back into the cell, as a VPL facing away from the face (vpl_coeffs and vpl_mask), in the
// units of the injection (per unit of the cell's cross-section). A cell's lower faces are its own
// (its geometry-volume and albedo texels), its upper faces its upper neighbours' on each axis.

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(binding = 1) uniform sampler3D acc_r;
layout(binding = 2) uniform sampler3D acc_g;
layout(binding = 3) uniform sampler3D acc_b;
layout(binding = 7) uniform sampler3D gv;
layout(binding = 8) uniform sampler3D albedo;
layout(binding = 9, LPV_FORMAT) uniform writeonly image3D out_r;
layout(binding = 10, LPV_FORMAT) uniform writeonly image3D out_g;
layout(binding = 11, LPV_FORMAT) uniform writeonly image3D out_b;
layout(binding = 12, LPV_FORMAT) uniform writeonly image3D out_m;

void main() {
    ivec3 t = ivec3(gl_GlobalInvocationID);
    if (t.x >= lpv_n() * lpv_cascades() || t.y >= lpv_n() || t.z >= lpv_n()) return;
    int c = lpv_cascade_of(t);
    ivec3 cell = lpv_cell_of(t);
    vec4 r = texel_at(acc_r, t), g = texel_at(acc_g, t), b = texel_at(acc_b, t);
    vec3 own_coverage = texel_at(gv, t).xyz;
    vec3 own_albedo = texel_at(albedo, t).rgb;
    vec4 o_r = vec4(0.0), o_g = vec4(0.0), o_b = vec4(0.0), o_m = vec4(0.0);
    for (int i = 0; i < LPV_NEIGHBOUR_COUNT; ++i) {
        vec3 d = neighbour_dir(i);  // towards the face
        int axis = i / 2;
        float coverage = own_coverage[axis];
        vec3 rho = own_albedo;
        if (i % 2 == 0) {  // the upper face: the neighbour's lower one
            ivec3 up = cell;
            up[axis] += 1;
            coverage = lpv_inside(up) ? texel_at(gv, lpv_texel(c, up))[axis] : 0.0;
            rho = lpv_inside(up) ? texel_at(albedo, lpv_texel(c, up)).rgb : vec3(0.0);
        }
        vec4 k = cell_face_kernel(d);
        vec3 flux = rho * clamp(coverage, 0.0, 1.0) *
                    max(vec3(0.0), vec3(dot(r, k), dot(g, k), dot(b, k)));
        vec3 n = -d;  // the surface's normal, into the cell
        vec4 lobe = vpl_coeffs(n, 1.0);
        o_r += lobe * flux.r;
        o_g += lobe * flux.g;
        o_b += lobe * flux.b;
        o_m += vpl_mask(n, luminance_of(flux));
    }
    imageStore(out_r, t, o_r);
    imageStore(out_g, t, o_g);
    imageStore(out_b, t, o_b);
    imageStore(out_m, t, o_m);
}
