#version 460
#extension GL_GOOGLE_include_directive : require
#include "common/color.glsl"
// Exposure and tone curve; the same curves as eng::img::tone_map on the CPU.

layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 out_color;
layout(binding = 0) uniform sampler2D hdr;
layout(push_constant) uniform Push {
    float exposure;
    int op;           // 0 clamp, 1 Reinhard, 2 ACES
    int encode_srgb;  // 1 when the target is not an sRGB format
} push;

vec3 curve(vec3 x) {
    x = max(x, vec3(0.0));
    if (push.op == 1) return x / (1.0 + x);
    if (push.op == 2) return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
    return min(x, vec3(1.0));
}

void main() {
    vec3 c = curve(texture(hdr, v_uv).rgb * push.exposure);
    out_color = vec4(push.encode_srgb != 0 ? linear_to_srgb(c) : c, 1.0);
}
