#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
#define LPV_SKY_BINDING 3
#include "lpv/sky.glsl"
#include "common/texel.glsl"
// The sky light's volume: per cell, the SH projection of the light a uniform sky of radiance 1
// sends it, sum over the directions d_k that its centre sees the sky along of
// solid_angle_k * sh_dir(-d_k) (light arriving from d_k travels along -d_k, the volumes'
// convention), so that the resolve's clamped cosine gives the sky's irradiance per unit of
// radiance there: pi for an open floor, pi/2 for an open wall (exact for the 2-band SH of a
// hemisphere). The resolve multiplies it by the sky's radiance (Uniforms::sky), so that changing
// the sky needs no new volume. A cell is open along d_k where the atlas holds no surface nearer
// the sky than its centre, less a tenth of a cell (the view's texels are about a cell wide).
// Only the cells of the propagation box (lpv::propagation_box): the resolve reads no others
// (with fog on the box is the whole cascade); the rest are zero.

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(binding = 1) uniform sampler2D depth_atlas;
layout(binding = 2, LPV_FORMAT) uniform writeonly image3D sky_volume;

void main() {
    int n = int(sky.dims.w), cascades = int(sky.dims.y);
    ivec3 t = ivec3(gl_GlobalInvocationID);
    if (t.x >= n * cascades || t.y >= n || t.z >= n) return;
    int c = lpv_cascade_of(t);
    if (!lpv_propagates(c, lpv_cell_of(t))) {
        imageStore(sky_volume, t, vec4(0.0));
        return;
    }
    float s = lpv.cascade[c].origin_cell.w;
    vec3 centre = lpv.cascade[c].origin_cell.xyz + (vec3(lpv_cell_of(t)) + 0.5) * s;
    int directions = int(sky.dims.x), size = int(sky.dims.z);
    float bias = 0.1 * s / (sky.reach[c].x + sky.cascade[c].w);
    vec4 sh = vec4(0.0);
    vec2 atlas = vec2(textureSize(depth_atlas, 0));
    for (int k = 0; k < directions; ++k) {
        vec3 p = sky_project(c, k, centre);
        ivec2 texel = ivec2(clamp((p.xy * 0.5 + 0.5) * float(size), vec2(0.0), vec2(float(size - 1))));
        float first = texel_at(depth_atlas, texel + ivec2(k, sky_row(c)) * size, atlas).r;
        float open = p.z - bias <= first ? 1.0 : 0.0;
        sh += open * sky.direction[k].w * sh_dir(-sky.direction[k].xyz);
    }
    imageStore(sky_volume, t, sh);
}
