#version 460
#extension GL_GOOGLE_include_directive : require
#include "common/texel.glsl"
// frame = direct (+ indirect with the WITH_INDIRECT variant).
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D direct_light;
#ifdef WITH_INDIRECT
layout(binding = 1) uniform sampler2D indirect_light;
#endif
layout(binding = 2, rgba16f) uniform writeonly image2D out_frame;

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(p, imageSize(out_frame)))) return;
    vec3 c = texel_at(direct_light, p).rgb;
#ifdef WITH_INDIRECT
    c += texel_at(indirect_light, p).rgb;
#endif
    imageStore(out_frame, p, vec4(c, 1.0));
}
