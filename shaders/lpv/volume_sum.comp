#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
#include "common/texel.glsl"
// Settings::bounces: the accumulation of two bounces, volume by volume (R, G, B, the emitter
// mask: all add).

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(binding = 1) uniform sampler3D a_r;
layout(binding = 2) uniform sampler3D a_g;
layout(binding = 3) uniform sampler3D a_b;
layout(binding = 4) uniform sampler3D a_m;
layout(binding = 5) uniform sampler3D b_r;
layout(binding = 6) uniform sampler3D b_g;
layout(binding = 7) uniform sampler3D b_b;
layout(binding = 8) uniform sampler3D b_m;
layout(binding = 9, LPV_FORMAT) uniform writeonly image3D out_r;
layout(binding = 10, LPV_FORMAT) uniform writeonly image3D out_g;
layout(binding = 11, LPV_FORMAT) uniform writeonly image3D out_b;
layout(binding = 12, LPV_FORMAT) uniform writeonly image3D out_m;

void main() {
    ivec3 t = ivec3(gl_GlobalInvocationID);
    if (t.x >= lpv_n() * lpv_cascades() || t.y >= lpv_n() || t.z >= lpv_n()) return;
    imageStore(out_r, t, texel_at(a_r, t) + texel_at(b_r, t));
    imageStore(out_g, t, texel_at(a_g, t) + texel_at(b_g, t));
    imageStore(out_b, t, texel_at(a_b, t) + texel_at(b_b, t));
    imageStore(out_m, t, texel_at(a_m, t) + texel_at(b_m, t));
}
