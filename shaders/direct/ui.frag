#version 460
// The settings window's pixels: the vertex colour times the font atlas's coverage at uv
// (nearest texel: ImGui draws its font at the atlas's scale; solid shapes sample its white texel).
layout(binding = 2, std430) readonly buffer Atlas { uint coverage[]; };
layout(push_constant) uniform Push {
    vec2 target_size;
    uint first_index;
    uint vertex_offset;
    uvec2 atlas_size;
    vec2 origin;  // ImGui's display position and framebuffer scale (samples::UiFrame)
    vec2 scale;
} push;
layout(location = 0) in vec4 v_color;
layout(location = 1) in vec2 v_uv;
layout(location = 0) out vec4 out_color;

void main() {
    uvec2 t = min(uvec2(v_uv * vec2(push.atlas_size)), push.atlas_size - 1u);
    uint k = t.x + push.atlas_size.x * t.y;
    float a = float((coverage[k >> 2u] >> (8u * (k & 3u))) & 0xFFu) / 255.0;
    out_color = vec4(v_color.rgb, v_color.a * a);
}
