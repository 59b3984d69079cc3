#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
// The sun's visibility from every cell's centre (Settings::fog): 1 where the cascade's RSM
// (its shadow map) holds no surface nearer the sun, 0 where one is, less a tenth of a cell of
// bias. The fog reads it along its view rays (fog.comp), and it is built and kept with the
// volumes, so that a reusing frame needs no RSM.

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(binding = 1) uniform sampler2D rsm_depth;
layout(binding = 2, LPV_FORMAT) uniform writeonly image3D sun_volume;

void main() {
    int n = lpv_n(), cascades = lpv_cascades();
    ivec3 t = ivec3(gl_GlobalInvocationID);
    if (t.x >= n * cascades || t.y >= n || t.z >= n) return;
    int c = lpv_cascade_of(t);
    float s = lpv.cascade[c].origin_cell.w;
    vec3 centre = lpv.cascade[c].origin_cell.xyz + (vec3(lpv_cell_of(t)) + 0.5) * s;
    // Towards the sun by a tenth of a cell: a cell whose centre lies on a sunlit surface is lit.
    vec4 clip = lpv.cascade[c].rsm_view_proj * vec4(centre - 0.1 * s * lpv.sun_direction.xyz, 1.0);
    vec2 uv = clip.xy * 0.5 + 0.5;
    int rsm = int(lpv.dims.z);
    float v = 1.0;
    if (all(greaterThanEqual(uv, vec2(0.0))) && all(lessThan(uv, vec2(1.0))) && clip.z <= 1.0) {
        ivec2 texel = ivec2(uv * float(rsm)) + ivec2(c * rsm, 0);
        v = clip.z <= texelFetch(rsm_depth, texel, 0).r ? 1.0 : 0.0;
    }
    imageStore(sun_volume, t, vec4(v, 0.0, 0.0, 0.0));
}
