#version 460
// Text panel: quads from stb_easy_font (x, y, z, packed RGBA colour per vertex), 6 vertices per
// quad, scaled to the target in pixels.
layout(binding = 0, std430) readonly buffer Quads { uvec4 vertices[]; };
layout(push_constant) uniform Push {
    vec2 target_size;
    vec2 origin;
    float scale;
} push;
layout(location = 0) out vec4 v_color;

void main() {
    const int corner[6] = int[6](0, 1, 2, 0, 2, 3);
    int quad = gl_VertexIndex / 6;
    uvec4 v = vertices[quad * 4 + corner[gl_VertexIndex % 6]];
    vec2 pixel = push.origin + uintBitsToFloat(v.xy) * push.scale;
    v_color = unpackUnorm4x8(v.w);
    gl_Position = vec4(pixel / push.target_size * 2.0 - 1.0, 0.0, 1.0);
}
