#version 460
// The sample app's settings window (samples/ui.hpp): ImGui's triangles, read from storage
// buffers (ImDrawVert: position, uv, RGBA8; 32-bit indices), in pixels of the target.
layout(binding = 0, std430) readonly buffer Vertices { uint vertices[]; };
layout(binding = 1, std430) readonly buffer Indices { uint indices[]; };
layout(push_constant) uniform Push {
    vec2 target_size;
    uint first_index;
    uint vertex_offset;
    uvec2 atlas_size;
    vec2 origin;  // ImGui's display position and framebuffer scale (samples::UiFrame)
    vec2 scale;
} push;
layout(location = 0) out vec4 v_color;
layout(location = 1) out vec2 v_uv;

void main() {
    uint i = (indices[push.first_index + uint(gl_VertexIndex)] + push.vertex_offset) * 5u;
    vec2 pixel = (uintBitsToFloat(uvec2(vertices[i], vertices[i + 1u])) - push.origin) * push.scale;
    v_uv = uintBitsToFloat(uvec2(vertices[i + 2u], vertices[i + 3u]));
    // ImGui's colours are sRGB; the target (the tone-mapped frame) is stored as sRGB too, so
    // blend in linear: decode them.
    vec4 c = unpackUnorm4x8(vertices[i + 4u]);
    v_color = vec4(pow(c.rgb, vec3(2.2)), c.a);
    gl_Position = vec4(pixel / push.target_size * 2.0 - 1.0, 0.0, 1.0);
}
