#version 460
layout(push_constant) uniform Push {
    vec4 vertices[3];
    vec4 color;
} push;
layout(location = 0) out vec4 out_color;

void main() { out_color = push.color; }
