#version 460
// Test kernel: out(x, y) = (x + width * y) * scale + offset. The "scaled" variant multiplies by
// FILL_SCALE (a per-variant define); the include checks #include from shaders/include.
#extension GL_GOOGLE_include_directive : require
#include "common/color.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0, r32f) uniform writeonly image2D result;
layout(push_constant) uniform Push {
    float offset;
    uint width;
    uint height;
} push;

#ifndef FILL_SCALE
#define FILL_SCALE 1.0
#endif

void main() {
    uvec2 p = gl_GlobalInvocationID.xy;
    if (p.x >= push.width || p.y >= push.height) return;
    float v = float(p.x + push.width * p.y) * FILL_SCALE + push.offset;
    // luminance(vec3(1)) == 1: exercises the include without changing the value.
    imageStore(result, ivec2(p), vec4(v * luminance(vec3(1.0))));
}
