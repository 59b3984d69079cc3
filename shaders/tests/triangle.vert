#version 460
// A triangle in clip space, from the push constants; no vertex buffer.
layout(push_constant) uniform Push {
    vec4 vertices[3];  // xy: clip position
    vec4 color;
} push;

void main() { gl_Position = vec4(push.vertices[gl_VertexIndex].xy, 0.0, 1.0); }
