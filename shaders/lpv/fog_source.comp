#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
#include "common/texel.glsl"
// What the fog's march reads (Settings::fog, fog.comp), one texel per cell: the LPV light's DC
// coefficients of R, G and B, copied from the accumulated volumes, and the sun's visibility
// from the cell's centre, so that each step of the march makes one filtered fetch instead of
// four (on llvmpipe every trilinear fetch is a software gather of 8 texels). Built and kept with
// the volumes, so that a reusing frame needs neither the RSM nor the volumes' copy again.
// The visibility: 1 where the cascade's RSM (its shadow map) holds no surface nearer the sun,
// 0 where one is, less a tenth of a cell of bias.

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(binding = 1) uniform sampler3D acc_r;
layout(binding = 2) uniform sampler3D acc_g;
layout(binding = 3) uniform sampler3D acc_b;
layout(binding = 4) uniform sampler2D rsm_depth;
layout(binding = 5, LPV_FORMAT) uniform writeonly image3D source;

// The sun's visibility from the centre of the cell at texel t.
float sun_visibility(ivec3 t) {
    int c = lpv_cascade_of(t);
    float s = lpv.cascade[c].origin_cell.w;
    vec3 centre = lpv.cascade[c].origin_cell.xyz + (vec3(lpv_cell_of(t)) + 0.5) * s;
    // Towards the sun by a tenth of a cell: a cell whose centre lies on a sunlit surface is lit.
    vec4 clip = lpv.cascade[c].rsm_view_proj * vec4(centre - 0.1 * s * lpv.sun_direction.xyz, 1.0);
    vec2 uv = clip.xy * 0.5 + 0.5;
    int rsm = textureSize(rsm_depth, 0).y;  // rendered texels per tile (Settings::rsm_supersample)
    float v = 1.0;
    if (all(greaterThanEqual(uv, vec2(0.0))) && all(lessThan(uv, vec2(1.0))) && clip.z <= 1.0) {
        ivec2 texel = ivec2(uv * float(rsm)) + ivec2(lpv_rsm_tile(c) * rsm, 0);
        v = clip.z <= texel_at(rsm_depth, texel).r ? 1.0 : 0.0;
    }
    return v;
}

void main() {
    ivec3 t = ivec3(gl_GlobalInvocationID);
    if (t.x >= lpv_n() * lpv_cascades() || t.y >= lpv_n() || t.z >= lpv_n()) return;
    imageStore(source, t,
               vec4(texel_at(acc_r, t).x, texel_at(acc_g, t).x, texel_at(acc_b, t).x,
                    sun_visibility(t)));
}
